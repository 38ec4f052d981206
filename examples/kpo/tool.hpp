// Shared plumbing of the kpo command-line tool (docs/cli.md): argument handling, input files
// ("-" = stdin), and the error types that map onto exit codes. Each subcommand lives in its own
// cmd_<name>.hpp and is listed once in main.cpp.
#pragma once

#include <Eigen/Core>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/topology/detail/printable.hpp"

namespace kpo::tool {

/// A malformed command line (unknown option, missing argument): exit code 2.
class usage_error : public kpo::invalid_input {
 public:
  using kpo::invalid_input::invalid_input;
};

/// Exit codes (docs/cli.md#exit-codes).
enum exit_code : int { success = 0, answer_no = 1, bad_input = 2 };

/// What a subcommand gets: its arguments (without the subcommand's name), and the stream to
/// write its result on. The result is written to stdout by main only when the command did not
/// throw, so bad input never leaves partial output.
struct context {
  std::vector<std::string> args;
  std::ostream& out;
  std::istream& in;
};

/// A subcommand: `run` returns 0 or 1 (docs/cli.md#exit-codes) and throws `kpo::invalid_input` (or
/// a derived type such as `usage_error`) on bad input.
struct command {
  std::string name;
  std::string synopsis;
  int (*run)(context&);
};

/// The registry of subcommands, filled at static-initialisation time by `registrar`s.
inline std::vector<command>& registry() {
  static std::vector<command> commands;
  return commands;
}

/// Registers a subcommand. Each examples/kpo/cmd_<name>.cpp defines one at namespace scope:
/// `static const kpo::tool::registrar reg{"name", "ARGS...  what it does", &run};`
struct registrar {
  registrar(std::string name, std::string synopsis, int (*run)(context&)) {
    registry().push_back({std::move(name), std::move(synopsis), run});
  }
};

/// The longest input file the tool reads (docs/limits.md): 256 MiB.
inline constexpr std::size_t max_input_bytes = std::size_t{1} << 28;

/// Reads a whole file, or standard input for "-", of at most `max_input_bytes`.
/// @throws usage_error naming the file if it cannot be opened or read (a directory, say) or is
/// too long — never a stream exception.
inline std::string read_input(const std::string& path, std::istream& in) {
  std::string bytes;
  char buf[65536];
  if (path == "-") {
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
      bytes.append(buf, static_cast<std::size_t>(in.gcount()));
      if (bytes.size() > max_input_bytes)
        throw usage_error("standard input is longer than the limit of " +
                          std::to_string(max_input_bytes) + " bytes");
    }
    if (in.bad()) throw usage_error("cannot read standard input");
    return bytes;
  }
  const std::string name = "'" + kpo::detail::printable(path, 4096) + "'";
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw usage_error("cannot open " + name + " (" + std::strerror(errno) + ")");
  std::size_t n = 0;
  errno = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0 && bytes.size() <= max_input_bytes)
    bytes.append(buf, n);
  const int err = std::ferror(f) != 0 ? (errno != 0 ? errno : EIO) : 0;
  std::fclose(f);
  if (err != 0) throw usage_error("cannot read " + name + " (" + std::strerror(err) + ")");
  if (bytes.size() > max_input_bytes)
    throw usage_error(name + " is longer than the limit of " + std::to_string(max_input_bytes) +
                      " bytes");
  return bytes;
}

/// Removes a boolean flag such as `--json` from `args`; true if it was present.
inline bool take_flag(std::vector<std::string>& args, const std::string& flag) {
  bool found = false;
  std::erase_if(args, [&](const std::string& a) { return a == flag ? (found = true) : false; });
  return found;
}

/// Removes `--name VALUE` from `args` and returns VALUE. @throws usage_error if VALUE is missing.
inline std::optional<std::string> take_option(std::vector<std::string>& args,
                                              const std::string& name) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] != name) continue;
    if (i + 1 >= args.size()) throw usage_error(name + " needs a value");
    std::string v = args[i + 1];
    args.erase(args.begin() + static_cast<std::ptrdiff_t>(i),
               args.begin() + static_cast<std::ptrdiff_t>(i + 2));
    return v;
  }
  return std::nullopt;
}

/// Parses a finite floating-point argument (`nan`, `inf` and out-of-range values are refused).
/// @throws usage_error naming `what`.
inline double parse_double(const std::string& s, const std::string& what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty())
    throw usage_error(what + ": '" + kpo::detail::printable(s) + "' is not a number");
  if (!std::isfinite(v))
    throw usage_error(what + ": '" + kpo::detail::printable(s) + "' is not a finite number");
  return v;
}

/// Parses `--start X,Y` (a table point in metres). @throws usage_error.
inline Eigen::Vector2d parse_start_point(const std::string& s) {
  const std::size_t comma = s.find(',');
  if (comma == std::string::npos)
    throw usage_error("--start: '" + kpo::detail::printable(s) +
                      "' is not X,Y (two numbers in metres)");
  return {parse_double(s.substr(0, comma), "--start X"),
          parse_double(s.substr(comma + 1), "--start Y")};
}

/// Rejects any leftover option (an argument starting with "--").
inline void reject_unknown_options(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a.size() > 2 && a.rfind("--", 0) == 0)
      throw usage_error("unknown option '" + kpo::detail::printable(a) + "'");
}

}  // namespace kpo::tool

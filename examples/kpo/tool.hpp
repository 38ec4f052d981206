// Shared plumbing of the kpo command-line tool (SPEC §10): argument handling, input files
// ("-" = stdin), and the error types that map onto exit codes. Each subcommand lives in its own
// cmd_<name>.hpp and is listed once in main.cpp.
#pragma once

#include <Eigen/Core>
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

namespace kpo::tool {

/// A malformed command line (unknown option, missing argument): exit code 2.
class usage_error : public kpo::invalid_input {
 public:
  using kpo::invalid_input::invalid_input;
};

/// Exit codes of SPEC §10.
enum exit_code : int { success = 0, answer_no = 1, bad_input = 2 };

/// What a subcommand gets: its arguments (without the subcommand's name), and the stream to
/// write its result on. The result is written to stdout by main only when the command did not
/// throw, so bad input never leaves partial output.
struct context {
  std::vector<std::string> args;
  std::ostream& out;
  std::istream& in;
};

/// A subcommand: `run` returns 0 or 1 (SPEC §10) and throws `kpo::invalid_input` (or a
/// derived type such as `usage_error`) on bad input.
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

/// Reads a whole file, or standard input for "-". @throws usage_error if it cannot be read.
inline std::string read_input(const std::string& path, std::istream& in) {
  if (path == "-") return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::ifstream f(path, std::ios::binary);
  if (!f) throw usage_error("cannot open '" + path + "'");
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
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

/// Parses a floating-point argument. @throws usage_error naming `what`.
inline double parse_double(const std::string& s, const std::string& what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty()) throw usage_error(what + ": '" + s + "' is not a number");
  return v;
}

/// Parses `--start X,Y` (a table point in metres). @throws usage_error.
inline Eigen::Vector2d parse_start_point(const std::string& s) {
  const std::size_t comma = s.find(',');
  if (comma == std::string::npos)
    throw usage_error("--start: '" + s + "' is not X,Y (two numbers in metres)");
  return {parse_double(s.substr(0, comma), "--start X"),
          parse_double(s.substr(comma + 1), "--start Y")};
}

/// Rejects any leftover option (an argument starting with "--").
inline void reject_unknown_options(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a.size() > 2 && a.rfind("--", 0) == 0) throw usage_error("unknown option '" + a + "'");
}

}  // namespace kpo::tool

// kpo — the command-line tool (docs/cli.md). `kpo SUBCOMMAND ARGS…`; `kpo help` lists them.
// Exit codes: 0 success, 1 a well-formed question whose answer is "no", 2 bad input (message
// on stderr, nothing on stdout). Subcommands live in cmd_<name>.cpp and register themselves.
#include <algorithm>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tool.hpp"

namespace {

void usage(std::ostream& os) {
  auto cmds = kpo::tool::registry();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  os << "usage: kpo SUBCOMMAND ARGS...\n";
  for (const auto& c : cmds) os << "  kpo " << c.name << ' ' << c.synopsis << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "help") == 0 || std::strcmp(argv[1], "--help") == 0) {
    usage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? kpo::tool::bad_input : kpo::tool::success;
  }
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const auto& c : kpo::tool::registry()) {
    if (c.name != argv[1]) continue;
    std::ostringstream out;
    kpo::tool::context ctx{std::move(args), out, std::cin};
    try {
      const int rc = c.run(ctx);
      std::cout << out.str();
      return rc;
    } catch (const nlohmann::json::exception& e) {
      std::cerr << "kpo " << c.name << ": bad JSON: " << e.what() << '\n';
    } catch (const std::exception& e) {
      std::cerr << "kpo " << c.name << ": " << e.what() << '\n';
    }
    return kpo::tool::bad_input;
  }
  std::cerr << "kpo: unknown subcommand '" << argv[1] << "'\n";
  usage(std::cerr);
  return kpo::tool::bad_input;
}

// The rockdem command line: every subcommand on one parser.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "core/error.hpp"

namespace rockdem::app {

int& command_exit_code() {
  static int code = 0;
  return code;
}

int run_command_line(int argc, const char* const* argv) {
  CLI::App app{"rockdem: bonded-particle DEM for rock (Scholtes & Donze interaction-range model)"};
  app.set_version_flag("--version", std::string("rockdem ") + ROCKDEM_VERSION);
  app.require_subcommand(1);
  add_run_command(app);
  add_pack_command(app);
  add_bench_command(app);
  add_envelope_command(app);
  add_validate_command(app);
  add_calibrate_command(app);
  add_study_command(app);
  add_plot_command(app);
  add_demo_command(app);
  command_exit_code() = 0;
  // A first word that is no command: CLI11 would say "A subcommand is
  // required", as if none had been given.
  if (argc > 1 && argv[1][0] != '-') {
    const auto commands = app.get_subcommands([](const CLI::App*) { return true; });
    std::vector<std::string> names;
    names.reserve(commands.size());
    for (const CLI::App* c : commands) names.push_back(c->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      fmt::print(stderr,
                 "rockdem: error: unknown command '{}' (the commands: {}; rockdem --help)\n",
                 argv[1], fmt::join(names, ", "));
      return kErrorExit;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version: 0; a wrong argument: the exit code of any
    // refused input (CLI11's own codes, 105-109, would each mean the same).
    return app.exit(e) == 0 ? 0 : kErrorExit;
  } catch (const Error& e) {
    fmt::print(stderr, "rockdem: error: {}\n", e.what());
    std::fflush(stderr);
    return kErrorExit;
  } catch (const std::bad_alloc&) {  // a specimen too large for the memory
    fmt::print(stderr, "rockdem: error: out of memory\n");
    return kErrorExit;
  } catch (const std::exception& e) {  // e.g. a file system error: said, not an abort
    fmt::print(stderr, "rockdem: error: {}\n", e.what());
    return kErrorExit;
  }
  std::fflush(stdout);
  return command_exit_code();
}

}  // namespace rockdem::app

// The rockdem command line: every subcommand on one parser.
#include <cstdio>

#include <fmt/format.h>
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const Error& e) {
    fmt::print(stderr, "rockdem: error: {}\n", e.what());
    std::fflush(stderr);
    return 2;
  }
  std::fflush(stdout);
  return command_exit_code();
}

}  // namespace rockdem::app

// The rockdem command line.
#include <cstdio>
#include <exception>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rockdem: bonded-particle DEM for rock (Scholtes & Donze interaction-range model)"};
  app.set_version_flag("--version", std::string("rockdem ") + ROCKDEM_VERSION);
  app.require_subcommand(1);
  rockdem::app::add_run_command(app);
  rockdem::app::add_pack_command(app);
  rockdem::app::add_bench_command(app);
  rockdem::app::add_envelope_command(app);
  rockdem::app::add_validate_command(app);
  rockdem::app::add_calibrate_command(app);
  rockdem::app::add_plot_command(app);
  rockdem::app::add_demo_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const rockdem::Error& e) {
    fmt::print(stderr, "rockdem: error: {}\n", e.what());
    return 2;
  }
  return 0;
}

// The subcommands of the rockdem command line, one file each.
#pragma once

#include <CLI/CLI.hpp>

namespace rockdem::app {

// Each adds its subcommand to the parser; the callback runs it.
void add_demo_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_pack_command(CLI::App& app);
void add_bench_command(CLI::App& app);

}  // namespace rockdem::app

// The subcommands of the rockdem command line, one file each.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace rockdem::app {

// Each adds its subcommand to the parser; the callback runs it.
void add_demo_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_pack_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_envelope_command(CLI::App& app);

// Runs the plot script on a results directory; returns its exit code.
int plot_results(const std::string& dir);

}  // namespace rockdem::app

// The rockdem command line: every subcommand on one parser.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "core/error.hpp"
#include "io/build_identity.hpp"
#include "io/memory_limit.hpp"

namespace rockdem::app {

int& command_exit_code() {
  static int code = 0;
  return code;
}

std::string out_of_memory_message() {
  const MemoryLimit m = memory_limit();
  return fmt::format(
      "out of memory: {} {:.1f} GB; use fewer spheres (specimen.count), fewer tests at once "
      "(--concurrent), or more memory",
      m.what, m.bytes / 1e9);
}

namespace {
// What a std exception that reached the top says: its message, or for
// std::bad_alloc the memory this process may take.
std::string failure_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::bad_alloc&) {
    return out_of_memory_message();
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
  }
  return "an unexpected failure (std::terminate)";
}
}  // namespace

void end_uncaught_exceptions_as_errors() {
  std::set_terminate([] {
    const std::exception_ptr e = std::current_exception();
    const std::string what = e ? failure_of(e) : "an unexpected failure (std::terminate)";
    std::fprintf(stderr, "rockdem: error: %s\n", what.c_str());
    std::fflush(stderr);
    std::_Exit(kErrorExit);  // no destructors: other threads may be mid-loop
  });
}

void set_up_process() {
  share_one_heap_under_address_space_limit();
  end_uncaught_exceptions_as_errors();
}

int run_command_line(int argc, const char* const* argv) {
  clear_interrupt_hint();  // a Python process runs one command after another
  CLI::App app{"rockdem: bonded-particle DEM for rock (Scholtes & Donze interaction-range model)"};
  app.set_version_flag("--version", "rockdem " + build_identity());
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
  add_cache_command(app);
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
  } catch (const Interrupted& e) {
    fmt::print(stderr, "rockdem: {}\n", e.what());
    return kInterruptedExit;
  } catch (const Error& e) {
    fmt::print(stderr, "rockdem: error: {}\n", e.what());
    std::fflush(stderr);
    return kErrorExit;
  } catch (const std::exception&) {  // out of memory, a file system error: said, not an abort
    fmt::print(stderr, "rockdem: error: {}\n", failure_of(std::current_exception()));
    return kErrorExit;
  }
  std::fflush(stdout);
  return command_exit_code();
}

}  // namespace rockdem::app

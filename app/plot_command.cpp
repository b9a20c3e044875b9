// `rockdem plot DIR`: the PNG figures and report.html of a results
// directory, drawn by scripts/rockdem_plot.py with Debian's matplotlib; and
// what every command does at its end (present_results).
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "io/memory_limit.hpp"

namespace rockdem::app {

namespace fs = std::filesystem;

namespace {

// Debian's python3 has matplotlib from python3-matplotlib; a python3 first
// on PATH (pyenv, venv) may not.
std::string python() {
  if (access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

std::string script() {
  if (const char* s = std::getenv("ROCKDEM_PLOT_SCRIPT")) return s;
  return (fs::path(ROCKDEM_SOURCE_DIR) / "scripts" / "rockdem_plot.py").string();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// What the figure script holds at most, its resident peak with its code
// pages: 75 MB for a small run, 84 MB with a cracks.csv of 3.2 MB and 94
// MB with one of 10.3 MB (the crack map's columns), measured.
double figure_memory_bytes(const std::string& dir) {
  std::error_code ec;
  const auto cracks = fs::file_size(fs::path(dir) / "cracks.csv", ec);
  return 80e6 + 2.0 * (ec ? 0.0 : static_cast<double>(cracks));
}

}  // namespace

int plot_results(const std::string& dir, bool figures) {
  // The finished test's model is freed, but glibc keeps its pages for the
  // next allocation: handed back, they are room for the script's Python
  // and matplotlib (about 100 MB) where a cgroup caps the job's memory.
  malloc_trim(0);
  return plot_results(dir, figures, cgroup_memory_left_bytes());
}

int plot_results(const std::string& dir, bool figures, double memory_left) {
  if (!fs::is_directory(dir)) throw Error(fmt::format("'{}' is not a directory", dir));
  if (!fs::exists(script()))
    throw Error(fmt::format("plot script '{}' not found (set ROCKDEM_PLOT_SCRIPT)", script()));
  // In a memory cgroup without room for them, the figures' Python made the
  // kernel reclaim the code pages of every process in it, which thrashed
  // for minutes, or end one: the report is written, the figures are left
  // for later.
  bool left_out = false;
  if (figures) {
    const double need = figure_memory_bytes(dir);
    if (memory_left >= 0.0 && memory_left < need) {
      fmt::print(
          stderr,
          "rockdem plot: not all the figures were drawn: this job's memory cgroup has {:.0f} "
          "MB left and the figures need about {:.0f} MB\n",
          memory_left / 1e6, need / 1e6);
      figures = false;
      left_out = true;
    }
  }
  // NumPy's BLAS starts a thread per core, which the figures do not need:
  // they spun beside an envelope's simulations, and under ulimit -v their
  // buffers failed NumPy's import and then hung the script, so that a
  // finished run never returned.
  const std::string cmd = "OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 " + python() +
                          " " + quote(script()) + (figures ? " " : " --report-only ") + quote(dir) +
                          " >/dev/null";
  std::fflush(stdout);  // what was printed before comes before the script's lines
  const int rc = std::system(cmd.c_str());
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : 1;
  return code == 0 && left_out ? kFiguresNotAllDrawn : code;
}

bool present_results(const std::string& dir, bool figures) {
  std::string why;
  try {
    const int rc = plot_results(dir, figures);
    if (rc == 0) return true;
    if (rc == kFiguresNotAllDrawn) {
      fmt::print(stderr,
                 "rockdem: warning: not all the figures were drawn (why is above); report.html "
                 "is written with those that were, and the results (rockdem plot {} tries "
                 "again)\n",
                 dir);
      return true;
    }
    why = fmt::format("{} failed (its message is above)", script());
  } catch (const Error& e) {
    why = e.what();
  }
  fmt::print(stderr,
             "rockdem: warning: {} were not made: {}; the results are written (rockdem plot {} "
             "tries again)\n",
             figures ? "the figures and report.html" : "report.html", why, dir);
  return false;
}

void add_plot_command(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Draw the PNG figures of a results directory and write its report.html");
  cmd->add_option("dir", *dir, "A results directory (run, --tests, envelope, calibrate, validate)")
      ->required();
  cmd->callback([dir] {
    const int rc = plot_results(*dir, true);
    const std::string page = (fs::path(*dir) / "report.html").string();
    if (rc == 0) fmt::print("figures and {}\n", page);
    if (rc == kFiguresNotAllDrawn)
      fmt::print("{}, without the figures that were not drawn\n", page);
    command_exit_code() = rc == 0 ? 0 : kErrorExit;  // the script's 1 of a Python error too
  });
}

}  // namespace rockdem::app

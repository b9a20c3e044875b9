#include "app/interrupt.hpp"

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

#include "lab/lab_run.hpp"

namespace rockdem::app {

namespace {

constexpr char kPlainHint[] = "rockdem: stopped at once\n";
char g_stop_hint[4096] = "rockdem: stopped at once\n";
bool g_pinned = false;
bool g_quiet = false;  // an MPI worker rank: rank 0 says it for the job

// A packing being made is finished first (and cached), which for a large
// one takes minutes that would otherwise look like an ignored Ctrl-C: the
// first interrupt says so at once.
extern "C" void on_signal(int sig) {
  static const char kStopping[] =
      "\nrockdem: stopping at the next step with a checkpoint (a specimen being made is "
      "finished first); interrupt again to stop at once\n";
  const char* say = interrupt_flag().exchange(true) ? g_stop_hint : kStopping;
  if (!g_quiet) {
    const ssize_t ignored = ::write(2, say, std::strlen(say));
    (void)ignored;
  }
  if (say == g_stop_hint) ::_exit(128 + sig);
}

}  // namespace

void stop_runs_on_interrupt(bool say_so) {
  g_quiet = g_quiet || !say_so;  // a worker rank stays one
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

void stop_tests_on_interrupt(const std::string& how_it_continues) {
  stop_runs_on_interrupt();
  set_interrupt_hint(
      "rockdem: stopped at once, without new checkpoints; " + how_it_continues + "\n", true);
}

std::string how_it_continues(const std::string& command, const std::string& dir,
                             const std::string& kept) {
  return "the same rockdem " + command + " command continues" + (dir.empty() ? "" : " " + dir) +
         " (" + kept + ", the others continue from their checkpoints)";
}

void set_interrupt_hint(const std::string& hint, bool pin) {
  if (g_pinned && !pin) return;
  g_pinned = pin;
  std::snprintf(g_stop_hint, sizeof g_stop_hint, "%s", hint.c_str());
}

void clear_interrupt_hint() {
  g_pinned = false;
  std::snprintf(g_stop_hint, sizeof g_stop_hint, "%s", kPlainHint);
}

}  // namespace rockdem::app

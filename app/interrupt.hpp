// Ctrl-C and SIGTERM (what a batch system sends at a job's time limit) for
// the commands that run tests: the first asks every run to stop at its next
// step with a checkpoint (lab/lab_run.hpp's interrupt_flag) and says so at
// once; a second stops the process at once with the hint set last.
#pragma once

#include <stdexcept>
#include <string>

namespace rockdem::app {

// Installs the handlers for SIGINT and SIGTERM. say_so = false: they stop
// the runs without a word (an MPI worker rank: mpirun passes the signal to
// every rank, and rank 0 says it once for the job); that holds for the rest
// of the process.
void stop_runs_on_interrupt(bool say_so = true);

// What a second interrupt prints as it stops the process at once (how to
// continue): kept ready in a plain buffer, since a signal handler may only
// write(2). A command that runs several tests pins its own: the tests it
// runs (each would name its own directory) then leave it as it is, until
// the next command starts (clear_interrupt_hint).
void set_interrupt_hint(const std::string& hint, bool pin = false);
void clear_interrupt_hint();

// For a command that runs several tests (envelope, study, validate,
// calibrate): installs the handlers and pins the hint of a second
// interrupt, both said by how_it_continues.
void stop_tests_on_interrupt(const std::string& how_it_continues);
// "the same rockdem COMMAND command continues[ DIR] (KEPT, the others
// continue from their checkpoints)": what such a command says when it stops.
std::string how_it_continues(const std::string& command, const std::string& dir,
                             const std::string& kept);

// Thrown by a command whose runs stopped on an interrupt, each with its
// checkpoint; the message says how to continue. The command line prints it
// and exits with kInterruptedExit.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rockdem::app

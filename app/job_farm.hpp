// The job farm: the independent simulations of an envelope, a validation, a
// study or a calibration's triaxial points, handed to whoever is free. In
// one process that is a few threads (core/concurrent_jobs.hpp); under
// `mpirun` it is the MPI ranks (mpi/, a layer above this one that installs
// itself with set_farm_backend). A job is named by its kind and described
// by bytes, so that any rank can run it from the message alone; the serial
// path goes through the same bytes, so both give the same results.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "io/memory_limit.hpp"

namespace rockdem::app {

// The kinds of job (run_farm_job's dispatch).
inline constexpr const char* kRunJob = "run";                 // run_one into a directory
inline constexpr const char* kEnvelopePointJob = "envelope";  // one point of an envelope

// What a job answered: its output bytes, or the error it stopped with.
struct FarmResult {
  bool ok = false;
  std::string output;
  std::string error;
};

// How many jobs run at once in this process, and with how many threads each
// (0: one job per core, the cores shared out; never more jobs than the
// threads asked for in all, so that the cores are not oversubscribed, nor
// than the memory holds when the jobs' spheres are given).
// Under MPI each rank runs one job at a time on the threads it has
// (mpi/mpi_farm.cpp).
struct FarmPlan {
  int concurrent = 0;
  int threads_per_job = 0;
  std::size_t spheres_per_job = 0;  // the largest job's specimen; 0: not known
};

using FarmDone = std::function<void(std::size_t job, const FarmResult&)>;

// The jobs' input bytes, made when a job is handed out, not all at once: an
// envelope's point carries its specimen's spheres (32 MB at 10^6), so the
// inputs of all its points made up front would hold one copy a point; made
// on demand, only the jobs running hold theirs. make(k) may be called from
// several threads at once.
struct FarmInputs {
  std::size_t count = 0;
  std::function<std::string(std::size_t)> make;
};

// Where the jobs run: this process's threads (the default) or the ranks of
// an MPI job.
class FarmBackend {
 public:
  virtual ~FarmBackend() = default;
  // Runs every job (a failure does not stop the others), each on the input
  // inputs.make(k) gives as it starts; done() is called once per job, one
  // call at a time, in the order the jobs finish.
  virtual void run(const std::string& kind, const FarmInputs& inputs, const FarmPlan& plan,
                   const FarmDone& done) = 0;
};

// Where the ranks of an MPI job run (gathered by mpi/, used by rank 0): per
// rank its node (0 to nodes - 1), the OpenMP threads of its jobs and the
// cores it may run on (those it is bound to, or its node's); per node its
// cores, the memory its ranks share and its name.
struct RankLayout {
  std::vector<int> node_of_rank;
  std::vector<int> threads_of_rank;
  std::vector<int> cores_of_rank;
  std::vector<int> node_cores;
  std::vector<MemoryLimit> node_memory;
  std::vector<std::string> node_names;
};

// Under MPI, the ranks that take jobs and the threads of each: on each node
// no more ranks take jobs than its memory holds at once when each job holds
// `spheres` (rank 0 first, then the others in order; the rest wait), and
// those that do take the waiting ranks' threads, shared out evenly, up to
// the cores each may run on: the node's cores stay in use, as the local
// farm's do when memory caps it. Each node whose ranks do not all take jobs
// gets a note.
struct RanksWithJobs {
  std::vector<bool> takes;   // per rank
  std::vector<int> threads;  // per rank
  std::vector<std::string> notes;
};
RanksWithJobs ranks_with_jobs(std::size_t spheres, const RankLayout& layout);

// nullptr: back to this process's threads.
void set_farm_backend(FarmBackend* backend);
FarmBackend& farm_backend();

// Runs one job here: what every backend does with a job it is given.
// threads > 0 sets the job's OpenMP threads (per calling thread).
FarmResult run_farm_job(const std::string& kind, const std::string& input, int threads);

// run_one as a farm job: the arguments in, the outcome out.
struct RunJob {
  RunArgs args;
  std::vector<std::string> set;
  std::string dir;
};
// A job whose directory holds the checkpoint of a run of its own config (a
// study or validation killed part-way; runs checkpoint every
// output.checkpoint_minutes) is set to resume from it instead of starting
// anew; returns whether it was.
bool continue_from_checkpoint(RunJob& job);

std::string encode_run_job(const RunJob& job);
RunJob decode_run_job(const std::string& bytes);
std::string encode_run_outcome(const RunOutcome& o);
RunOutcome decode_run_outcome(const std::string& bytes);

// The spheres a run job will hold (its config's specimen, generated or read
// from a file); 0 when its config does not read.
std::size_t spheres_of(const RunJob& job);

// The run_one jobs on the farm; done(k, outcome, error) as each finishes
// (error empty on success). Returns the outcomes in the order of the jobs
// (a failed job's is default). A job's args.threads is capped at the
// threads the farm gives it (its share of the cores, or the rank's). When
// the plan does not give the jobs' spheres, the largest job's are read from
// their configs, so that no more run at once than the memory holds.
std::vector<RunOutcome> run_on_farm(
    const std::vector<RunJob>& jobs, const FarmPlan& plan,
    const std::function<void(std::size_t, const RunOutcome&, const std::string&)>& done = {});

// What a command says when some of its jobs failed (named in `failures`,
// one line each) and the rest finished into dir: throws Error with it.
// Nothing when none failed.
void throw_if_any_failed(const std::vector<std::string>& failures, std::size_t total,
                         const std::string& what, const std::string& dir);

// The envelope's point job (envelope_command.cpp): input bytes in, output
// bytes out.
std::string run_envelope_point_job(const std::string& input, int threads);

}  // namespace rockdem::app

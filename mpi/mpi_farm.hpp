// The job farm over MPI ranks (app/job_farm.hpp): rank 0 runs the command
// and hands the independent jobs out, one at a time, to whichever rank is
// free (itself included, on a thread beside the one that hands out); the
// other ranks run jobs until told to stop. Only rank 0 writes the combined
// results, so the results directory is what the single-process run writes.
#pragma once

#include "app/job_farm.hpp"

namespace rockdem::mpi {

class MpiFarm final : public app::FarmBackend {
 public:
  MpiFarm(int rank, int size) : rank_(rank), size_(size) {}
  void run(const std::string& kind, const std::vector<std::string>& inputs,
           const app::FarmPlan& plan, const app::FarmDone& done) override;
  // Rank 0, at the end: every other rank leaves its loop.
  void stop_workers();

 private:
  int rank_, size_;
};

// What a rank other than 0 does for the whole life of the program.
void serve_jobs();

// OpenMP threads of each rank when neither OMP_NUM_THREADS nor --threads
// says: the cores this rank is bound to, or (not bound) the node's cores
// shared among the ranks on that node.
int default_threads_per_rank();

}  // namespace rockdem::mpi

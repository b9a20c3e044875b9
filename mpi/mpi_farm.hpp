// The job farm over MPI ranks (app/job_farm.hpp): rank 0 runs the command
// and hands the independent jobs out, one at a time, to whichever rank is
// free (itself included, on a thread beside the one that hands out); the
// other ranks run jobs until told to stop. Only rank 0 writes the combined
// results, so the results directory is what the single-process run writes.
#pragma once

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "app/job_farm.hpp"
#include "io/memory_limit.hpp"

namespace rockdem::mpi {

// Which node each rank runs on, the threads and cores of each and what
// memory each node's ranks share (app::RankLayout), so that a node is not
// given more jobs at once than its memory holds and its cores stay in use.
// Called by every rank (a collective operation); the layout is rank 0's.
app::RankLayout gather_rank_layout();

class MpiFarm final : public app::FarmBackend {
 public:
  MpiFarm(int rank, int size, app::RankLayout layout)
      : rank_(rank), size_(size), layout_(std::move(layout)) {}
  void run(const std::string& kind, const app::FarmInputs& inputs, const app::FarmPlan& plan,
           const app::FarmDone& done) override;
  // Rank 0, at the end: every other rank leaves its loop.
  void stop_workers();

 private:
  int rank_, size_;
  app::RankLayout layout_;
  std::set<std::string> said_;  // the memory notes printed
};

// What a rank other than 0 does for the whole life of the program.
void serve_jobs();

// OpenMP threads of each rank when neither OMP_NUM_THREADS nor --threads
// says: the cores this rank is bound to, or (not bound) the node's cores
// shared among the ranks on that node.
int default_threads_per_rank();

}  // namespace rockdem::mpi

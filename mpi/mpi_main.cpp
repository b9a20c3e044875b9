// The rockdem command line in a build with MPI. Started by mpirun (or srun),
// rank 0 runs the command and the other ranks run the jobs it hands out
// (mpi/mpi_farm.hpp); started on its own, it is the plain command line and
// MPI is never initialised.
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <utility>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "core/parallel.hpp"
#include "mpi/mpi_farm.hpp"

namespace {

// The variables the usual launchers set in every process they start.
bool started_by_an_mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  rockdem::app::set_up_process();
  if (!started_by_an_mpi_launcher()) return rockdem::app::run_command_line(argc, argv);

  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (!std::getenv("OMP_NUM_THREADS"))
    rockdem::set_thread_count(rockdem::mpi::default_threads_per_rank());

  rockdem::app::RankLayout layout = rockdem::mpi::gather_rank_layout();
  int code = 0;
  if (rank == 0) {
    rockdem::mpi::MpiFarm farm(rank, size, std::move(layout));
    if (size > 1) rockdem::app::set_farm_backend(&farm);
    try {
      code = rockdem::app::run_command_line(argc, argv);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "rockdem: error: %s\n", e.what());
      code = rockdem::app::kErrorExit;
    }
    rockdem::app::set_farm_backend(nullptr);
    farm.stop_workers();
  } else {
    // mpirun passes a Ctrl-C or a time limit's SIGTERM on to every rank:
    // each rank's running test stops with a checkpoint, as rank 0's does,
    // and rank 0 alone says so.
    rockdem::app::stop_runs_on_interrupt(false);
    rockdem::mpi::serve_jobs();
  }
  MPI_Finalize();
  return code;
}

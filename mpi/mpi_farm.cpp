#include "mpi/mpi_farm.hpp"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/serialize.hpp"

namespace rockdem::mpi {

namespace {

enum Tag : int { kJob = 1, kResult = 2, kStop = 3 };

// Waits for a message without spinning: Open MPI's blocking receive polls
// a core at 100 %, which would take it from the simulations beside it.
MPI_Status wait_for(int source, int tag) {
  MPI_Status st;
  for (int flag = 0;;) {
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
    if (flag) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::string receive(const MPI_Status& probed) {
  int n = 0;
  MPI_Get_count(&probed, MPI_BYTE, &n);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

void send(const std::string& bytes, int to, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD);
}

std::string job_message(std::uint64_t k, const std::string& kind, const std::string& input,
                        int threads) {
  ArchiveWriter w;
  w.put(k);
  w.put(kind);
  w.put(input);
  w.put(threads);
  return w.bytes();
}

}  // namespace

void MpiFarm::run(const std::string& kind, const app::FarmInputs& inputs, const app::FarmPlan& plan,
                  const app::FarmDone& done) {
  const std::size_t n = inputs.count;
  if (n == 0) return;
  // Each rank's jobs run on its own threads (OMP_NUM_THREADS, or its share
  // of its node's cores), unless the command asked for a count (--threads
  // changed rank 0's): then on that many everywhere.
  app::RankLayout layout = layout_;
  const bool laid_out = layout.node_of_rank.size() == static_cast<std::size_t>(size_);
  const int asked = plan.threads_per_job > 0 ? plan.threads_per_job : thread_count();
  if (!laid_out || plan.threads_per_job > 0 || asked != layout.threads_of_rank[0])
    layout.threads_of_rank.assign(static_cast<std::size_t>(size_), asked);
  // Each job holds its specimen: on a node, no more at once than its
  // memory holds, and the ranks with jobs take the waiting ones' threads.
  // A rank that finishes gets the next job, so the ranks left out stay out
  // and the count per node holds.
  std::vector<bool> takes(static_cast<std::size_t>(size_), true);
  std::vector<int> threads = layout.threads_of_rank;
  if (plan.spheres_per_job > 0 && laid_out) {
    const app::RanksWithJobs r = app::ranks_with_jobs(plan.spheres_per_job, layout);
    takes = r.takes;
    threads = r.threads;
    for (const std::string& note : r.notes)  // once: a calibration runs the farm at each step
      if (said_.insert(note).second) std::fprintf(stderr, "rockdem: %s\n", note.c_str());
  }
  std::atomic<std::size_t> next{0};

  // Rank 0's own share: a thread that takes the next job like any rank.
  std::mutex m;
  std::deque<std::pair<std::size_t, app::FarmResult>> finished_here;
  std::atomic<bool> local_done{false};
  std::thread local([&] {
    for (std::size_t k; (k = next++) < n;) {
      app::FarmResult r = app::run_farm_job(kind, inputs.make(k), threads[0]);
      std::lock_guard<std::mutex> lock(m);
      finished_here.emplace_back(k, std::move(r));
    }
    local_done = true;
  });

  int busy = 0;  // ranks with a job
  auto hand_out = [&](int to) {
    const std::size_t k = next++;
    if (k >= n) return;
    send(job_message(k, kind, inputs.make(k), threads[static_cast<std::size_t>(to)]), to, kJob);
    ++busy;
  };
  for (int r = 1; r < size_; ++r)
    if (takes[static_cast<std::size_t>(r)]) hand_out(r);

  // Results as they come, from the ranks and from the thread here; done()
  // is called on this thread only. If done() throws (the results cannot be
  // written), no new job is handed out, the running ones are waited for,
  // and the error is passed on.
  std::exception_ptr failure;
  auto deliver = [&](std::size_t k, const app::FarmResult& r) {
    if (failure) return;
    try {
      done(k, r);
    } catch (...) {
      failure = std::current_exception();
      next = n;
    }
  };
  for (;;) {
    int flag = 0;
    MPI_Status st;
    if (busy > 0) MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      const std::string message = receive(st);
      ArchiveReader in(message);
      --busy;
      const auto k = in.get<std::uint64_t>();
      app::FarmResult r;
      in.get(r.ok);
      in.get(r.ok ? r.output : r.error);
      deliver(static_cast<std::size_t>(k), r);
      hand_out(st.MPI_SOURCE);
      continue;
    }
    std::unique_lock<std::mutex> lock(m);
    if (!finished_here.empty()) {
      auto [k, r] = std::move(finished_here.front());
      finished_here.pop_front();
      lock.unlock();
      deliver(k, r);
      continue;
    }
    // Every job answered: no rank busy, the thread here done, its queue empty.
    if (busy == 0 && local_done) break;
    lock.unlock();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  local.join();
  if (failure) std::rethrow_exception(failure);
}

void MpiFarm::stop_workers() {
  for (int r = 1; r < size_; ++r) send(std::string(), r, kStop);
}

void serve_jobs() {
  for (;;) {
    const MPI_Status st = wait_for(0, MPI_ANY_TAG);
    const std::string bytes = receive(st);
    if (st.MPI_TAG == kStop) return;
    ArchiveReader in(bytes);
    const auto k = in.get<std::uint64_t>();
    const auto kind = in.get<std::string>();
    const auto input = in.get<std::string>();
    const auto threads = in.get<int>();
    const app::FarmResult r = app::run_farm_job(kind, input, threads);
    ArchiveWriter out;
    out.put(k);
    out.put(r.ok);
    out.put(r.ok ? r.output : r.error);
    send(out.bytes(), 0, kResult);
  }
}

app::RankLayout gather_rank_layout() {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // A node is named by its lowest world rank.
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int leader = rank;
  MPI_Allreduce(MPI_IN_PLACE, &leader, 1, MPI_INT, MPI_MIN, node);
  MPI_Comm_free(&node);
  const MemoryLimit shared = shared_memory_limit();
  const double memory[2] = {shared.bytes, shared.what == kMachineMemory ? 0.0 : 1.0};
  // This rank's threads, the cores it may run on, its node's cores.
  const int cores[3] = {thread_count(), processor_count(),
                        std::max(1, static_cast<int>(std::thread::hardware_concurrency()))};
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int length = 0;
  MPI_Get_processor_name(name, &length);

  const std::size_t n = static_cast<std::size_t>(size);
  std::vector<int> leaders(n), counts(3 * n);
  std::vector<double> memories(2 * n);
  std::vector<char> names(n * MPI_MAX_PROCESSOR_NAME);
  MPI_Gather(&leader, 1, MPI_INT, leaders.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Gather(cores, 3, MPI_INT, counts.data(), 3, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Gather(memory, 2, MPI_DOUBLE, memories.data(), 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  MPI_Gather(name, MPI_MAX_PROCESSOR_NAME, MPI_CHAR, names.data(), MPI_MAX_PROCESSOR_NAME, MPI_CHAR,
             0, MPI_COMM_WORLD);
  app::RankLayout layout;
  if (rank != 0) return layout;
  std::vector<int> node_of_leader(n, -1);
  for (std::size_t r = 0; r < n; ++r) {
    int& node = node_of_leader[static_cast<std::size_t>(leaders[r])];
    const MemoryLimit limit{memories[2 * r],
                            memories[2 * r + 1] == 0.0 ? kMachineMemory : kCgroupMemory};
    if (node < 0) {
      node = static_cast<int>(layout.node_memory.size());
      layout.node_memory.push_back(limit);
      layout.node_cores.push_back(counts[3 * r + 2]);
      layout.node_names.emplace_back(&names[r * MPI_MAX_PROCESSOR_NAME]);
    } else if (limit.bytes < layout.node_memory[static_cast<std::size_t>(node)].bytes) {
      layout.node_memory[static_cast<std::size_t>(node)] = limit;
    }
    layout.node_of_rank.push_back(node);
    layout.threads_of_rank.push_back(counts[3 * r]);
    layout.cores_of_rank.push_back(counts[3 * r + 1]);
  }
  return layout;
}

int default_threads_per_rank() {
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int ranks_here = 1;
  MPI_Comm_size(node, &ranks_here);
  MPI_Comm_free(&node);
  const int visible = processor_count();
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (visible < cores) return visible;  // bound to these cores by the launcher
  return std::max(1, cores / ranks_here);
}

}  // namespace rockdem::mpi

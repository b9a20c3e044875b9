#include "mpi/mpi_farm.hpp"

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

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

void MpiFarm::run(const std::string& kind, const std::vector<std::string>& inputs,
                  const app::FarmPlan& plan, const app::FarmDone& done) {
  const std::size_t n = inputs.size();
  if (n == 0) return;
  const int threads = plan.threads_per_job > 0 ? plan.threads_per_job : thread_count();
  std::atomic<std::size_t> next{0};

  // Rank 0's own share: a thread that takes the next job like any rank.
  std::mutex m;
  std::deque<std::pair<std::size_t, app::FarmResult>> finished_here;
  std::atomic<bool> local_done{false};
  std::thread local([&] {
    for (std::size_t k; (k = next++) < n;) {
      app::FarmResult r = app::run_farm_job(kind, inputs[k], threads);
      std::lock_guard<std::mutex> lock(m);
      finished_here.emplace_back(k, std::move(r));
    }
    local_done = true;
  });

  int busy = 0;  // ranks with a job
  auto hand_out = [&](int to) {
    const std::size_t k = next++;
    if (k >= n) return;
    send(job_message(k, kind, inputs[k], threads), to, kJob);
    ++busy;
  };
  for (int r = 1; r < size_; ++r) hand_out(r);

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

int default_threads_per_rank() {
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int ranks_here = 1;
  MPI_Comm_size(node, &ranks_here);
  MPI_Comm_free(&node);
  const int visible = std::max(1, omp_get_num_procs());
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (visible < cores) return visible;  // bound to these cores by the launcher
  return std::max(1, cores / ranks_here);
}

}  // namespace rockdem::mpi

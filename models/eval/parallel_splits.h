// Runs one job per split on a pool of worker threads (the evaluation's
// harnesses): job s's result lands at index s whatever thread ran it, so
// results do not depend on the thread count. Each worker limits OpenBLAS,
// and libtorch if the plugin is open, to one thread; the worker does not open
// the plugin itself: work that reaches libtorch opens it in a scope of its
// own (TrainSimulators, a torch DQN backend's training) or was loaded before
// the workers start (a TorchScript encoder), so an evaluation that needs no
// libtorch never loads it.
//
// Errors: the first failing split's status, in split order.
// Thread-safety: `run` is called concurrently for different splits;
// `progress` (done, total) under a lock.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "common/status.h"
#include "models/learn/torch_threads.h"

namespace screener {

template <typename T>
Result<std::vector<T>> RunSplitsInParallel(std::size_t count, int threads,
                                           const std::function<Result<T>(std::size_t)>& run,
                                           const std::function<void(int, int)>& progress) {
  std::vector<Result<T>> outputs(count, Status::Internal("not run"));
  std::atomic<std::size_t> next{0};
  int done = 0;
  std::mutex mu;
  auto worker = [&] {
    TorchThreadsScope one(1, TorchThreadsScope::Libtorch::kIfOpen);
    for (std::size_t s = next++; s < count; s = next++) {
      outputs[s] = run(s);
      std::lock_guard<std::mutex> lock(mu);
      progress(++done, static_cast<int>(count));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  std::vector<T> out;
  for (auto& o : outputs) {
    SCREENER_RETURN_IF_ERROR(o.status());
    out.push_back(std::move(o).value());
  }
  return out;
}

}  // namespace screener

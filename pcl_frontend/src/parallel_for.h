#pragma once

// The front end's loops over independent items on several threads: each thread takes one
// contiguous block of [0, count) and writes only its own items' results, so the results are
// the same for any number of threads.

#include <algorithm>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace fcgrasp::frontend::internal {

/// Calls body(begin, end) on `threads` blocks of [0, count) (0: one per core), each on its own
/// thread (the first on the caller's). Blocks smaller than `grain` items are not worth a thread.
template <class Body>
void ParallelFor(int count, int threads, Body&& body, int grain = 64) {
  int t = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  t = std::max(1, std::min(t, count / std::max(1, grain)));
  if (t <= 1) {
    body(0, count);
    return;
  }
  std::vector<std::thread> pool;
  // A block's exception is the caller's, after every thread has joined (one escaping a thread
  // would end the process).
  std::vector<std::exception_ptr> failed(t);
  const auto block = [&](int k) { return static_cast<int>(static_cast<long>(count) * k / t); };
  const auto run = [&](int k) {
    try {
      body(block(k), block(k + 1));
    } catch (...) {
      failed[k] = std::current_exception();
    }
  };
  for (int k = 1; k < t; ++k) {
    try {
      pool.emplace_back(run, k);
    } catch (const std::system_error&) {
      run(k);  // no thread to be had: this block on the caller's
    }
  }
  run(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : failed) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace fcgrasp::frontend::internal

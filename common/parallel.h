#pragma once
// Independent jobs 0..count−1 on a small pool: each job writes its own result slot, so the
// outcome never depends on the scheduling. The campaign's scenarios, the tuner's start-point
// runs and the report's figures use it. (tuning/black_box_tuner keeps its own: it depends on
// nothing in the project.)
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace ecpd {

// Runs job(i) for every i on `threads` threads (0 = one per core; the calling thread takes
// part). An exception from a job does not stop the others; the first one in index order is
// rethrown when all are done.
template <class Job>
void parallelFor(std::size_t count, unsigned threads, Job job) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        job(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < std::min<std::size_t>(threads, count); ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace ecpd

#include "util/parallel.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

#include "util/execution.h"

namespace meshemd {

int default_threads() {
  if (const int t = detail::execution().threads; t >= 1) return std::min(t, 64);
  const unsigned h = std::thread::hardware_concurrency();
  return h == 0 ? 1 : static_cast<int>(std::min(h, 8u));
}

void parallel_chunks(std::int64_t n, const std::function<void(std::int64_t, std::int64_t)>& body, int threads,
                     std::int64_t min_chunk) {
  if (n <= 0) return;
  if (threads <= 0) threads = default_threads();
  const std::int64_t by_size = std::max<std::int64_t>(1, n / std::max<std::int64_t>(1, min_chunk));
  const int k = static_cast<int>(std::min<std::int64_t>(threads, by_size));
  if (k <= 1) {
    body(0, n);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<size_t>(k));
  const ExecutionPolicy policy = detail::execution();
  auto run = [&](int c) {
    const detail::ExecutionScope inherited(policy, true);  // (the calling thread's own, again)
    const std::int64_t b = n * c / k, e = n * (c + 1) / k;
    try {
      body(b, e);
    } catch (...) {
      errors[static_cast<size_t>(c)] = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(static_cast<size_t>(k - 1));
  for (int c = 1; c < k; ++c) workers.emplace_back(run, c);
  run(0);
  for (auto& w : workers) w.join();
  for (auto& err : errors)
    if (err) std::rethrow_exception(err);
}

}  // namespace meshemd

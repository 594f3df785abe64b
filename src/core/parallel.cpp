#include "cellplan/parallel.h"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace cellplan {

int worker_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned cores = std::thread::hardware_concurrency();
  return static_cast<int>(std::clamp(cores, 1u, 16u));
}

void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t, std::size_t, int)>& body) {
  const std::size_t blocks = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(threads, 1)));
  if (blocks <= 1) {
    if (n > 0) body(0, n, 0);
    return;
  }
  std::vector<std::exception_ptr> errors(blocks);
  std::vector<std::thread> pool;
  pool.reserve(blocks - 1);
  auto run = [&](std::size_t b) {
    try {
      body(b * n / blocks, (b + 1) * n / blocks, static_cast<int>(b));
    } catch (...) {
      errors[b] = std::current_exception();
    }
  };
  for (std::size_t b = 1; b < blocks; ++b) pool.emplace_back(run, b);
  run(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace cellplan

// Work split over threads without changing a result: the index range is cut into
// contiguous blocks, each block's results are written by index, and the caller combines
// them in index order. The answer is the same for any number of threads.
#pragma once

#include <cstddef>
#include <functional>

namespace cellplan {

/// The threads to use for `requested` (0: the machine's cores, at most 16).
int worker_threads(int requested);

/// Runs body(begin, end, worker) over [0, n) cut into at most `threads` contiguous blocks,
/// worker in [0, threads). Returns when all are done; an exception of a block is rethrown
/// (the one of the lowest block first).
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t, std::size_t, int)>& body);

}  // namespace cellplan

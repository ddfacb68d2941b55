#pragma once
/// \file parallel.h
/// Data-parallel loops over independent elements (faces, vertices) on the machine's cores.
#include <cstdint>
#include <functional>

namespace meshemd {

/// Number of threads parallel_chunks uses by default: the calling thread's execution policy's
/// (ExecutionPolicy::threads) if >= 1, else the hardware's, at most 8; 1 if unknown.
int default_threads();

/// Runs body(begin, end) on contiguous chunks of [0, n), one per thread (the calling thread
/// takes the first), and returns when all are done. Every index is in exactly one chunk, so a
/// body that writes only its own elements gives the same result as a serial loop. Below
/// `min_chunk` elements per thread fewer threads are used (down to a plain call). An exception
/// thrown by a chunk is rethrown after all chunks finished.
void parallel_chunks(std::int64_t n, const std::function<void(std::int64_t, std::int64_t)>& body, int threads = 0,
                     std::int64_t min_chunk = 2048);

}  // namespace meshemd

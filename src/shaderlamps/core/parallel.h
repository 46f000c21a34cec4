// A minimal parallel loop over index ranges for CPU-bound work (ray casting, blending).
#pragma once

#include <cstddef>
#include <functional>

namespace shaderlamps {

// Runs f(begin, end) over [0, count) in contiguous chunks on `num_threads` threads
// (0 = hardware concurrency). An exception thrown by f stops the loop and is rethrown.
void ParallelFor(size_t count, int num_threads, const std::function<void(size_t, size_t)>& f);

// The thread count that 0 stands for.
int DefaultThreadCount();

}  // namespace shaderlamps

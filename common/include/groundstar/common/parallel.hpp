#pragma once
// A minimal parallel loop: no pool, threads are started per call. Meant for coarse work
// (rows of a grid, independent queries) where each call runs for milliseconds or more.

#include <cstddef>
#include <functional>

namespace groundstar {

/// Worker threads to use for `requested`: `requested` itself when > 0; otherwise (0 or
/// negative) every hardware thread this process may run on (its CPU affinity mask, so
/// `taskset` is honoured), at least 1.
[[nodiscard]] int resolve_threads(int requested);

/// Runs f(i) for every i in [0, n) on up to `threads` threads (the calling thread is one of
/// them; threads <= 1 or n <= 1 runs inline, in order). Indices are handed out in
/// increasing order from an atomic counter. Blocks until all are done. If any call throws,
/// the remaining indices are skipped and the exception of the smallest failing index is
/// rethrown on the calling thread.
///
/// Every index below the smallest failing one has run, so for an `f` whose failures do not
/// depend on timing the rethrown exception is the one a serial loop would throw. If the
/// system cannot start more threads, the loop runs on those it has (at least the caller).
void parallel_for(std::size_t n, int threads, const std::function<void(std::size_t)>& f);

}  // namespace groundstar

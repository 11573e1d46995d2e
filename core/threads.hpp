// Thread counts: the one rule every parallel part of bfar (BatchDetector, the
// simulator, the grid search, the CLI's --threads) uses to turn a request into
// a number of threads.
#pragma once

namespace bfar {

/// Largest accepted thread count (BatchDetector, BFAR_THREADS).
inline constexpr int kMaxThreads = 1024;

/// Threads to use: `requested` if > 0, else BFAR_THREADS if set and not
/// empty (a positive integer; anything else is a ConfigError naming
/// BFAR_THREADS and the value), else the number of cores this process may
/// use (oneTBB's default concurrency, which honours the affinity mask).
/// A negative `requested`, or a count above kMaxThreads, is a ConfigError
/// (field "threads", or "BFAR_THREADS" for the variable).
int resolve_thread_count(int requested = 0);

}  // namespace bfar

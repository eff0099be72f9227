#pragma once
// Work over independent items on a few threads, with results kept in item order by
// the caller (each item writes only its own slot), so the output is the same for
// any number of threads.

#include <cstddef>
#include <functional>

namespace proofline {

/// `requested` threads, or one per core when it is 0 or less; at least 1.
std::size_t thread_count(int requested);

/// Calls work(i) once for every i in [begin, end), on up to `threads` threads (the
/// calling thread is one of them). When calls throw, the remaining items are not
/// started and the exception of the lowest item that threw is rethrown.
void parallel_for(std::size_t begin, std::size_t end, std::size_t threads,
                  const std::function<void(std::size_t)>& work);

}  // namespace proofline

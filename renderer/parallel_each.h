// A loop over independent items on several threads whose failure does not depend on the threads:
// for loading a scene's files, each of which can be the one that is wrong.
#pragma once

#include <cstddef>
#include <exception>
#include <vector>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace inkgrid {

/// Runs body(i) for every i in [0, count), on up to `threads` threads at once (0: all cores).
/// When some throw, every other item still runs, and the exception of the lowest i is rethrown:
/// the same files give the same message however the items fall on the threads.
template <class Body>
void parallel_each(std::size_t count, int threads, Body&& body) {
    if (count == 0) return; // no arena, so no thread started, for a scene without such files
    std::vector<std::exception_ptr> failed(count);
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(std::size_t(0), count, [&](std::size_t i) {
            try {
                body(i);
            } catch (...) {
                failed[i] = std::current_exception();
            }
        });
    });
    for (const std::exception_ptr& e : failed)
        if (e) std::rethrow_exception(e);
}

} // namespace inkgrid

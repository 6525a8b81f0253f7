#include "apps/progress.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include <unistd.h>

namespace inkgrid {

ProgressPrinter::ProgressPrinter(const RenderProgress& progress, bool quiet)
    : progress_(progress), terminal_(::isatty(STDERR_FILENO) != 0) {
    if (!quiet) thread_ = std::thread([this] { run(); });
}

ProgressPrinter::~ProgressPrinter() {
    stop();
}

void ProgressPrinter::stop() {
    if (!thread_.joinable()) return;
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
    if (terminal_) std::fprintf(stderr, "\r\033[K");
}

void ProgressPrinter::begin_part(std::size_t index, std::size_t count) {
    parts_ = count;
    part_ = index;
}

void ProgressPrinter::run() {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    int next_plain_quarter = 1; // plain output: a line at 25, 50, 75 %
    for (;;) {
        {
            std::unique_lock lock(mutex_);
            if (wake_.wait_for(lock, std::chrono::milliseconds(100), [this] { return stop_; }))
                return;
        }
        const std::int64_t total = progress_.tiles_total.load();
        const std::int64_t done = progress_.tiles_done.load();
        if (total <= 0) continue;
        const double fraction =
            (double(part_.load()) + double(done) / double(total)) / double(parts_.load());
        const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
        const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
        if (terminal_) {
            std::fprintf(stderr, "\rrendering %3d%%  elapsed %.1f s  ETA %.1f s\033[K",
                         int(100 * fraction), elapsed, eta);
        } else if (const int quarter = std::min(3, int(4.0 * fraction));
                   quarter >= next_plain_quarter && elapsed > 1.0) {
            // The last quarter passed, once: a render past half at its first second says 50 %.
            std::fprintf(stderr, "rendering %d%%, elapsed %.1f s, ETA %.1f s\n", 25 * quarter,
                         elapsed, eta);
            next_plain_quarter = quarter + 1;
        }
        std::fflush(stderr);
    }
}

} // namespace inkgrid

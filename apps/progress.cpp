#include "apps/progress.h"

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
    stop_ = true;
    thread_.join();
    if (terminal_) std::fprintf(stderr, "\r\033[K");
}

void ProgressPrinter::run() {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    int next_plain_quarter = 1; // plain output: a line at 25, 50, 75 %
    while (!stop_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const std::int64_t total = progress_.tiles_total.load();
        const std::int64_t done = progress_.tiles_done.load();
        if (total <= 0) continue;
        const double fraction = double(done) / double(total);
        const double elapsed = std::chrono::duration<double>(clock::now() - start).count();
        const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
        if (terminal_) {
            std::fprintf(stderr, "\rrendering %3d%%  elapsed %.1f s  ETA %.1f s\033[K",
                         int(100 * fraction), elapsed, eta);
        } else if (next_plain_quarter < 4 && fraction >= 0.25 * next_plain_quarter &&
                   elapsed > 1.0) {
            std::fprintf(stderr, "rendering %d%%, elapsed %.1f s, ETA %.1f s\n",
                         25 * next_plain_quarter, elapsed, eta);
            while (next_plain_quarter < 4 && fraction >= 0.25 * next_plain_quarter)
                ++next_plain_quarter;
        }
        std::fflush(stderr);
    }
}

} // namespace inkgrid

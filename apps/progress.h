// Progress on stderr while a render runs: one updating line on a terminal, a few plain lines
// otherwise. Workers only bump the renderer's counter; this thread does all the printing.
#pragma once

#include "renderer/render.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace inkgrid {

class ProgressPrinter {
  public:
    /// Starts printing unless `quiet`.
    ProgressPrinter(const RenderProgress& progress, bool quiet);
    ~ProgressPrinter();
    /// Stops printing and clears the updating line, at once: the printing thread waits on a
    /// condition, not in a sleep that would hold up the end of every render by up to a tick.
    void stop();
    /// For a render in parts (a model sheet's panels): part `index` of `count` now renders, and
    /// the progress is that of the whole.
    void begin_part(std::size_t index, std::size_t count);

  private:
    void run();

    const RenderProgress& progress_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool stop_ = false; ///< guarded by mutex_
    std::thread thread_;
    bool terminal_ = false;
    std::atomic<std::size_t> part_{0}, parts_{1};
};

} // namespace inkgrid

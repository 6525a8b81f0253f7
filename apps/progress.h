// Progress on stderr while a render runs: one updating line on a terminal, a few plain lines
// otherwise. Workers only bump the renderer's counter; this thread does all the printing.
#pragma once

#include "renderer/render.h"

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

  private:
    void run();

    const RenderProgress& progress_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool stop_ = false; ///< guarded by mutex_
    std::thread thread_;
    bool terminal_ = false;
};

} // namespace inkgrid

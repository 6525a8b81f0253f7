// Progress on stderr while a render runs: one updating line on a terminal, a few plain lines
// otherwise. Workers only bump the renderer's counter; this thread does all the printing.
#pragma once

#include "renderer/render.h"

#include <atomic>
#include <thread>

namespace inkgrid {

class ProgressPrinter {
  public:
    /// Starts printing unless `quiet`.
    ProgressPrinter(const RenderProgress& progress, bool quiet);
    ~ProgressPrinter();
    /// Stops printing and clears the updating line.
    void stop();

  private:
    void run();

    const RenderProgress& progress_;
    std::atomic<bool> stop_{false};
    std::thread thread_;
    bool terminal_ = false;
};

} // namespace inkgrid

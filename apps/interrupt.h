// SIGINT and SIGTERM as a request to stop: the handler only sets a flag, which the renderer
// reads between blocks, so that the process can stop within a second, write nothing half done
// and exit with the conventional status 128 + signal.
#pragma once

#include <atomic>

namespace inkgrid {

/// Installs the handlers for its lifetime (one at a time). A second signal kills the process at
/// once, for a user who does not want to wait, once it has removed the temporary files of any
/// output being written (remove_pending_temporaries()).
class InterruptHandler {
  public:
    InterruptHandler();
    ~InterruptHandler();
    InterruptHandler(const InterruptHandler&) = delete;
    InterruptHandler& operator=(const InterruptHandler&) = delete;

    /// Set once a signal has arrived; give it to RenderOptions::cancel.
    const std::atomic<bool>& flag() const;
    /// The signal that arrived, or 0.
    int signal() const;
};

/// "SIGINT", "SIGTERM" or "signal N".
const char* signal_name(int signal);

} // namespace inkgrid

// A render stopped on request (SIGINT, SIGTERM) before it had anything to show.
#pragma once

#include <stdexcept>

namespace inkgrid {

/// Thrown when the cancel flag of RenderOptions is set while the scene is being prepared (the
/// BVH build); a cancelled frame returns what it has instead (RenderResult::complete false).
class RenderCancelled : public std::runtime_error {
  public:
    RenderCancelled() : std::runtime_error("cancelled") {}
};

} // namespace inkgrid

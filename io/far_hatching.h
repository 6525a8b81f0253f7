// A warning for scenes so far from the origin that float hit points break up their hatching.
#pragma once

#include "renderer/scene.h"

#include <optional>
#include <string>

namespace inkgrid {

/// Hit points are single-precision floats (Embree's), so their step grows with the distance
/// from the origin: about 1/100 of a unit at 100,000 units, 1/16 at a million. Once it is more
/// than an eighth of a style's smallest gap (its darkest, hatch.gap times grid.scale) the lines
/// come out as uneven bars, wherever the grid is anchored. The warning names the first such
/// object (a patterned style only: phong and flat draw no lines), how far it reaches and both
/// lengths, and counts the others; nothing when every object is near enough. Only the part of an
/// object near enough to the camera for its lines to be wider than a pixel counts: farther, the
/// lines are filtered to their mean density, broken or not.
std::optional<std::string> far_hatching_warning(const Scene& scene);

} // namespace inkgrid

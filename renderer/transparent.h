// The rendered image without its background, for compositing over other pictures.
#pragma once

#include "renderer/image.h"

#include <glm/vec3.hpp>

namespace inkgrid {

/// The beauty image with the scene's background taken out, as premultiplied RGBA: each pixel's
/// colour without the background's share, and its coverage (the alpha AOV) as the fourth
/// channel. Composited over the background, it gives the beauty image back.
/// Exact because every sample is linear in the background: it is the background, a shaded
/// surface, or either with outline ink mixed over it, so the background's weight in a pixel is
/// 1 - alpha. Tiles left black by an interrupted render come out fully transparent.
/// Throws std::invalid_argument unless `beauty` has 3 channels and `alpha` 1, of the same size.
Image transparent_image(const Image& beauty, const Image& alpha, glm::vec3 background);

} // namespace inkgrid

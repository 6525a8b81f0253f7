#include "renderer/transparent.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

namespace inkgrid {

Image transparent_image(const Image& beauty, const Image& alpha, glm::vec3 background) {
    if (!beauty.has_shape(beauty.width, beauty.height, 3) ||
        !alpha.has_shape(beauty.width, beauty.height, 1))
        throw std::invalid_argument("transparent_image: a 3-channel beauty and a 1-channel "
                                    "alpha of the same size are needed");
    Image out = Image::uninitialised(beauty.width, beauty.height, 4);
    const std::size_t pixels = std::size_t(beauty.width) * std::size_t(beauty.height);
    for (std::size_t i = 0; i < pixels; ++i) {
        const float a = std::clamp(alpha.pixels[i], 0.0f, 1.0f);
        for (int c = 0; c < 3; ++c) {
            // Rounding can leave a hair below 0 where the pixel is all background.
            const float own = beauty.pixels[3 * i + c] - (1.0f - a) * background[c];
            out.pixels[4 * i + c] = std::max(own, 0.0f);
        }
        out.pixels[4 * i + 3] = a;
    }
    return out;
}

} // namespace inkgrid

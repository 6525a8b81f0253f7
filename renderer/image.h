// A float image in memory: the renderer's output format, linear values, rows top to bottom.
#pragma once

#include <cstddef>
#include <vector>

namespace inkgrid {

struct Image {
    int width = 0;
    int height = 0;
    int channels = 0;
    std::vector<float> pixels; ///< width * height * channels, interleaved

    Image() = default;
    Image(int w, int h, int c) : width(w), height(h), channels(c), pixels(std::size_t(w) * h * c) {}

    float* at(int x, int y) { return pixels.data() + (std::size_t(y) * width + x) * channels; }
    const float* at(int x, int y) const {
        return pixels.data() + (std::size_t(y) * width + x) * channels;
    }
};

} // namespace inkgrid

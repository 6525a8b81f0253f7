// A cut-out's coverage: where a texture says its surface is there.
#pragma once

#include "renderer/scene.h"

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

namespace inkgrid {

/// One channel of an image kept at full resolution in 8-bit codes, read bilinearly at a point.
/// A mask is sharp wherever it is magnified: at a threshold of 0.5 the edge between a covered
/// texel and an empty one runs halfway between their centres, so that a cut-out keeps its shape
/// at any distance, as an alpha test does on a GPU.
class CoverageMask {
  public:
    /// `codes`: width x height values from 0 (no surface) to 255 (all surface), the top row
    /// first. Throws std::invalid_argument unless there are width x height of them, both > 0.
    CoverageMask(int width, int height, std::vector<std::uint8_t> codes);

    /// Reads the coverage of `texture`'s file: its alpha channel, or where it has none (a grey or
    /// colour mask) the mean of its channels, as they are stored (an sRGB grey of 128 is 0.5).
    /// Throws TextureFileError when the file cannot be read or holds texels no texture may.
    static CoverageMask read(const Texture& texture);

    /// The coverage at (u, v), from 0 to 1: (0, 0) is the image's bottom left corner, and the
    /// image repeats in both directions.
    float at(glm::vec2 uv) const;

    /// The bytes a mask of width x height texels holds.
    static double stored_bytes(int width, int height) { return double(width) * double(height); }

    int width() const { return width_; }
    int height() const { return height_; }

  private:
    int width_ = 0, height_ = 0;
    float inverse_width_ = 0.0f, inverse_height_ = 0.0f;
    std::vector<std::uint8_t> codes_;
};

} // namespace inkgrid

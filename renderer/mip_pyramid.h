// A texture's MIP levels held in memory as linear RGB (in half floats: half_texel.h), looked up
// with anisotropic trilinear filtering: the default texture filter. Pure math on a texel array;
// reading the file is the caller's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "renderer/half_texel.h"

namespace inkgrid {

/// The most probes a lookup spreads along its footprint's long axis; longer footprints are
/// blurred across instead (as GPUs do with 8x or 16x anisotropic filtering).
inline constexpr int kMaxAnisotropy = 8;

/// Lanes of a lookup over a packet: MipPyramid::lookup_lanes() takes up to this many at once.
inline constexpr int kMipLanes = 16;

/// Footprints of up to kMipLanes lookups, one lane each, in the terms of MipPyramid::lookup().
struct MipFootprints {
    float s[kMipLanes], t[kMipLanes];
    float dsdx[kMipLanes], dtdx[kMipLanes], dsdy[kMipLanes], dtdy[kMipLanes];
};

class MipPyramid {
  public:
    /// Level 0 is `texels` (width x height, rows top to bottom, linear RGB). Each next level
    /// halves both sides (rounding down, to 1 at least); a texel of it is the exact mean of the
    /// area it covers in the level above, wrapping around the edges as the texture repeats. Each
    /// level is computed in float from the float one above, and only then rounded to halves, so
    /// that the rounding does not add up from level to level.
    MipPyramid(int width, int height, const std::vector<glm::vec3>& texels);

    /// Fills `row` (`width` texels) with row `y` of level 0; MipPyramid() calls it once for each
    /// row, top to bottom. May throw, which the constructor passes on.
    using RowReader = std::function<void(int y, glm::vec3* row)>;
    /// The same pyramid, its level 0 read a row at a time, so that no float copy of the whole
    /// image is ever held: a large texture is built in its halves, the float copy of level 1 and
    /// of level 2, and a few rows (stored_bytes() + build_bytes()).
    MipPyramid(int width, int height, const RowReader& read_row);

    /// The colour averaged over a footprint centred on (s, t) and spanned by the derivatives
    /// (ds/dx, dt/dx) and (ds/dy, dt/dy), in texture coordinates ([0,1)^2 is the image, t down,
    /// repeating). Up to kMaxAnisotropy trilinear probes along the longer derivative, each at
    /// the MIP level whose texels match the probes' spacing or the shorter derivative.
    glm::vec3 lookup(glm::vec2 st, glm::vec2 dx, glm::vec2 dy) const;

    /// lookup() for every lane whose bit is set in `lanes` (bit i for lane i): rgb[c][i] gets
    /// channel c of lane i's colour, and the other lanes are left as they are. The footprints,
    /// probe positions and texel indices are computed for all lanes at once; only the texel
    /// loads go lane by lane.
    void lookup_lanes(const MipFootprints& in, std::uint32_t lanes,
                      float (&rgb)[3][kMipLanes]) const;

    /// The bytes a pyramid of a width x height texture keeps its texels in, all levels and
    /// their tiles' padding: for a memory budget, before the texture is read.
    static double stored_bytes(int width, int height);
    /// The most memory building such a pyramid takes besides stored_bytes(): the float copies of
    /// two levels and the rows being shrunk.
    static double build_bytes(int width, int height);

    int levels() const { return int(levels_.size()); }
    int width(int level) const { return levels_[std::size_t(level)].width; }
    int height(int level) const { return levels_[std::size_t(level)].height; }
    /// A texel as stored, wrapping x and y: to_half_texel() of its exact value.
    glm::vec3 texel(int level, int x, int y) const;

  private:
    /// A level's texels, in tiles of 8 x 8 texels, the tiles by rows and each tile's
    /// texels by rows, so that a tile's row is one 64-byte cache line. A bilinear lookup reads
    /// two neighbouring rows, which here are 64 bytes apart rather than a whole level's row: in
    /// plain rows a 512-texel level's rows are 4 KB apart and all fall in the same sets of the
    /// L1 cache. Edge tiles are padded; the padding is never read.
    struct Level {
        int width = 0, height = 0;
        std::vector<HalfTexel> texels;
    };

    std::vector<Level> levels_;
};

} // namespace inkgrid

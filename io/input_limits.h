// The limits inkgrid puts on its input, in one place so that the loaders, the command line and
// docs/robustness.md agree. Each is far above what a real scene needs and far below what would
// crash, stall or exhaust a renderer that trusted the file.
#pragma once

#include <cstddef>
#include <cstdint>

namespace inkgrid::limits {

/// Largest |coordinate| of a vertex, a sphere or anything else in world space. Embree silently
/// drops geometry beyond about 1.8e18, and float precision is useless long before.
inline constexpr double kMaxCoordinate = 1e15;

/// Most lights in a scene: every camera sample traces a shadow ray to each, so a file of a
/// million lights would stall the render, not light it.
inline constexpr std::size_t kMaxLights = 1024;

/// Deepest nesting of JSON arrays and objects in a scene file. A real scene needs 5
/// (/objects/0/style/grid/rotate); nlohmann-json parses any depth but copies, compares and
/// destroys deep values recursively, which overflows the stack.
inline constexpr int kMaxJsonDepth = 32;

/// Largest scene file, bytes.
inline constexpr std::uintmax_t kMaxSceneFileBytes = 64ull << 20;
/// Largest OBJ or MTL file, bytes (it is read into memory twice).
inline constexpr std::uintmax_t kMaxObjFileBytes = 1ull << 30;

/// Most corners of one OBJ face. A fan over n corners is fine, but the ear clipping of other
/// loaders is quadratic in n, and a face this large is almost always a broken exporter.
inline constexpr std::size_t kMaxFaceVertices = 1024;

/// Output resolution and sampling.
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 8192LL * 8192LL;
inline constexpr int kMaxSpp = 4096;
/// width x height x spp: 10 billion camera samples is an hours-long render, more is a typo.
inline constexpr double kMaxSamples = 1e10;

/// Default memory budget of a scene's textures together, MB (2^20 bytes): their decoded float
/// texels, plus the summed-area table of a "sat" texture. Checked from each file's header, before
/// any pixel is read (every texture is decoded once at load, so this also bounds the load time).
inline constexpr std::size_t kDefaultTextureBudgetMB = 1024;
/// Most channels of a texture file (the renderer uses three).
inline constexpr int kMaxTextureChannels = 4;

} // namespace inkgrid::limits

// Which hits on a scene's surfaces fall in the holes of their materials' cut-outs, or pass their
// partly transparent surfaces.
#pragma once

#include "renderer/coverage_mask.h"
#include "renderer/scene.h"

#include <cstddef>
#include <vector>

#include <glm/vec3.hpp>

namespace inkgrid {

/// The coverage masks of a scene's cut-outs (Material::cutout), loaded, and the test Embree's
/// filter functions ask of every hit on an object with one or with a partly transparent material
/// (Material::opacity below 1; EmbreeScene).
class Cutouts {
  public:
    /// Whether any material of `scene` has a cut-out or is partly transparent: whether the scene
    /// needs this at all.
    static bool needed(const Scene& scene);

    /// Reads every TextureFilter::coverage texture of `scene`, which must outlive this, on up to
    /// `threads` threads at once (0: all cores). Throws TextureFileError for a file that cannot
    /// be read (the first in the scene's order), std::invalid_argument for a material whose
    /// cut-out is not such a texture.
    explicit Cutouts(const Scene& scene, int threads = 0);

    /// Whether any material object `object` is drawn in has a cut-out or is partly transparent.
    /// Only such objects get a filter: the others' hits cost nothing more.
    bool on_object(std::size_t object) const { return on_object_[object]; }

    /// Whether a hit on object `object` is on its surface rather than in a hole: on triangle
    /// `prim` of a mesh at barycentrics (u, v), or on a sphere, with geometric normal `ng` (any
    /// length). A lane without texture coordinates reads the mask's corner texel, as a texture
    /// does. On a partly transparent material or a soft cut-out's partial coverage, whether the
    /// ray (its id `ray_id` and direction `dir`) stops there (stops_at()); `met_partial` is
    /// then set. Never throws: it runs inside Embree.
    bool covers(std::size_t object, unsigned prim, float u, float v, glm::vec3 ng, glm::vec3 dir,
                std::uint32_t ray_id, bool& met_partial) const noexcept;

  private:
    struct MaterialCutout {
        const CoverageMask* mask = nullptr; ///< nullptr: no cut-out
        glm::vec2 scale{1.0f}, offset{0.0f};
        float threshold = 0.5f;
        float opacity = 1.0f;
        bool soft = false; ///< the coverage multiplies the opacity (Material::cutout_soft)
    };
    /// The coverage of `cutout`'s mask at a hit, as covers() takes it.
    float coverage_at(const Object& object, unsigned prim, float u, float v, glm::vec3 ng,
                      const MaterialCutout& cutout) const noexcept;

    const Scene& scene_;
    std::vector<CoverageMask> masks_;       ///< one per coverage texture, in the scene's order
    std::vector<MaterialCutout> materials_; ///< by material index
    std::vector<bool> on_object_;
};

} // namespace inkgrid

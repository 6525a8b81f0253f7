// The plain scene description the renderer consumes: world-space geometry, lights, materials and
// styles. io/ builds it from scene files; nothing here knows about files or Embree.
#pragma once

#include "hatch/hatch.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace inkgrid {

enum class Projection { perspective, orthographic };

/// A pinhole camera, or an orthographic one. Image right is forward x up.
struct Camera {
    glm::vec3 position{0.0f, 1.0f, 4.0f};
    glm::vec3 look_at{0.0f, 0.5f, 0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fov_degrees = 45.0f; ///< perspective: the vertical field of view
    Projection projection = Projection::perspective;
    /// Orthographic: the height of the view, world units. Its rays leave the plane through
    /// `position` square to the view, in parallel, so what lies behind that plane is not seen.
    float view_height = 2.0f;
};

/// Output resolution and sampling.
struct ImageSettings {
    int width = 640;
    int height = 480;
    int spp = 4;            ///< samples per pixel on a stratified grid, averaged with a box filter
    std::uint32_t seed = 0; ///< jitter seed; the image depends on it, not on threads or tiling
    bool jitter = true;     ///< false puts every sample at the centre of its stratum
};

enum class LightType { point, directional, spot };

/// A light without falloff with distance, as in the classic Phong model. A spot light is a point
/// light whose light fills a cone (SpotCone).
struct Light {
    LightType type = LightType::point;
    glm::vec3 position{0.0f};               ///< point and spot lights, world space
    glm::vec3 direction{0.0f, -1.0f, 0.0f}; ///< directional and spot lights: unit, where it travels
    glm::vec3 color{1.0f};                  ///< linear RGB, already multiplied by intensity
    float spot_angle = 45.0f; ///< spot lights: the cone's full opening, degrees, 1 to 179
    /// Spot lights: the part of the cone, from its edge towards its axis (in cosine, as Blender's
    /// spot blend), over which the light fades in; 0 is a hard edge.
    float spot_blend = 0.15f;
};

/// How a texture is filtered over a sample's footprint.
enum class TextureFilter {
    mipmap, ///< MIP levels in memory, anisotropic trilinear (MipPyramid): fast, the default
    oiio,   ///< OpenImageIO's TextureSystem: MIP-mapped, anisotropic, tile-cached (for big files)
    sat,    ///< summed-area table box filter (Crow 1984), as in the report
    /// Not a colour: a cut-out's coverage (Material::cutout), one channel kept at full
    /// resolution and read bilinearly at the hit point (CoverageMask).
    coverage,
};

/// An image file mapped over surfaces, wrapping periodically.
struct Texture {
    std::string path;
    TextureFilter filter = TextureFilter::mipmap;
    /// Who asked for it, for messages ("scene.json: /materials/wood/diffuse_texture: material
    /// \"wood\""); empty for a scene built in code. Tricky: the `{}` lets {path, filter} make a
    /// Texture without GCC's missing-initializer warning.
    std::string source{};
};

/// Whether the renderer decodes every texel of a texture with `filter` before the render
/// (MipPyramid, the summed-area table, CoverageMask), finding any undecodable or invalid texel
/// as it does (TextureFileError); OpenImageIO's TextureSystem reads tiles as the render asks.
constexpr bool decoded_before_render(TextureFilter filter) {
    return filter != TextureFilter::oiio;
}

inline constexpr std::int32_t kNoTexture = -1;

/// Phong coefficients, linear RGB.
struct Material {
    std::string name;
    glm::vec3 diffuse{0.8f};
    glm::vec3 specular{0.0f};
    float shininess = 32.0f;
    std::int32_t diffuse_texture = kNoTexture; ///< index into Scene::textures; multiplies diffuse
    glm::vec2 uv_scale{1.0f};                  ///< texture repeats per unit of (u, v)
    glm::vec2 uv_offset{
        0.0f}; ///< added after the scale: the texture's (u, v) at the object's (0, 0)
    /// Index into Scene::textures of a TextureFilter::coverage texture, or kNoTexture: the
    /// surface is there only where that texture's coverage is at least cutout_threshold, so
    /// that a quad can be a leaf. Camera rays, shadow rays and outline probes all pass the holes.
    std::int32_t cutout = kNoTexture;
    float cutout_threshold = 0.5f;
    glm::vec2 cutout_scale{1.0f};  ///< the cut-out's repeats per unit of (u, v)
    glm::vec2 cutout_offset{0.0f}; ///< added after cutout_scale
    /// The cut-out's coverage is not held to cutout_threshold but multiplies `opacity`: soft
    /// edges, a decal that fades out.
    bool cutout_soft = false;
    /// 1 is opaque. Below it, each camera sample and shadow ray stops at the surface with this
    /// chance (renderer/opacity.h), and outline probes when it is at least 0.5; 0 is invisible.
    float opacity = 1.0f;

    /// Whether rays stop at this surface by chance: it is partly transparent, or its cut-out
    /// is soft.
    bool partly_transparent() const {
        return opacity < 1.0f || (cutout != kNoTexture && cutout_soft);
    }
};

/// Ink lines drawn where the image changes from one surface to another (feature lines found by
/// probe rays, as in Choudhury and Parker's "Ray tracing NPR-style feature lines").
struct Outline {
    bool enabled = false;
    /// Full line width in pixels. Relative widths are pixels at the scene's reference height and
    /// scale with the rendered height; absolute ones stay the same at any resolution.
    float width = 2.0f;
    bool width_relative = true;
    glm::vec3 color{0.0f};    ///< linear RGB
    bool silhouette = true;   ///< against the background, or a surface well behind
    bool boundary = true;     ///< between two materials of one object
    bool crease = true;       ///< between mesh facets meeting at more than crease_degrees
    bool intersection = true; ///< where two objects meet or cross
    float crease_degrees = 60.0f;
    /// Width taper with depth: scale 1 up to taper_near, taper_scale from taper_far on, linear in
    /// between. taper_far <= taper_near turns the taper off.
    float taper_near = 0.0f, taper_far = 0.0f, taper_scale = 1.0f;
};

/// How outlines are searched for; one setting for the whole image.
struct OutlineSettings {
    int probes = 8; ///< probe rays per ring
    int rings = 1;  ///< rings of probes, evenly spaced out to the widest line's radius
    int refine = 6; /// bisection steps that place an edge between two probes more exactly
    /// Two surfaces are one continuous surface when either one's tangent plane predicts the
    /// other's depth to within this fraction of its distance (orthographic: of the view's height).
    float depth_threshold = 0.02f;
    int reference_height = 0; ///< image height at which relative widths are pixels; 0: any
};

/// How an object is drawn: the grid, its placement, and the two colours of Hall's method.
struct Style {
    std::string name;
    hatch::HatchParams hatch;
    hatch::GridFrame grid; ///< relative to the world, or to the object when anchored
    bool anchor_to_object = false;
    bool width_in_pixels = false;           ///< hatch.width is in pixels on screen, not grid units
    std::optional<glm::vec3> shadow_color;  ///< unset: the lit colour C_shd
    std::optional<glm::vec3> surface_color; ///< unset: the diffuse colour kd
    Outline outline;
};

/// A triangle mesh in world space.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals; ///< per vertex, or empty for flat shading
    std::vector<glm::vec2> uvs;     ///< per vertex texture coordinates, or empty
    std::vector<glm::uvec3> triangles;
    std::vector<std::uint32_t> materials; ///< per triangle, or empty: the object's material
};

/// An analytic sphere in world space.
struct Sphere {
    glm::vec3 center{0.0f};
    float radius = 1.0f;
};

enum class ShapeKind { mesh, sphere };

struct Object {
    std::string name;
    ShapeKind kind = ShapeKind::mesh;
    Mesh mesh;
    Sphere sphere;
    std::uint32_t material = 0; ///< index into Scene::materials
    std::uint32_t style = 0;    ///< index into Scene::styles
    glm::mat3 rotation{1.0f};   ///< rigid part of the object's transform, for anchored grids
    glm::vec3 translation{0.0f};
    /// How near its terminator a smooth mesh's shadow rays may start on the curved surface that
    /// its vertex normals describe rather than on its flat facets (terminator_lift()): fully
    /// where N.L + Ng.L is at most this, not at all where Ng.L reaches it and N.L + Ng.L twice
    /// it. 0: always on the facets, as for planes, boxes and spheres.
    float terminator_offset = 0.0f;
};

/// The terminator_offset of a mesh whose scene does not give one. Cycles' default, 0.1, leaves
/// jagged facets on meshes as coarse as the bunny's 3,676 triangles; 0.3 smooths them
/// (docs/scene-format.md, `mesh`).
inline constexpr float kMeshTerminatorOffset = 0.3f;

struct Scene {
    Camera camera;
    ImageSettings image;
    glm::vec3 background{1.0f};
    glm::vec3 ambient{0.08f};
    std::vector<Light> lights;
    std::vector<Material> materials; ///< never empty once loaded
    std::vector<Texture> textures;
    std::vector<Style> styles; ///< never empty once loaded
    std::vector<Object> objects;
    OutlineSettings outline;
};

} // namespace inkgrid

#include "renderer/cutouts.h"

#include "renderer/opacity.h"
#include "renderer/parallel_each.h"
#include "renderer/surface_hit.h"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace inkgrid {

bool Cutouts::needed(const Scene& scene) {
    return std::any_of(scene.materials.begin(), scene.materials.end(), [](const Material& m) {
        return m.cutout != kNoTexture || m.partly_transparent();
    });
}

Cutouts::Cutouts(const Scene& scene, int threads) : scene_(scene) {
    std::vector<int> mask_of_texture(scene.textures.size(), -1);
    std::vector<std::size_t> mask_textures;
    for (std::size_t t = 0; t < scene.textures.size(); ++t) {
        if (scene.textures[t].filter != TextureFilter::coverage) continue;
        mask_of_texture[t] = int(mask_textures.size());
        mask_textures.push_back(t);
    }
    // Each file decodes on one core.
    std::vector<std::optional<CoverageMask>> read(mask_textures.size());
    parallel_each(read.size(), threads, [&](std::size_t i) {
        read[i] = CoverageMask::read(scene.textures[mask_textures[i]]);
    });
    for (std::optional<CoverageMask>& mask : read) masks_.push_back(std::move(*mask));
    // Tricky: the pointers into masks_ are taken only now that it no longer grows.
    materials_.resize(scene.materials.size());
    for (std::size_t m = 0; m < scene.materials.size(); ++m) {
        const Material& material = scene.materials[m];
        MaterialCutout& cutout = materials_[m];
        cutout.opacity = material.opacity;
        if (material.cutout == kNoTexture) continue;
        const auto t = std::size_t(material.cutout);
        if (material.cutout < 0 || t >= scene.textures.size() || mask_of_texture[t] < 0)
            throw std::invalid_argument("material \"" + material.name +
                                        "\": its cut-out is not a coverage texture");
        cutout.mask = &masks_[std::size_t(mask_of_texture[t])];
        cutout.scale = material.cutout_scale, cutout.offset = material.cutout_offset;
        cutout.threshold = material.cutout_threshold, cutout.soft = material.cutout_soft;
    }
    on_object_.resize(scene.objects.size());
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        const Object& object = scene.objects[o];
        const auto filtered = [&](std::uint32_t m) {
            return materials_[m].mask != nullptr || materials_[m].opacity < 1.0f;
        };
        bool any = filtered(object.material);
        if (object.kind == ShapeKind::mesh)
            for (const std::uint32_t m : object.mesh.materials) any |= filtered(m);
        on_object_[o] = any;
    }
}

bool Cutouts::covers(std::size_t object_index, unsigned prim, float u, float v, glm::vec3 ng,
                     glm::vec3 dir, std::uint32_t ray_id, bool& met_partial) const noexcept {
    const Object& object = scene_.objects[object_index];
    const Mesh& mesh = object.mesh;
    const bool sphere = object.kind == ShapeKind::sphere;
    const std::uint32_t material =
        sphere || mesh.materials.empty() ? object.material : mesh.materials[prim];
    const MaterialCutout& cutout = materials_[material];
    float chance = cutout.opacity; // of stopping here
    if (cutout.mask) {
        const float coverage = coverage_at(object, prim, u, v, ng, cutout);
        if (cutout.soft)
            chance *= coverage;
        else if (!(coverage >= cutout.threshold))
            return false;
    }
    if (chance >= 1.0f) return true;
    met_partial = true;
    // One test of the product, not one a factor: with one threshold, two tests would stop in
    // the proportion of the smaller factor.
    return stops_at(ray_id, chance, std::uint32_t(object_index), glm::dot(ng, dir) < 0.0f);
}

float Cutouts::coverage_at(const Object& object, unsigned prim, float u, float v, glm::vec3 ng,
                           const MaterialCutout& cutout) const noexcept {
    const Mesh& mesh = object.mesh;
    // As the shading finds the texture coordinates (render.cpp): a mesh without them reads the
    // corner texel, neither scaled nor offset.
    glm::vec2 uv(0.0f);
    if (object.kind == ShapeKind::sphere) {
        uv = sphere_uv(glm::transpose(object.rotation) * glm::normalize(ng)) * cutout.scale +
             cutout.offset;
    } else if (!mesh.uvs.empty()) {
        const glm::uvec3 t = mesh.triangles[prim];
        for (int c = 0; c < 2; ++c)
            uv[c] = triangle_attribute(mesh.uvs[t.x][c], mesh.uvs[t.y][c], mesh.uvs[t.z][c], u, v) *
                        cutout.scale[c] +
                    cutout.offset[c];
    }
    return cutout.mask->at(uv);
}

} // namespace inkgrid

#include "renderer/aov.h"

#include <array>

namespace inkgrid {

namespace {
constexpr std::array<AovInfo, 9> kAovs{{
    {Aov::phong, "phong", 3, true, "the lit colour C_shd (Phong with cast shadows)"},
    {Aov::surface, "surface", 3, true,
     "the surface colour C_surf (diffuse colour or style colour)"},
    {Aov::ink, "ink", 1, false, "fraction of the pixel drawn in shadow colour, 0..1"},
    {Aov::energy, "energy", 1, false, "E = max(r, g, b) of the lit colour, clamped to 0..1"},
    {Aov::depth, "depth", 1, false,
     "distance from the camera along the ray; 0 where nothing is hit"},
    {Aov::normal, "normal", 3, false,
     "world-space shading normal facing the camera; 0 where nothing is hit"},
    {Aov::object, "object", 3, true, "a colour per object; black where nothing is hit"},
    {Aov::outline, "outline", 1, false, "fraction of the pixel covered by outline ink, 0..1"},
    {Aov::alpha, "alpha", 1, false,
     "fraction of the pixel covered by the scene or its outline ink, 0..1: a mask that is 0 "
     "where only the background shows, for compositing"},
}};
} // namespace

std::span<const AovInfo> aov_infos() {
    return kAovs;
}

const AovInfo& aov_info(Aov aov) {
    return kAovs[std::size_t(aov)];
}

std::optional<Aov> parse_aov(std::string_view name) {
    for (const AovInfo& info : kAovs)
        if (info.name == name) return info.aov;
    return std::nullopt;
}

} // namespace inkgrid

// Arbitrary output variables: extra images of the same render, same samples and filter.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace inkgrid {

enum class Aov { phong, surface, ink, energy, depth, normal, object, outline, alpha };

struct AovInfo {
    Aov aov;
    std::string_view name;
    int channels;
    bool is_color; ///< colour (sRGB-encoded in 8-bit files) rather than data
    std::string_view description;
};

/// Every AOV with its name, as the CLI and the docs list them.
std::span<const AovInfo> aov_infos();
const AovInfo& aov_info(Aov aov);
std::optional<Aov> parse_aov(std::string_view name);

} // namespace inkgrid

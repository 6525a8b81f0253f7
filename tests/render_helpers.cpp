#include "render_helpers.h"

#include <cmath>
#include <limits>

namespace inkgrid::test {

Scene scene_from_json(const std::string& json) {
    return parse_scene(json, "<test scene>", std::string(INKGRID_SOURCE_DIR) + "/assets/scenes")
        .scene;
}

Scene small_kitchen(int width, int height, int spp) {
    Scene scene = load_default_scene().scene;
    scene.image.width = width;
    scene.image.height = height;
    scene.image.spp = spp;
    // The method's invariants are about the hatching: tests that want the kitchen's outlines
    // switch them back on.
    for (Style& style : scene.styles) style.outline.enabled = false;
    return scene;
}

RenderResult render_with(const Scene& scene, std::vector<Aov> aovs, int threads) {
    RenderOptions options;
    options.threads = threads;
    options.aovs = std::move(aovs);
    return render(scene, options);
}

float max_abs_difference(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels)
        return std::numeric_limits<float>::infinity();
    float worst = 0.0f;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        const float difference = std::abs(a.pixels[i] - b.pixels[i]);
        if (std::isnan(difference)) return std::numeric_limits<float>::infinity();
        worst = std::max(worst, difference);
    }
    return worst;
}

} // namespace inkgrid::test

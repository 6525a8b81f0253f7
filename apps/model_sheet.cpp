#include "apps/model_sheet.h"

#include <algorithm>

namespace inkgrid {

namespace {

/// Copies `panel` into `sheet` with its left edge at column `x`.
void place_panel(Image& sheet, const Image& panel, int x) {
    for (int y = 0; y < panel.height; ++y)
        std::copy(panel.at(0, y), panel.at(0, y) + std::size_t(panel.width) * panel.channels,
                  sheet.at(x, y));
}

} // namespace

RenderResult render_model_sheet(Scene& scene, std::span<const ModelView> views,
                                const RenderOptions& options,
                                const std::function<void(std::size_t)>& before_panel) {
    const std::vector<Camera> cameras = frame_model_sheet(scene, views);
    // The BVH and the textures do not depend on the camera or the lights: built once.
    const PreparedScene prepared(scene, options.threads, options.memory, options.cancel);
    RenderResult sheet;
    sheet.stats.build_seconds = prepared.build_seconds();
    RenderResult panel;
    const int width = scene.image.width;
    for (std::size_t i = 0; i < views.size(); ++i) {
        before_panel(i);
        scene.camera = cameras[i];
        light_model(scene, views[i]);
        panel = render(scene, prepared, options, std::move(panel));
        if (i == 0) {
            // The sheet's images, each as wide as all the panels; what is not drawn stays 0.
            const auto wide = [&](const Image& image) {
                return Image(width * int(views.size()), image.height, image.channels);
            };
            sheet.beauty = wide(panel.beauty);
            for (const auto& [aov, image] : panel.aovs) sheet.aovs.emplace_back(aov, wide(image));
        }
        place_panel(sheet.beauty, panel.beauty, width * int(i));
        for (std::size_t a = 0; a < panel.aovs.size(); ++a)
            place_panel(sheet.aovs[a].second, panel.aovs[a].second, width * int(i));
        RenderStats& s = sheet.stats;
        s.render_seconds += panel.stats.render_seconds;
        s.primary_rays += panel.stats.primary_rays;
        s.shadow_rays += panel.stats.shadow_rays;
        s.probe_rays += panel.stats.probe_rays;
        s.dropped_triangles = panel.stats.dropped_triangles;
        s.threads = panel.stats.threads;
        if (!panel.complete) {
            sheet.complete = false;
            break;
        }
    }
    return sheet;
}

std::size_t model_sheet_bytes(const Scene& scene, std::size_t views, const RenderOptions& options) {
    std::size_t channels = 3;
    for (const Aov aov : options.aovs) channels += std::size_t(aov_info(aov).channels);
    return std::size_t(scene.image.width) * views * std::size_t(scene.image.height) * channels *
           sizeof(float);
}

} // namespace inkgrid

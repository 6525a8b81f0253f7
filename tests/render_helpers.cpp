#include "render_helpers.h"

#include <cmath>
#include <cstring>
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

bool identical(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.channels == b.channels &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

Mesh latitude_longitude_sphere(int rings, int segments) {
    constexpr float kPi = 3.14159265358979f;
    Mesh mesh;
    const auto vertex = [&](glm::vec3 n) {
        mesh.positions.push_back(n);
        mesh.normals.push_back(n);
    };
    vertex({0, -1, 0});
    for (int i = 1; i < rings; ++i) {
        const float theta = kPi * float(i) / float(rings) - kPi / 2;
        for (int j = 0; j < segments; ++j) {
            const float phi = 2 * kPi * float(j) / float(segments);
            vertex({std::cos(theta) * std::cos(phi), std::sin(theta),
                    std::cos(theta) * std::sin(phi)});
        }
    }
    vertex({0, 1, 0});
    const unsigned top = unsigned(mesh.positions.size() - 1);
    const auto at = [&](int i, int j) { return 1u + unsigned((i - 1) * segments + j % segments); };
    for (int j = 0; j < segments; ++j) {
        mesh.triangles.push_back({0u, at(1, j + 1), at(1, j)});
        mesh.triangles.push_back({top, at(rings - 1, j), at(rings - 1, j + 1)});
        for (int i = 1; i + 1 < rings; ++i) {
            mesh.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
            mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
        }
    }
    return mesh;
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

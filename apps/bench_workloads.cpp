#include "apps/bench_workloads.h"

#include "io/vertex_normals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace inkgrid::bench {

Mesh make_displaced_sphere(int levels) {
    Mesh mesh;
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    mesh.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                      {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                      {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                      {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (glm::vec3& p : mesh.positions) p = glm::normalize(p);
    for (int level = 0; level < levels; ++level) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
        const auto middle = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            const auto [it, inserted] =
                midpoint.try_emplace(key, std::uint32_t(mesh.positions.size()));
            if (inserted)
                mesh.positions.push_back(glm::normalize(mesh.positions[a] + mesh.positions[b]));
            return it->second;
        };
        std::vector<glm::uvec3> finer;
        finer.reserve(mesh.triangles.size() * 4);
        for (const glm::uvec3& tri : mesh.triangles) {
            const std::uint32_t ab = middle(tri.x, tri.y), bc = middle(tri.y, tri.z),
                                ca = middle(tri.z, tri.x);
            finer.insert(finer.end(),
                         {{tri.x, ab, ca}, {tri.y, bc, ab}, {tri.z, ca, bc}, {ab, bc, ca}});
        }
        mesh.triangles = std::move(finer);
    }
    for (glm::vec3& p : mesh.positions) {
        const float bump =
            0.06f * std::sin(9.0f * p.x) * std::sin(11.0f * p.y) * std::sin(13.0f * p.z) +
            0.02f * std::sin(41.0f * p.x + 37.0f * p.z);
        p *= 1.0f + bump;
    }
    mesh.normals = smooth_normals(mesh);
    return mesh;
}

namespace {
Mesh floor_quad(float half, float y) {
    Mesh floor;
    floor.positions = {{-half, y, -half}, {half, y, -half}, {half, y, half}, {-half, y, half}};
    floor.triangles = {{0, 2, 1}, {0, 3, 2}};
    return floor;
}

Scene scene_around(Mesh mesh, glm::vec3 lo, glm::vec3 hi, int width, int height, int spp) {
    Scene scene;
    scene.image = {width, height, spp, 0, true};
    const glm::vec3 centre = 0.5f * (lo + hi);
    const float size = glm::length(hi - lo);
    scene.camera = {centre + glm::vec3(0.0f, 0.25f, 1.3f) * size, centre, glm::vec3(0, 1, 0),
                    40.0f};
    scene.lights = {{LightType::point, centre + glm::vec3(0.8f, 1.2f, 1.0f) * size,
                     glm::vec3(0, -1, 0), glm::vec3(0.9f)}};
    scene.materials = {{"mesh", glm::vec3(0.85f, 0.4f, 0.3f), glm::vec3(0.3f), 30.0f},
                       {"floor", glm::vec3(0.8f), glm::vec3(0.0f), 32.0f}};
    Style hatch;
    hatch.name = "crosshatch";
    hatch.hatch.gap = 0.01f * size;
    hatch.hatch.width = 0.003f * size;
    scene.styles = {hatch};
    Object object;
    object.name = "mesh";
    object.mesh = std::move(mesh);
    object.terminator_offset = kMeshTerminatorOffset; // as a scene file's mesh gets it
    Object floor;
    floor.name = "floor";
    floor.mesh = floor_quad(2.0f * size, lo.y);
    floor.material = 1;
    scene.objects.push_back(std::move(object));
    scene.objects.push_back(std::move(floor));
    return scene;
}

void bounds(const Mesh& mesh, glm::vec3& lo, glm::vec3& hi) {
    lo = glm::vec3(1e30f), hi = glm::vec3(-1e30f);
    for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
}
} // namespace

Scene make_mesh_scene(Mesh mesh, int width, int height, int spp) {
    glm::vec3 lo, hi;
    bounds(mesh, lo, hi);
    return scene_around(std::move(mesh), lo, hi, width, height, spp);
}

void write_obj(const Mesh& mesh, const std::filesystem::path& path) {
    FILE* out = std::fopen(path.c_str(), "w");
    if (!out) throw std::runtime_error("cannot write " + path.string());
    for (const glm::vec3& p : mesh.positions)
        std::fprintf(out, "v %.6g %.6g %.6g\n", p.x, p.y, p.z);
    for (const glm::uvec3& t : mesh.triangles)
        std::fprintf(out, "f %u %u %u\n", t.x + 1, t.y + 1, t.z + 1);
    std::fclose(out);
}

} // namespace inkgrid::bench

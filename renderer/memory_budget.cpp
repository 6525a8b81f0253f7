#include "renderer/memory_budget.h"

#include "renderer/embree_scene.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <utility>

#include <sys/resource.h>
#include <unistd.h>

namespace inkgrid {

namespace {

std::string limit_message(const std::string& purpose, std::uint64_t needed, std::uint64_t used,
                          std::uint64_t limit) {
    std::string message = purpose + " needs " + format_bytes(needed);
    if (limit > 0)
        message += " but only " + format_bytes(limit > used ? limit - used : 0) + " of the " +
                   format_bytes(limit) + " memory budget " +
                   (used > 0 ? "are left" : "is available");
    return message;
}

/// Bytes the process maps now (its address space, which ulimit -v limits); 0 if unknown.
std::uint64_t mapped_bytes() {
    std::ifstream statm("/proc/self/statm");
    std::uint64_t pages = 0;
    if (!(statm >> pages)) return 0;
    return pages * std::uint64_t(sysconf(_SC_PAGESIZE));
}

} // namespace

MemoryLimitError::MemoryLimitError(const std::string& purpose, std::uint64_t needed,
                                   std::uint64_t used, std::uint64_t limit)
    : std::runtime_error(limit_message(purpose, needed, used, limit)) {}

MemoryLimitError::MemoryLimitError(const std::string& purpose)
    : std::runtime_error(purpose + ": the system refused to allocate more memory"),
      by_system_(true) {}

std::string format_bytes(std::uint64_t bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
    double value = double(bytes);
    int unit = 0;
    while (value >= 1024.0 && unit < 4) value /= 1024.0, ++unit;
    char text[32];
    if (unit == 0)
        std::snprintf(text, sizeof text, "%llu bytes", static_cast<unsigned long long>(bytes));
    else
        std::snprintf(text, sizeof text, value < 10.0 ? "%.1f %s" : "%.0f %s", value, units[unit]);
    return text;
}

bool MemoryBudget::fits(std::uint64_t bytes) const {
    const std::uint64_t now = used();
    return limit_ == 0 || (bytes <= limit_ && now <= limit_ - bytes);
}

bool MemoryBudget::try_reserve(std::uint64_t bytes) {
    std::uint64_t used = used_.load();
    do {
        if (limit_ > 0 && (bytes > limit_ || used > limit_ - bytes)) return false;
    } while (!used_.compare_exchange_weak(used, used + bytes));
    raise_peak(used + bytes);
    return true;
}

void MemoryBudget::add(std::uint64_t bytes) {
    raise_peak(used_.fetch_add(bytes) + bytes);
}

void MemoryBudget::raise_peak(std::uint64_t used) {
    std::uint64_t peak = peak_.load();
    while (used > peak && !peak_.compare_exchange_weak(peak, used)) {
    }
}

void MemoryBudget::reserve(std::uint64_t bytes, const std::string& purpose) {
    if (!try_reserve(bytes)) throw MemoryLimitError(purpose, bytes, used(), limit_);
}

MemoryReservation::MemoryReservation(MemoryBudget* budget, std::uint64_t bytes,
                                     const std::string& purpose) {
    if (!budget) return;
    budget->reserve(bytes, purpose);
    budget_ = budget;
    bytes_ = bytes;
}

MemoryReservation::~MemoryReservation() {
    if (budget_) budget_->release(bytes_);
}

MemoryReservation::MemoryReservation(MemoryReservation&& other) noexcept
    : budget_(std::exchange(other.budget_, nullptr)), bytes_(std::exchange(other.bytes_, 0)) {}

MemoryReservation& MemoryReservation::operator=(MemoryReservation&& other) noexcept {
    if (this != &other) {
        if (budget_) budget_->release(bytes_);
        budget_ = std::exchange(other.budget_, nullptr);
        bytes_ = std::exchange(other.bytes_, 0);
    }
    return *this;
}

std::uint64_t physical_memory() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : 0;
}

std::uint64_t default_memory_limit() {
    std::uint64_t limit = physical_memory() / 4 * 3;
    rlimit as{};
    if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
        // Tricky: the address space also holds the libraries, thread stacks and malloc's arenas,
        // none of which the budget counts; only a share of what is left is safe to promise.
        const std::uint64_t mapped = mapped_bytes();
        const std::uint64_t left = as.rlim_cur > mapped ? as.rlim_cur - mapped : 0;
        limit = std::min(limit, left / 4 * 3);
    }
    return std::max<std::uint64_t>(limit, 1);
}

std::uint64_t scene_mesh_bytes(const Scene& scene) {
    std::uint64_t bytes = 0;
    for (const Object& object : scene.objects) {
        const Mesh& m = object.mesh;
        bytes += m.positions.size() * sizeof(m.positions[0]) +
                 m.normals.size() * sizeof(m.normals[0]) + m.uvs.size() * sizeof(m.uvs[0]) +
                 m.triangles.size() * sizeof(m.triangles[0]) +
                 m.materials.size() * sizeof(m.materials[0]);
    }
    return bytes;
}

std::uint64_t bvh_bytes_estimate(const Scene& scene) {
    // Measured with the memory monitor on grid meshes of 2,000 to 2 million triangles: the
    // vertex and index copies, the BVH and its build's temporary arrays peak at 110 to 150 bytes
    // per triangle in high quality, 52 with compact leaves (embree_scene.cpp). The estimate
    // stays below the peak so that it refuses only builds sure to fail.
    std::uint64_t triangles = 0, vertices = 0, spheres = 0;
    for (const Object& object : scene.objects) {
        triangles += object.mesh.triangles.size();
        vertices += object.mesh.positions.size();
        spheres += object.kind == ShapeKind::sphere;
    }
    const std::uint64_t per_triangle = triangles > kCompactBvhTriangles ? 40 : 90;
    return triangles * per_triangle + vertices * 16 + spheres * 256;
}

std::uint64_t frame_bytes(const Scene& scene, const std::vector<Aov>& aovs) {
    std::uint64_t channels = 3;
    for (Aov aov : aovs) channels += std::uint64_t(aov_info(aov).channels);
    return std::uint64_t(scene.image.width) * std::uint64_t(scene.image.height) * channels *
           sizeof(float);
}

} // namespace inkgrid

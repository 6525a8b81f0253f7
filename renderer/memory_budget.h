// The memory a render may use (--max-memory): Embree's BVH and our own big buffers are counted
// against one budget, so that a render too large for the machine stops early with a message
// instead of being killed by the kernel or thrashing.
#pragma once

#include "renderer/aov.h"
#include "renderer/scene.h"

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace inkgrid {

/// A render needs more memory than its budget allows (or than the system gave it). what() is
/// one line saying what needed it and how much; the CLI adds which option to change.
class MemoryLimitError : public std::runtime_error {
  public:
    /// `needed` bytes for `purpose` did not fit: `used` of `limit` (0: no budget) were taken.
    MemoryLimitError(const std::string& purpose, std::uint64_t needed, std::uint64_t used,
                     std::uint64_t limit);
    /// The system refused an allocation (std::bad_alloc, Embree out of memory).
    explicit MemoryLimitError(const std::string& purpose);

    /// True when the system refused, not the budget.
    bool by_system() const { return by_system_; }

  private:
    bool by_system_ = false;
};

/// A byte count as people read it: "812 MiB", "3.5 GiB".
std::string format_bytes(std::uint64_t bytes);

/// Counts bytes against a limit. Thread-safe: Embree reports from its build threads.
class MemoryBudget {
  public:
    /// `limit` in bytes; 0 means no limit (counting still happens).
    explicit MemoryBudget(std::uint64_t limit = 0) : limit_(limit) {}
    MemoryBudget(const MemoryBudget&) = delete;
    MemoryBudget& operator=(const MemoryBudget&) = delete;

    /// Whether `bytes` would fit now (counts nothing).
    bool fits(std::uint64_t bytes) const;
    /// Counts `bytes` if they fit; false, with nothing counted, if they do not.
    bool try_reserve(std::uint64_t bytes);
    /// Counts `bytes` or throws MemoryLimitError naming `purpose`.
    void reserve(std::uint64_t bytes, const std::string& purpose);
    /// Counts `bytes` whether or not they fit: memory already allocated.
    void add(std::uint64_t bytes);
    void release(std::uint64_t bytes) { used_.fetch_sub(bytes); }

    std::uint64_t limit() const { return limit_; }
    std::uint64_t used() const { return used_.load(); }
    /// The most ever counted at once.
    std::uint64_t peak() const { return peak_.load(); }

  private:
    void raise_peak(std::uint64_t used);

    std::uint64_t limit_;
    std::atomic<std::uint64_t> used_{0};
    std::atomic<std::uint64_t> peak_{0};
};

/// Holds bytes of a budget until it goes out of scope (no-op without a budget).
class MemoryReservation {
  public:
    MemoryReservation() = default;
    /// Throws MemoryLimitError when `bytes` do not fit.
    MemoryReservation(MemoryBudget* budget, std::uint64_t bytes, const std::string& purpose);
    ~MemoryReservation();
    MemoryReservation(MemoryReservation&& other) noexcept;
    MemoryReservation& operator=(MemoryReservation&& other) noexcept;

  private:
    MemoryBudget* budget_ = nullptr;
    std::uint64_t bytes_ = 0;
};

/// Installed memory, from sysconf; 0 if unknown.
std::uint64_t physical_memory();

/// The default --max-memory: 3/4 of physical memory, and no more than 3/4 of what the
/// address-space limit (ulimit -v) leaves beyond what the process already maps.
std::uint64_t default_memory_limit();

/// Bytes the scene's meshes occupy.
std::uint64_t scene_mesh_bytes(const Scene& scene);
/// What Embree is expected to allocate for the scene's BVH, buffers and build, roughly.
std::uint64_t bvh_bytes_estimate(const Scene& scene);
/// The render's image buffers: the beauty image and each AOV.
std::uint64_t frame_bytes(const Scene& scene, const std::vector<Aov>& aovs);

} // namespace inkgrid

// A float image in memory: the renderer's output format, linear values, rows top to bottom.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace inkgrid {

/// std::allocator, except that an element made without a value is left uninitialised instead
/// of zeroed: for buffers whose every element is written before it is read. Large buffers are
/// also asked to be backed by 2 MB pages where the kernel offers them (Linux's transparent huge
/// pages in "madvise" mode, Debian's default): a 4-megapixel RGB image is 48 MB, which malloc
/// maps afresh for every frame, and first touching it 4 KB page by page took 12,000 page faults,
/// 80 ms a frame on a virtual machine; in 2 MB pages it is 24.
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
    static constexpr std::size_t kHugePage = std::size_t(2) << 20;
    /// Smaller buffers are left to malloc, which keeps them in its heap after the first frame.
    static constexpr std::size_t kHugeBuffer = 2 * kHugePage;

    template <class U>
    struct rebind {
        using other = UninitialisedAllocator<U>;
    };
    UninitialisedAllocator() = default;
    template <class U>
    UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        if (n < kHugeBuffer / sizeof(T)) return std::allocator<T>::allocate(n);
        if (n > (std::size_t(-1) - kHugePage) / sizeof(T)) throw std::bad_array_new_length();
        const std::size_t bytes = n * sizeof(T);
        const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
        void* p = std::aligned_alloc(kHugePage, rounded);
        if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        ::madvise(p, rounded, MADV_HUGEPAGE); // a hint: without huge pages, small ones serve
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) {
        if (n < kHugeBuffer / sizeof(T))
            std::allocator<T>::deallocate(p, n);
        else
            std::free(p);
    }

    /// Default-initialisation; constructions with a value use std::construct_at as usual.
    template <class U>
    void construct(U* p) {
        ::new (static_cast<void*>(p)) U;
    }
};

struct Image {
    int width = 0;
    int height = 0;
    int channels = 0;
    /// width * height * channels, interleaved
    std::vector<float, UninitialisedAllocator<float>> pixels;

    Image() = default;
    /// All pixels 0.
    Image(int w, int h, int c)
        : width(w), height(h), channels(c), pixels(std::size_t(w) * h * c, 0.0f) {}

    /// Pixels left unwritten, for a caller that writes every one before anything reads them.
    /// Tricky: zeroing a large image is mostly the kernel mapping in its pages on first touch
    /// (4 ms for 1024 x 1024 x 3 floats), serial where it happens; left for the writes, it is
    /// shared among the threads that write.
    static Image uninitialised(int w, int h, int c) {
        Image image;
        image.width = w, image.height = h, image.channels = c;
        image.pixels.resize(std::size_t(w) * h * c);
        image.poison_unwritten();
        return image;
    }

    /// Whether this image is w x h with c channels.
    bool has_shape(int w, int h, int c) const {
        return width == w && height == h && channels == c &&
               pixels.size() == std::size_t(w) * h * c;
    }

    /// `reused` itself when it has this shape, its pixels left as they are (for the same callers
    /// as uninitialised()); otherwise `reused` is freed and a new uninitialised image made. A
    /// loop that renders frame after frame then draws into the memory of the frame before,
    /// instead of having the system map and clear fresh memory each time.
    static Image reuse_or_uninitialised(Image&& reused, int w, int h, int c) {
        Image image = std::move(reused);
        reused = Image();
        if (image.has_shape(w, h, c)) {
            image.poison_unwritten();
            return image;
        }
        image = Image(); // freed first, so that the two are never held at once
        return uninitialised(w, h, c);
    }

    /// In sanitizer builds (INKGRID_POISON_UNINITIALISED), every pixel NaN, so that a test
    /// reading a pixel nothing wrote fails; otherwise nothing.
    void poison_unwritten() {
#if defined(INKGRID_POISON_UNINITIALISED)
        std::fill(pixels.begin(), pixels.end(), std::numeric_limits<float>::quiet_NaN());
#endif
    }

    float* at(int x, int y) {
        return pixels.data() + (std::size_t(y) * width + x) * channels;
    }
    const float* at(int x, int y) const {
        return pixels.data() + (std::size_t(y) * width + x) * channels;
    }
};

} // namespace inkgrid

// A float image in memory: the renderer's output format, linear values, rows top to bottom.
#pragma once

#include <algorithm>
#include <cstddef>
#include <limits>
#include <memory>
#include <new>
#include <vector>

namespace inkgrid {

/// std::allocator, except that an element made without a value is left uninitialised instead
/// of zeroed: for buffers whose every element is written before it is read.
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
    template <class U>
    struct rebind {
        using other = UninitialisedAllocator<U>;
    };
    UninitialisedAllocator() = default;
    template <class U>
    UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}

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
#if defined(INKGRID_POISON_UNINITIALISED)
        std::fill(image.pixels.begin(), image.pixels.end(),
                  std::numeric_limits<float>::quiet_NaN());
#endif
        return image;
    }

    float* at(int x, int y) {
        return pixels.data() + (std::size_t(y) * width + x) * channels;
    }
    const float* at(int x, int y) const {
        return pixels.data() + (std::size_t(y) * width + x) * channels;
    }
};

} // namespace inkgrid

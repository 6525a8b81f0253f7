// The image buffer's allocator: small buffers from malloc, large ones on 2 MB boundaries (so
// that the kernel can back them with huge pages), both holding what is written to them.
#include "renderer/image.h"

#include <cstddef>
#include <cstdint>
#include <new>

#include <catch2/catch.hpp>

using namespace inkgrid;

namespace {

bool on_huge_page_boundary(const float* p) {
    return reinterpret_cast<std::uintptr_t>(p) % UninitialisedAllocator<float>::kHugePage == 0;
}

} // namespace

TEST_CASE("a large image starts on a 2 MB boundary and keeps its pixels", "[image]") {
    // 2309 x 1732 x 3 floats: 48 MB, the bench's 4-megapixel kitchen; not a multiple of 2 MB.
    Image image = Image::uninitialised(2309, 1732, 3);
    REQUIRE(image.pixels.size() * sizeof(float) >= UninitialisedAllocator<float>::kHugeBuffer);
    CHECK(on_huge_page_boundary(image.pixels.data()));
    // The last pixel, past the last whole 2 MB page, is writable and holds its value.
    image.at(2308, 1731)[2] = 7.0f;
    image.at(0, 0)[0] = 3.0f;
    const Image copy = image;
    CHECK(copy.at(2308, 1731)[2] == 7.0f);
    CHECK(copy.at(0, 0)[0] == 3.0f);
    CHECK(on_huge_page_boundary(copy.pixels.data()));
}

TEST_CASE("a zeroed large image is all zeros; a small one comes from malloc", "[image]") {
    const Image large(1024, 1024, 3); // 12 MB
    CHECK(on_huge_page_boundary(large.pixels.data()));
    bool all_zero = true;
    for (float v : large.pixels) all_zero &= v == 0.0f;
    CHECK(all_zero);
    const Image small(64, 64, 3); // 48 KB: below the threshold, any alignment malloc gives
    REQUIRE(small.pixels.size() * sizeof(float) < UninitialisedAllocator<float>::kHugeBuffer);
    CHECK(small.at(63, 63)[2] == 0.0f);
}

TEST_CASE("an image buffer too large to address is refused, not wrapped around", "[image]") {
    UninitialisedAllocator<float> allocator;
    // n * sizeof(float) would wrap to a small number of bytes.
    CHECK_THROWS_AS(allocator.allocate(std::size_t(-1) / 2), std::bad_array_new_length);
}

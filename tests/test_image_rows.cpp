// An image file's rows, read a band at a time: the same pixels as reading the whole image, from
// scanline and tiled files alike, whatever the band's size.
#include "renderer/image_rows.h"
#include "renderer/texture_sampler.h"

#include "scratch_dir.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <catch2/catch.hpp>

using namespace inkgrid;

namespace {

namespace OIIO = OIIO_NAMESPACE;

constexpr int kWidth = 37, kHeight = 50; // neither a multiple of the 16-pixel tiles

/// A deterministic RGB image of kWidth x kHeight bytes.
std::vector<std::uint8_t> noise() {
    std::vector<std::uint8_t> pixels(std::size_t(kWidth) * kHeight * 3);
    std::uint32_t state = 99;
    for (std::uint8_t& p : pixels) {
        state = state * 1664525u + 1013904223u;
        p = std::uint8_t(state >> 24);
    }
    return pixels;
}

/// Writes noise() to `path`, in 16 x 16 tiles when `tiled`.
void write(const std::filesystem::path& path, bool tiled) {
    OIIO::ImageSpec spec(kWidth, kHeight, 3, OIIO::TypeDesc::UINT8);
    if (tiled) spec.tile_width = spec.tile_height = 16;
    auto out = OIIO::ImageOutput::create(path.string());
    REQUIRE(out);
    REQUIRE(out->open(path.string(), spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, noise().data()));
    REQUIRE(out->close());
}

} // namespace

TEST_CASE("rows read a band at a time are the image's, scanline or tiled", "[texture]") {
    const test::ScratchDir dir("inkgrid-image-rows");
    const std::vector<std::uint8_t> expected = noise();
    const std::size_t row_bytes = std::size_t(kWidth) * 3;
    for (const bool tiled : {false, true})
        for (const std::size_t band : {std::size_t(1), std::size_t(700), std::size_t(1) << 20}) {
            const auto path = dir.path() / (tiled ? "tiled.tif" : "plain.tif");
            write(path, tiled);
            auto input = OIIO::ImageInput::open(path.string());
            REQUIRE(input);
            REQUIRE((input->spec().tile_width > 0) == tiled);
            INFO((tiled ? "tiled" : "scanlines") << ", bands of " << band << " bytes");
            ImageRows rows(*input, OIIO::TypeDesc::UINT8, band);
            int differ = 0;
            for (int y = 0; y < kHeight; ++y) {
                const void* row = rows.row(y);
                REQUIRE(row);
                differ +=
                    std::memcmp(row, expected.data() + std::size_t(y) * row_bytes, row_bytes) != 0;
            }
            CHECK(differ == 0);
            // A band is whole tile rows (one at least), or as many rows as fit, one at least.
            const std::size_t band_rows =
                ImageRows::band_bytes_of(input->spec(), OIIO::TypeDesc::UINT8, band) / row_bytes;
            CHECK(band_rows == (band == 1     ? (tiled ? 16u : 1u)
                                : band == 700 ? (tiled ? 16u : 6u)
                                              : std::size_t(kHeight)));
            // Rows come in order: one already passed is refused, not read wrong.
            if (band_rows < std::size_t(kHeight)) {
                CHECK(rows.row(0) == nullptr);
                CHECK(rows.problem() == "rows asked for out of order");
            }
        }
}

TEST_CASE("rows are checked as they are decoded: a texel no texture may have is named where it "
          "is, and the rows before it read",
          "[texture]") {
    const test::ScratchDir dir("inkgrid-image-rows-check");
    const auto path = dir.path() / "bad.exr";
    std::vector<float> texels(std::size_t(kWidth) * kHeight * 3, 0.5f);
    texels[(std::size_t(41) * kWidth + 7) * 3 + 2] = -2.0f; // pixel (7, 41), blue
    {
        auto out = OIIO::ImageOutput::create(path.string());
        REQUIRE(out);
        REQUIRE(
            out->open(path.string(), OIIO::ImageSpec(kWidth, kHeight, 3, OIIO::TypeDesc::FLOAT)));
        REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, texels.data()));
        REQUIRE(out->close());
    }
    auto input = OIIO::ImageInput::open(path.string());
    REQUIRE(input);
    // Bands of 10 rows: the texel is in the fifth.
    ImageRows rows(*input, OIIO::TypeDesc::FLOAT, std::size_t(kWidth) * 3 * sizeof(float) * 10);
    for (int y = 0; y < 40; ++y) REQUIRE(rows.row(y));
    CHECK(rows.row(40) == nullptr);
    CHECK(rows.problem() == "texel values must not be negative (the first: -2 at pixel (7, 41)); "
                            "clamp them, for example: oiiotool IN --clamp:min=0 -o OUT");
    CHECK(rows.row(49) == nullptr); // and nothing after it
}

TEST_CASE("a tiled texture looks up as the same image in scanlines does", "[texture]") {
    const test::ScratchDir dir("inkgrid-tiled-texture");
    write(dir.path() / "plain.tif", false);
    write(dir.path() / "tiled.tif", true);
    for (TextureFilter filter : {TextureFilter::mipmap, TextureFilter::sat}) {
        Scene plain, tiled;
        plain.textures = {{(dir.path() / "plain.tif").string(), filter}};
        tiled.textures = {{(dir.path() / "tiled.tif").string(), filter}};
        const TextureSampler a(plain), b(tiled);
        const auto slot_a = a.make_thread_state(0), slot_b = b.make_thread_state(0);
        int differ = 0;
        for (float s = 0.01f; s < 1.0f; s += 0.07f)
            for (float t = 0.01f; t < 1.0f; t += 0.05f)
                for (const float size : {0.001f, 0.05f})
                    differ += a.lookup(*slot_a, 0, {s, t}, {size, 0.0f}, {0.0f, size}) !=
                              b.lookup(*slot_b, 0, {s, t}, {size, 0.0f}, {0.0f, size});
        INFO("filter " << int(filter));
        CHECK(differ == 0);
    }
}

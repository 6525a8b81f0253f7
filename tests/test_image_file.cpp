// Image files: encodings per format, atomic replacement, errors.
#include "io/image_file.h"
#include "io/input_error.h"
#include "io/srgb8.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>

#include <catch2/catch.hpp>

#include "input_error_of.h"

using namespace inkgrid;
namespace OIIO = OIIO_NAMESPACE;
using Catch::Matchers::Contains;

namespace {
/// A file in a scratch folder; `folder` keeps tests that CTest runs in parallel apart.
std::filesystem::path scratch(const std::string& name, const std::string& folder = "common") {
    const auto dir = std::filesystem::temp_directory_path() / "inkgrid-test-images" / folder;
    std::filesystem::create_directories(dir);
    return dir / name;
}

Image ramp() {
    Image image(8, 2, 3);
    for (int x = 0; x < 8; ++x)
        for (int y = 0; y < 2; ++y)
            for (int c = 0; c < 3; ++c) image.at(x, y)[c] = float(x) / 7.0f;
    return image;
}

/// The 8-bit values an image file holds, as stored (no colour conversion).
std::vector<std::uint8_t> stored_codes(const std::filesystem::path& path) {
    OIIO::ImageBuf file(path.string());
    std::vector<std::uint8_t> codes(std::size_t(file.spec().image_pixels()) *
                                    std::size_t(file.spec().nchannels));
    REQUIRE(file.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, codes.data()));
    return codes;
}

std::string error_of(auto&& f) {
    return inkgrid::test::input_error_of(f);
}
} // namespace

TEST_CASE("PNG is sRGB-encoded 8-bit and reads back to the linear values", "[image]") {
    const auto path = scratch("ramp.png");
    write_image(path, ramp(), ImageKind::color);
    const Image back = read_image(path);
    REQUIRE(back.width == 8);
    REQUIRE(back.channels == 3);
    for (int x = 0; x < 8; ++x) CHECK(back.at(x, 0)[0] == Approx(float(x) / 7.0f).margin(0.01));
    Image data(1, 1, 1);
    data.pixels = {0.5f};
    const auto data_path = scratch("data.png");
    write_image(data_path, data, ImageKind::data);
    // Data images are stored as they are: 0.5 comes back as 128/255.
    CHECK(read_image(data_path).pixels[0] == Approx(128.0f / 255.0f).margin(0.003));
}

TEST_CASE("PNG holds the exact sRGB codes of the linear values", "[image]") {
    // Each code's first float and the float before it, and values out of range.
    std::vector<float> values = {0.5f, -1.0f, std::numeric_limits<float>::quiet_NaN(), 1.0f, 7.0f};
    for (int code = 1; code <= 255; ++code) {
        values.push_back(srgb8_encoder().threshold(code));
        values.push_back(std::nextafter(srgb8_encoder().threshold(code), 0.0f));
    }
    values.resize((values.size() + 2) / 3 * 3, 0.25f);
    Image image(int(values.size() / 3), 1, 3);
    std::copy(values.begin(), values.end(), image.pixels.begin());
    const auto path = scratch("codes.png");
    write_image(path, image, ImageKind::color);
    const std::vector<std::uint8_t> stored = stored_codes(path);
    REQUIRE(stored.size() == values.size());
    CHECK(int(stored[0]) == 188); // linear mid-grey is stored as sRGB 188, not 128
    CHECK(int(stored[1]) == 0);
    CHECK(int(stored[2]) == 0);
    CHECK(int(stored[3]) == 255);
    CHECK(int(stored[4]) == 255);
    int wrong = 0;
    for (int code = 1; code <= 255; ++code) {
        wrong += int(stored[std::size_t(3 + 2 * code)]) != code;
        wrong += int(stored[std::size_t(4 + 2 * code)]) != code - 1;
    }
    CHECK(wrong == 0);
    CHECK(OIIO::ImageBuf(path.string()).spec().get_string_attribute("oiio:ColorSpace") == "sRGB");
}

TEST_CASE("EXR keeps linear floats beyond 1", "[image]") {
    Image hdr(2, 1, 1);
    hdr.pixels = {3.25f, 1234.5f};
    const auto path = scratch("depth.exr");
    write_image(path, hdr, ImageKind::depth);
    const Image back = read_image(path);
    CHECK(back.pixels[0] == 3.25f);
    CHECK(back.pixels[1] == 1234.5f);
}

TEST_CASE("EXR colours past the largest half float are stored as it, not as infinity", "[image]") {
    Image bright(2, 1, 3);
    bright.pixels = {1e6f, 70000.0f, 2.5f, -1e9f, 0.25f, 65504.0f};
    const auto path = scratch("bright.exr");
    write_image(path, bright, ImageKind::color);
    const Image back = read_image(path);
    REQUIRE(back.pixels.size() == bright.pixels.size());
    const std::vector<float> expected = {65504.0f, 65504.0f, 2.5f, -65504.0f, 0.25f, 65504.0f};
    for (std::size_t i = 0; i < expected.size(); ++i) CHECK(back.pixels[i] == expected[i]);
}

TEST_CASE("TIFF and JPEG are written too", "[image]") {
    for (const char* name : {"ramp.tif", "ramp.jpg"}) {
        const auto path = scratch(name);
        write_image(path, ramp(), ImageKind::color);
        CHECK(read_image(path).at(7, 1)[1] == Approx(1.0f).margin(0.02));
    }
    // JPEG's 8 bits are sRGB codes too: flat linear mid-grey is stored as 188.
    Image grey(16, 16, 3);
    std::fill(grey.pixels.begin(), grey.pixels.end(), 0.5f);
    const auto path = scratch("grey.jpg");
    write_image(path, grey, ImageKind::color);
    const std::vector<std::uint8_t> stored = stored_codes(path);
    REQUIRE(stored.size() == grey.pixels.size());
    for (std::uint8_t code : stored) CHECK(std::abs(int(code) - 188) <= 1);
}

TEST_CASE("writes replace the file whole and leave no temporary behind", "[image]") {
    const auto path = scratch("replace.png", "replace");
    write_image(path, ramp(), ImageKind::color);
    Image other(3, 3, 3);
    write_image(path, other, ImageKind::color);
    CHECK(read_image(path).width == 3);
    for (const auto& entry : std::filesystem::directory_iterator(path.parent_path()))
        CHECK_THAT(entry.path().filename().string(), !Contains(".tmp"));
}

TEST_CASE("bad output paths are refused before anything is written", "[image][error]") {
    const auto good = scratch("keep.png");
    write_image(good, ramp(), ImageKind::color);
    const auto size = std::filesystem::file_size(good);
    CHECK_THAT(error_of([&] { check_output_path(scratch("out.bmpx")); }),
               Contains("unsupported image format \".bmpx\""));
    CHECK_THAT(error_of([&] { check_output_path(scratch("nowhere/out.png")); }),
               Contains("does not exist"));
    CHECK_THAT(error_of([&] { write_image(scratch("keep.webpx"), ramp(), ImageKind::color); }),
               Contains("unsupported"));
    CHECK_THAT(error_of([&] { read_image(scratch("missing.png")); }),
               Contains("missing.png: cannot read"));
    CHECK(std::filesystem::file_size(good) == size);
}

namespace {
/// A file's pixels as stored, with their alpha left unassociated (OpenImageIO would otherwise
/// multiply PNG and TIFF colours by it on reading).
std::vector<float> stored_unassociated(const std::filesystem::path& path, OIIO::ImageSpec* spec) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    OIIO::ImageBuf file(path.string(), 0, 0, nullptr, &config);
    REQUIRE(file.read(0, 0, true, OIIO::TypeDesc::FLOAT));
    *spec = file.nativespec();
    std::vector<float> values(std::size_t(spec->image_pixels()) * std::size_t(spec->nchannels));
    REQUIRE(file.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, values.data()));
    return values;
}
} // namespace

TEST_CASE("a transparent image: unassociated sRGB in PNG and TIFF, premultiplied in EXR",
          "[image][transparent]") {
    // Premultiplied RGBA: nothing; a quarter-covered pixel of colour (0.4, 0.2, 0.1); an opaque
    // one.
    Image rgba(3, 1, 4);
    rgba.pixels = {0, 0, 0, 0, 0.1f, 0.05f, 0.025f, 0.25f, 0.5f, 0.25f, 0.75f, 1};
    const float straight[3][3] = {{0, 0, 0}, {0.4f, 0.2f, 0.1f}, {0.5f, 0.25f, 0.75f}};
    const float alpha[3] = {0, 0.25f, 1};

    const auto png = scratch("rgba.png");
    write_image(png, rgba, ImageKind::color_alpha);
    OIIO::ImageSpec spec;
    std::vector<float> stored = stored_unassociated(png, &spec);
    REQUIRE(spec.nchannels == 4);
    REQUIRE(spec.alpha_channel == 3);
    const Srgb8Encoder& encode = srgb8_encoder();
    for (int i = 0; i < 3; ++i) {
        INFO("pixel " << i);
        for (int c = 0; c < 3; ++c)
            CHECK(std::lround(stored[std::size_t(4 * i + c)] * 255) == encode(straight[i][c]));
        CHECK(std::lround(stored[std::size_t(4 * i + 3)] * 255) == std::lround(alpha[i] * 255));
    }

    const auto tif = scratch("rgba.tif");
    write_image(tif, rgba, ImageKind::color_alpha);
    stored = stored_unassociated(tif, &spec);
    REQUIRE(spec.nchannels == 4);
    CHECK(spec.format == OIIO::TypeDesc::UINT16);
    CHECK(spec.get_int_attribute("oiio:UnassociatedAlpha") == 1);
    for (int i = 0; i < 3; ++i) {
        INFO("pixel " << i);
        for (int c = 0; c < 3; ++c)
            CHECK(stored[std::size_t(4 * i + c)] ==
                  Approx(linear_to_srgb(straight[i][c])).margin(2.0 / 65535));
        CHECK(stored[std::size_t(4 * i + 3)] == Approx(alpha[i]).margin(1.0 / 65535));
    }

    const auto exr = scratch("rgba.exr");
    write_image(exr, rgba, ImageKind::color_alpha);
    const Image back = read_image(exr);
    REQUIRE(back.channels == 4);
    for (std::size_t i = 0; i < rgba.pixels.size(); ++i)
        CHECK(back.pixels[i] == Approx(rgba.pixels[i]).epsilon(1e-3)); // half floats

    // JPEG has no alpha: refused before a render, and by the writer.
    const auto jpg = scratch("rgba.jpg");
    std::filesystem::remove(jpg);
    CHECK_NOTHROW(check_output_path(jpg));
    CHECK_THAT(error_of([&] { check_output_path(jpg, true); }),
               Contains("rgba.jpg: JPEG has no alpha channel"));
    CHECK_THAT(error_of([&] { write_image(jpg, rgba, ImageKind::color_alpha); }),
               Contains("JPEG has no alpha channel"));
    CHECK_FALSE(std::filesystem::exists(jpg));
}

#include "apps/pattern_chart.h"

#include "io/scene_loader.h"
#include "renderer/cancelled.h"
#include "renderer/srgb_curve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

namespace inkgrid {

namespace OIIO = OIIO_NAMESPACE;

namespace {

constexpr int kCells = 16;         ///< cells per row and per column
constexpr float kGutter = 0.8f;    ///< linear grey of the lines between cells
constexpr float kTextSrgb = 0.08f; ///< label ink, sRGB-encoded (near black)
constexpr const char* kFallbackFont = "DejaVuSans";

/// Pixel sizes of one cell, derived from its width.
struct CellLayout {
    int width, render_height, label_height, gutter, font_size;
    int pitch_x() const { return width + gutter; }
    int pitch_y() const { return render_height + label_height + gutter; }
};

CellLayout layout_for(int cell) {
    CellLayout l;
    l.width = cell;
    l.render_height = std::max(1, int(std::lround(cell * 0.75)));
    l.label_height = std::max(12, int(std::lround(cell * 0.18)));
    l.gutter = std::max(1, cell / 48);
    l.font_size = std::max(8, int(std::lround(l.label_height * 0.72)));
    return l;
}

/// The first of `preferred` and the fallback font that OpenImageIO can draw with. Lowers
/// `font_size` until "00000000" fits in `max_width` pixels (to 6 at least). Throws
/// std::runtime_error when neither font can be used.
std::string usable_font(const std::string& preferred, int max_width, int& font_size) {
    for (const std::string& font : {preferred, std::string(kFallbackFont)}) {
        if (!OIIO::ImageBufAlgo::text_size("00000000", font_size, font).defined()) {
            OIIO::geterror(); // clear the message before the next attempt
            continue;
        }
        while (font_size > 6 &&
               OIIO::ImageBufAlgo::text_size("00000000", font_size, font).width() > max_width)
            --font_size;
        return font;
    }
    throw std::runtime_error("cannot draw the chart's labels: neither the font " + preferred +
                             " nor " + kFallbackFont +
                             " is usable (Debian: apt-get install fonts-dejavu-core)");
}

} // namespace

Scene pattern_chart_scene(int cell) {
    const CellLayout l = layout_for(cell);
    // Grid lengths in world units for a gap of about 5 pixels in the darkest band: the camera
    // is about 2 units from the sphere, and a pixel there is 2 * 2 tan(18 deg) / height wide.
    const double pixel = 2.0 * 2.0 * std::tan(18.0 * 3.14159265358979 / 180.0) / l.render_height;
    const double gap = 5.0 * pixel, width = 0.35 * gap;
    char style[256];
    std::snprintf(style, sizeof style,
                  R"({ "pattern": "crosshatch", "gap": %.6g, "width": %.6g, "k": 3,
                       "grid": { "rotate": [0, 30, 0] } })",
                  gap, width);
    const std::string json = R"({
      "camera": { "position": [0.25, 1.45, 1.75], "look_at": [0.05, 0.4, 0], "fov": 36 },
      "image": { "width": )" +
                             std::to_string(l.width) + R"(, "height": )" +
                             std::to_string(l.render_height) +
                             R"(, "spp": 4 },
      "ambient": [0.06, 0.06, 0.06],
      "lights": [ { "type": "point", "position": [-1.6, 2.6, 2.0], "intensity": 0.95 } ],
      "materials": {
        "ball": { "diffuse": [0.9, 0.45, 0.12], "specular": [0.4, 0.4, 0.4], "shininess": 40 },
        "floor": { "diffuse": [0.82, 0.86, 0.9] }
      },
      "default_style": )" + std::string(style) +
                             R"(,
      "objects": [
        { "type": "sphere", "center": [0, 0.45, 0], "radius": 0.45, "material": "ball" },
        { "type": "plane", "size": [24, 24], "material": "floor" }
      ]
    })";
    return parse_scene(json, "<pattern chart scene>", ".").scene;
}

hatch::Pattern pattern_chart_pattern(int row, int column) {
    const int value = kCells * row + column; // the column string as a binary number
    std::string text(8, '0');
    for (int i = 0; i < 8; ++i) text[std::size_t(i)] = ((value >> (7 - i)) & 1) ? '1' : '0';
    return *hatch::parse_pattern(text);
}

Image render_pattern_chart(const PatternChartOptions& options) {
    CellLayout l = layout_for(options.cell);
    const std::string font = usable_font(options.font, l.width - 4, l.font_size);

    const int width = kCells * l.pitch_x() + l.gutter;
    const int height = kCells * l.pitch_y() + l.gutter;
    Image chart(width, height, 3);
    std::fill(chart.pixels.begin(), chart.pixels.end(), kGutter);

    // One scene and one BVH for all cells: only the styles' pattern changes between renders.
    Scene scene = pattern_chart_scene(options.cell);
    const PreparedScene prepared(scene, options.threads, nullptr, options.cancel);
    RenderOptions render_options;
    render_options.threads = options.threads;
    render_options.cancel = options.cancel;
    if (options.progress) {
        options.progress->tiles_total = kCells * kCells;
        options.progress->tiles_done = 0;
    }

    // Labels are drawn as coverage into one channel first, then blended in sRGB space, so that
    // their anti-aliased edges look as the font intends once the chart is sRGB-encoded.
    OIIO::ImageBuf coverage(OIIO::ImageSpec(width, height, 1, OIIO::TypeDesc::FLOAT));
    OIIO::ImageBufAlgo::zero(coverage);

    RenderResult rendered; // each cell draws into the images of the cell before
    for (int row = 0; row < kCells; ++row)
        for (int column = 0; column < kCells; ++column) {
            const hatch::Pattern pattern = pattern_chart_pattern(row, column);
            for (Style& style : scene.styles) style.hatch.pattern = pattern;
            if (options.cancel && options.cancel->load()) throw RenderCancelled();
            rendered = render(scene, prepared, render_options, std::move(rendered));
            const Image& cell = rendered.beauty;

            const int x0 = l.gutter + column * l.pitch_x(), y0 = l.gutter + row * l.pitch_y();
            for (int y = 0; y < l.render_height; ++y)
                std::copy_n(cell.at(0, y), std::size_t(l.width) * 3, chart.at(x0, y0 + y));
            for (int y = y0 + l.render_height; y < y0 + l.render_height + l.label_height; ++y)
                std::fill_n(chart.at(x0, y), std::size_t(l.width) * 3, 1.0f);
            const int label_centre = y0 + l.render_height + l.label_height / 2;
            if (!OIIO::ImageBufAlgo::render_text(coverage, x0 + l.width / 2, label_centre,
                                                 hatch::to_column(pattern), l.font_size, font, 1.0f,
                                                 OIIO::ImageBufAlgo::TextAlignX::Center,
                                                 OIIO::ImageBufAlgo::TextAlignY::Center))
                throw std::runtime_error("cannot draw a label: " + coverage.geterror());
            if (options.progress) ++options.progress->tiles_done;
        }

    std::vector<float> ink(std::size_t(width) * height);
    coverage.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, ink.data());
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float c = std::clamp(ink[std::size_t(y) * width + x], 0.0f, 1.0f);
            if (c <= 0.0f) continue;
            const float value = srgb_to_linear(1.0f - c * (1.0f - kTextSrgb));
            float* p = chart.at(x, y);
            p[0] = p[1] = p[2] = value;
        }
    return chart;
}

} // namespace inkgrid

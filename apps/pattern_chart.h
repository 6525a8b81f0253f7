// The pattern chart: one small scene in all 256 patterns, as a labelled 16x16 contact sheet.
#pragma once

#include "hatch/pattern.h"
#include "renderer/image.h"
#include "renderer/render.h"
#include "renderer/scene.h"

#include <atomic>
#include <string>

namespace inkgrid {

/// Smallest and largest cell width `inkgrid patterns --cell` accepts, in pixels.
inline constexpr int kChartMinCell = 48;
inline constexpr int kChartMaxCell = 512;

struct PatternChartOptions {
    int cell = 96;   ///< width of one cell's render in pixels; its height is 3/4 of that
    int threads = 0; ///< render threads, 0: all cores
    /// Font of the labels: a file, or a name OpenImageIO looks up in the system's font folders.
    std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    RenderProgress* progress = nullptr;        ///< if set: tiles_total 256, tiles_done counts cells
    const std::atomic<bool>* cancel = nullptr; ///< if set: stops between cells (RenderCancelled)
};

/// The scene of one cell at `cell` pixels wide: a sphere on a plane under one light, every
/// object in one style whose gap and width scale with the cell, so lines stay a few pixels apart.
Scene pattern_chart_scene(int cell);

/// The pattern of cell (row, column), both 0..15: its 8-character column read as a binary
/// number, first character most significant, is 16 row + column. So a row shares the first four
/// characters and a column the last four; `00000000` is top left, `11111111` bottom right.
hatch::Pattern pattern_chart_pattern(int row, int column);

/// Renders the chart: 16 x 16 cells, each the scene in one pattern over a label with its
/// 8-character column, separated by thin gutters. Linear RGB, rows top to bottom. Throws
/// std::runtime_error when the font cannot be used (before rendering anything).
Image render_pattern_chart(const PatternChartOptions& options);

} // namespace inkgrid

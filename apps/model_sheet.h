// A model sheet: one model seen from several views at one scale, the panels side by side in one
// image, as a character's turnaround or a part's three views are drawn.
#pragma once

#include "io/model_scene.h"
#include "renderer/render.h"

#include <cstddef>
#include <functional>
#include <span>

namespace inkgrid {

/// Renders `scene` (from load_model_scene(), lit for any view) from each of `views` in turn,
/// framed at one scale (frame_model_sheet()) and lit for each (light_model()), on one BVH. The
/// image and each AOV hold the panels side by side, left to right, each of the scene's size.
/// `before_panel(i)` runs before panel i. Cancelled, the result is incomplete: the panels not
/// finished are black (and their tiles as render() leaves them). Throws what render() throws.
RenderResult render_model_sheet(Scene& scene, std::span<const ModelView> views,
                                const RenderOptions& options,
                                const std::function<void(std::size_t)>& before_panel);

/// The bytes the sheet's images take beyond one panel's: what to reserve before rendering it.
std::size_t model_sheet_bytes(const Scene& scene, std::size_t views, const RenderOptions& options);

} // namespace inkgrid

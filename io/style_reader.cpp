#include "io/style_reader.h"

#include "io/input_error.h"
#include "io/outline_reader.h"

namespace inkgrid {

std::string pattern_name_list() {
    std::string names;
    for (const hatch::NamedPattern& p : hatch::named_patterns())
        names += (names.empty() ? "" : ", ") + std::string(p.name);
    return names;
}

namespace {

/// A colour field that may also be a keyword meaning "the method's own colour".
std::optional<glm::vec3> read_color_choice(JsonFields& f, std::string_view key,
                                           std::string_view keyword) {
    const Json* v = f.get(key);
    if (!v) return std::nullopt;
    if (v->is_string()) {
        if (v->get<std::string>() == keyword) return std::nullopt;
        f.fail(f.pointer_to(key), "expected \"" + std::string(keyword) +
                                      "\" or an RGB colour, got " + quote(v->get<std::string>()));
    }
    const glm::vec3 c = read_vec3(*v, f.pointer_to(key), f.file());
    if (c.r < 0 || c.g < 0 || c.b < 0) f.fail(f.pointer_to(key), "colour components must be >= 0");
    return c;
}

} // namespace

Style read_style(const Json& value, const std::string& pointer, const std::string& file,
                 const Outline& outline_defaults) {
    JsonFields f(value, pointer, file);
    Style style;
    style.outline = outline_defaults;
    if (const Json* outline = f.get("outline"))
        style.outline = read_outline(*outline, f.pointer_to("outline"), file, outline_defaults);
    hatch::HatchParams& h = style.hatch;
    if (f.has("pattern")) {
        const std::string text = f.string("pattern", "");
        const auto pattern = hatch::parse_pattern(text);
        if (!pattern)
            f.fail(f.pointer_to("pattern"), quote(text) +
                                                " is not a pattern: give 8 characters of 0 and 1 "
                                                "(first for b_u b_v b_w = 000) or one of " +
                                                pattern_name_list());
        h.pattern = *pattern;
    }
    h.gap = float(f.number("gap", h.gap, 1e-9, 1e9));
    h.width = float(f.number("width", h.width, 0.0, 1e9));
    h.k = float(f.number("k", h.k, 0.0, 30.0));
    const std::string antialias = f.string("antialias", "coverage");
    if (antialias == "coverage")
        h.antialias = hatch::Antialias::coverage;
    else if (antialias == "paper")
        h.antialias = hatch::Antialias::paper;
    else if (antialias == "none")
        h.antialias = hatch::Antialias::none;
    else
        f.fail(f.pointer_to("antialias"),
               "expected \"coverage\", \"paper\" or \"none\", got " + quote(antialias));
    const std::string tone = f.string("tone", "stepped");
    if (tone == "stepped")
        h.tone = hatch::Tone::stepped;
    else if (tone == "smooth")
        h.tone = hatch::Tone::smooth;
    else
        f.fail(f.pointer_to("tone"), "expected \"stepped\" or \"smooth\", got " + quote(tone));
    const std::string units = f.string("width_units", "world");
    if (units != "world" && units != "pixels")
        f.fail(f.pointer_to("width_units"),
               "expected \"world\" or \"pixels\", got " + quote(units));
    style.width_in_pixels = units == "pixels";

    if (const Json* grid = f.get("grid")) {
        JsonFields g(*grid, f.pointer_to("grid"), file);
        const glm::vec3 rotate = g.vec3("rotate", glm::vec3(0.0f));
        const float scale = float(g.number("scale", 1.0, 1e-9, 1e9));
        const glm::vec3 offset = g.vec3("offset", glm::vec3(0.0f));
        const std::string anchor = g.string("anchor", "world");
        if (anchor != "world" && anchor != "object")
            g.fail(g.pointer_to("anchor"),
                   "expected \"world\" or \"object\", got " + quote(anchor));
        g.finish();
        style.grid = hatch::make_grid_frame(rotate, scale, offset);
        style.anchor_to_object = anchor == "object";
    }
    style.shadow_color = read_color_choice(f, "shadow_color", "lit");
    style.surface_color = read_color_choice(f, "surface_color", "diffuse");
    f.finish();
    return style;
}

} // namespace inkgrid

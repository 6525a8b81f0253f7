#include "io/outline_reader.h"

#include "io/input_error.h"

namespace inkgrid {

namespace {

/// Applies the keys every level may set.
void read_outline_keys(JsonFields& f, Outline& o) {
    o.enabled = f.boolean("enabled", true);
    o.width = float(f.number("width", o.width, 0.0, 1000.0));
    if (f.has("units")) {
        const std::string units = f.string("units", "");
        if (units != "relative" && units != "pixels")
            f.fail(f.pointer_to("units"),
                   "expected \"relative\" or \"pixels\", got \"" + units + "\"");
        o.width_relative = units == "relative";
    }
    o.color = f.color("color", o.color);
    o.silhouette = f.boolean("silhouette", o.silhouette);
    o.boundary = f.boolean("boundary", o.boundary);
    o.crease = f.boolean("crease", o.crease);
    o.intersection = f.boolean("intersection", o.intersection);
    o.crease_degrees = float(f.number("crease_angle", o.crease_degrees, 0.0, 180.0));
    if (const Json* taper = f.get("taper")) {
        JsonFields t(*taper, f.pointer_to("taper"), f.file());
        o.taper_near = float(t.number("near", o.taper_near, 0.0, 1e12));
        o.taper_far = float(t.number("far", o.taper_far, 0.0, 1e12));
        o.taper_scale = float(t.number("scale", o.taper_scale, 0.0, 100.0));
        t.finish();
        if (!(o.taper_far > o.taper_near))
            t.fail(t.pointer_to("far"), "must be greater than \"near\"");
    }
}

} // namespace

Outline read_outline(const Json& value, const std::string& pointer, const std::string& file,
                     const Outline& base) {
    Outline o = base;
    if (value.is_boolean()) {
        o.enabled = value.get<bool>();
        return o;
    }
    if (!value.is_object())
        throw InputError(file, pointer,
                         "expected true, false or an object of outline settings, got " +
                             describe_json_type(value));
    JsonFields f(value, pointer, file);
    read_outline_keys(f, o);
    f.finish();
    return o;
}

void read_scene_outline(const Json& value, const std::string& pointer, const std::string& file,
                        Outline& defaults, OutlineSettings& settings) {
    if (!value.is_object()) {
        defaults = read_outline(value, pointer, file, defaults);
        return;
    }
    JsonFields f(value, pointer, file);
    read_outline_keys(f, defaults);
    settings.probes = f.integer("probes", settings.probes, 3, 64);
    settings.rings = f.integer("rings", settings.rings, 1, 8);
    settings.refine = f.integer("refine", settings.refine, 0, 8);
    if (settings.probes * settings.rings > 64)
        f.fail(f.pointer_to("probes"), "probes x rings must be at most 64");
    settings.depth_threshold =
        float(f.number("depth_threshold", settings.depth_threshold, 1e-6, 10.0));
    f.finish();
}

} // namespace inkgrid

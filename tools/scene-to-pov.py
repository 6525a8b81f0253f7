#!/usr/bin/env python3
"""scene-to-pov.py: convert an inkgrid scene JSON to a POV-Ray 3.7 scene, for speed comparisons.

    python3 tools/scene-to-pov.py SCENE.json OUT.pov

Python 3 standard library only. It covers what assets/scenes/bench-bunny.json uses and stops with
a clear message on anything else:

  * camera: position, look_at, up, vertical fov (inkgrid's) -> POV's horizontal `angle`, computed
    in the .pov from image_width / image_height, so the file fits any +W/+H;
  * background, ambient;
  * point lights (colour x intensity, shadows, no falloff, as in inkgrid);
  * named or inline materials: diffuse, specular, shininess (no textures);
  * objects of type "mesh" (an OBJ file, without vn normals) and "plane" (inkgrid's finite quad),
    without "transform".

The hatching styles are ignored: POV-Ray renders the Phong shading only (inkgrid's
`--pattern phong`).

inkgrid is right-handed (image right = forward x up) and POV-Ray left-handed, so the camera gets
`right -x*aspect` (the documented way to make a POV camera right-handed); the geometry and the
light keep their coordinates unchanged.

Known difference: POV-Ray turns the interpolated (smooth) normal to face the viewer, inkgrid
turns it to the side of the geometric normal. Where a smooth normal faces away from the camera
on a silhouette (the tops of the bunny's ears), POV-Ray shades a thin dark rim that inkgrid does
not. No scene setting changes this. Near the shadow terminator, inkgrid traces blocked shadow
rays again from the mesh's smooth surface (an object's "terminator_offset", on by default) and
POV-Ray does not: its shadows there follow the triangles in steps. With "terminator_offset": 0
on the mesh the rest matches to 8-bit rounding.
"""

import json
import math
import os
import sys

# inkgrid's defaults (renderer/scene.h, io/scene_loader.cpp).
DEFAULT_CAMERA = {"position": [0.0, 1.0, 4.0], "look_at": [0.0, 0.5, 0.0], "up": [0.0, 1.0, 0.0],
                  "fov": 45.0}
DEFAULT_MATERIAL = {"diffuse": [0.8, 0.8, 0.8], "specular": [0.0, 0.0, 0.0], "shininess": 32.0}
TOP_KEYS = {"camera", "image", "background", "ambient", "lights", "materials", "styles",
            "default_style", "objects"}


class Unsupported(Exception):
    pass


def fail(where, message):
    raise Unsupported(f"{where}: {message}")


# --- small vector helpers ------------------------------------------------------------------------

def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def add(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def scale(a, s):
    return [a[0] * s, a[1] * s, a[2] * s]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def length(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def normalize(a):
    n = length(a)
    return [a[0] / n, a[1] / n, a[2] / n] if n > 0 else [0.0, 0.0, 0.0]


def num(x):
    """A number as POV-Ray reads it, short but exact enough (9 significant digits)."""
    s = f"{x:.9g}"
    return "0" if s in ("-0", "0") else s


def vec(v):
    return "<" + ", ".join(num(c) for c in v) + ">"


# --- reading the JSON ----------------------------------------------------------------------------

def get_vec3(obj, key, default, where):
    value = obj.get(key, default)
    if (not isinstance(value, list) or len(value) != 3
            or not all(isinstance(c, (int, float)) and not isinstance(c, bool) for c in value)):
        fail(f"{where}/{key}", "expected an array of three numbers")
    return [float(c) for c in value]


def get_color(obj, key, default, where):
    value = obj.get(key, default)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [float(value)] * 3
    return get_vec3(obj, key, default, where)


def get_number(obj, key, default, where):
    value = obj.get(key, default)
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        fail(f"{where}/{key}", "expected a number")
    return float(value)


def only_keys(obj, allowed, where):
    if not isinstance(obj, dict):
        fail(where, "expected an object")
    extra = sorted(set(obj) - set(allowed))
    if extra:
        fail(where, "not supported by scene-to-pov.py: " + ", ".join(f'"{k}"' for k in extra))


def read_material(value, where):
    only_keys(value, {"diffuse", "specular", "shininess"}, where)
    return {"diffuse": get_color(value, "diffuse", DEFAULT_MATERIAL["diffuse"], where),
            "specular": get_color(value, "specular", DEFAULT_MATERIAL["specular"], where),
            "shininess": get_number(value, "shininess", DEFAULT_MATERIAL["shininess"], where)}


# --- geometry ------------------------------------------------------------------------------------

def load_obj(path):
    """Positions and triangles of an OBJ as inkgrid's loader sees it (io/obj_loader.cpp):
    polygons fanned from their first corner, zero-area triangles dropped, only referenced
    vertices kept. Returns (positions, triangles, normals) with area-weighted smooth normals."""
    if not os.path.isfile(path):
        fail(path, "no such file")
    positions = []
    faces = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            tokens = line.split()
            if not tokens or tokens[0].startswith("#"):
                continue
            key = tokens[0]
            where = f"{path}: line {number}"
            if key == "v":
                if len(tokens) < 4:
                    fail(where, "a vertex needs three coordinates")
                try:
                    p = [float(t) for t in tokens[1:4]]
                except ValueError:
                    fail(where, "vertex coordinate is not a number")
                if not all(math.isfinite(c) for c in p):
                    fail(where, "vertex coordinate is not finite")
                positions.append(p)
            elif key == "f":
                corners = []
                for token in tokens[1:]:
                    parts = token.split("/")
                    if len(parts) >= 3 and parts[2] != "":
                        fail(where, "face corners with normals (v//vn) are not supported: "
                                    "scene-to-pov.py computes smooth normals only")
                    try:
                        index = int(parts[0])
                    except ValueError:
                        fail(where, f'face vertex "{token}" is not an index')
                    if index == 0 or abs(index) > len(positions):
                        fail(where, f"face refers to vertex {index} but only "
                                    f"{len(positions)} are defined before it")
                    corners.append(index - 1 if index > 0 else len(positions) + index)
                if len(corners) < 3:
                    fail(where, "a face needs at least three vertices")
                faces.append(corners)
            elif key == "vn":
                fail(where, "OBJ normals (vn) are not supported: scene-to-pov.py computes "
                            "smooth normals only")
            elif key in ("vt", "o", "g", "s", "usemtl", "mtllib", "l", "p"):
                # vt: no textures here; o/g/s: grouping; usemtl/mtllib: the scene names the
                # material (inkgrid then ignores the OBJ's); l/p: tinyobjloader skips them.
                continue
            else:
                fail(where, f'unsupported OBJ statement "{key}"')

    # Keep only referenced vertices, in first-use order (inkgrid's numbering; same geometry).
    remap = {}
    out_positions = []
    triangles = []
    degenerate = 0
    for corners in faces:
        for c in range(1, len(corners) - 1):
            a, b, d = corners[0], corners[c], corners[c + 1]
            pa, pb, pd = positions[a], positions[b], positions[d]
            area = cross(sub(pb, pa), sub(pd, pa))
            if not (area[0] ** 2 + area[1] ** 2 + area[2] ** 2 > 0.0):
                degenerate += 1
                continue
            tri = []
            for i in (a, b, d):
                if i not in remap:
                    remap[i] = len(out_positions)
                    out_positions.append(positions[i])
                tri.append(remap[i])
            triangles.append(tri)
    if not triangles:
        fail(path, "the file has no usable triangles")
    if degenerate:
        print(f"scene-to-pov.py: {path}: dropped {degenerate} degenerate triangle(s), "
              "as inkgrid does", file=sys.stderr)

    # Area-weighted vertex normals: the sum of the unnormalised face normals (|cross| = 2 x area).
    normals = [[0.0, 0.0, 0.0] for _ in out_positions]
    for t in triangles:
        p0, p1, p2 = (out_positions[i] for i in t)
        n = cross(sub(p1, p0), sub(p2, p0))
        for i in t:
            normals[i] = add(normals[i], n)
    normals = [normalize(n) for n in normals]
    # A vertex whose normals cancel gets a zero normal in inkgrid, which then falls back to the
    # facet normal where the interpolation vanishes; POV-Ray rejects zero normals, so give those
    # vertices the normal of their first triangle.
    for t in triangles:
        for i in t:
            if normals[i] == [0.0, 0.0, 0.0]:
                p0, p1, p2 = (out_positions[j] for j in t)
                normals[i] = normalize(cross(sub(p1, p0), sub(p2, p0)))
    return out_positions, triangles, normals


def make_plane(point, normal, size):
    """inkgrid's finite plane (io/scene_loader.cpp make_plane): a quad of size[0] x size[1]."""
    reference = [0.0, 1.0, 0.0] if abs(normal[1]) < 0.999 else [0.0, 0.0, -1.0]
    t1 = scale(normalize(cross(reference, normal)), 0.5 * size[0])
    t2 = scale(normalize(cross(normal, t1)), 0.5 * size[1])
    positions = [sub(sub(point, t1), t2), sub(add(point, t1), t2), add(add(point, t1), t2),
                 add(sub(point, t1), t2)]
    return positions, [[0, 1, 2], [0, 2, 3]], [normal] * 4


# --- writing POV-Ray -----------------------------------------------------------------------------

def finish_block(material, ambient):
    ks = material["specular"]
    phong = (ks[0] + ks[1] + ks[2]) / 3.0
    if max(ks) - min(ks) > 1e-6:
        print(f"scene-to-pov.py: warning: coloured specular {ks} becomes the grey phong "
              f"{phong:.4g} (POV-Ray's phong amount is one number)", file=sys.stderr)
    lines = [
        "finish {",
        f"  ambient rgb {vec(ambient)}  // x the pigment x ambient_light 1 = ambient x kd",
        "  diffuse 1 brilliance 1        // kd (the pigment) x N.L x light colour",
    ]
    if phong > 0:
        lines.append(f"  phong {num(phong)} phong_size {num(material['shininess'])}"
                     "  // ks x (R.V)^shininess x light colour")
    else:
        lines.append("  phong 0")
    lines += ["  specular 0 reflection 0 crand 0", "}"]
    return "\n  ".join(lines)


def mesh2_block(name, positions, triangles, normals, material, ambient):
    out = [f"// {name}: {len(positions)} vertices, {len(triangles)} triangles",
           "mesh2 {", f"  vertex_vectors {{ {len(positions)},"]
    out += ["    " + vec(p) + ("," if i + 1 < len(positions) else "")
            for i, p in enumerate(positions)]
    out += ["  }", f"  normal_vectors {{ {len(normals)},"]
    out += ["    " + vec(n) + ("," if i + 1 < len(normals) else "")
            for i, n in enumerate(normals)]
    out += ["  }", f"  face_indices {{ {len(triangles)},"]
    out += ["    <" + ", ".join(str(i) for i in t) + ">" + ("," if k + 1 < len(triangles) else "")
            for k, t in enumerate(triangles)]
    out += ["  }",
            "  // normal_indices left out: the normals are indexed like the vertices",
            f"  pigment {{ rgb {vec(material['diffuse'])} }}  // kd",
            "  " + finish_block(material, ambient),
            "}", ""]
    return "\n".join(out)


def convert(scene_path, out_path):
    with open(scene_path, encoding="utf-8") as f:
        try:
            scene = json.load(f)
        except json.JSONDecodeError as e:
            fail(scene_path, f"not valid JSON: {e}")
    only_keys(scene, TOP_KEYS, scene_path)
    base = os.path.dirname(os.path.abspath(scene_path))

    camera = scene.get("camera", {})
    only_keys(camera, {"position", "look_at", "up", "fov"}, "/camera")
    position = get_vec3(camera, "position", DEFAULT_CAMERA["position"], "/camera")
    look_at = get_vec3(camera, "look_at", DEFAULT_CAMERA["look_at"], "/camera")
    up = get_vec3(camera, "up", DEFAULT_CAMERA["up"], "/camera")
    fov = get_number(camera, "fov", DEFAULT_CAMERA["fov"], "/camera")
    background = get_color(scene, "background", [1.0, 1.0, 1.0], "")
    ambient = get_color(scene, "ambient", [0.08, 0.08, 0.08], "")

    materials = {}
    for name, value in scene.get("materials", {}).items():
        materials[name] = read_material(value, f"/materials/{name}")

    if "lights" not in scene:
        fail("/lights", "missing: inkgrid's default light is not supported here")
    lights = []
    for i, light in enumerate(scene["lights"]):
        where = f"/lights/{i}"
        if not isinstance(light, dict) or light.get("type") != "point":
            kind = light.get("type") if isinstance(light, dict) else None
            fail(f"{where}/type", f'light type "{kind}" is not supported (only point)')
        only_keys(light, {"type", "position", "color", "intensity"}, where)
        color = scale(get_color(light, "color", [1.0, 1.0, 1.0], where),
                      get_number(light, "intensity", 1.0, where))
        lights.append((get_vec3(light, "position", None, where), color))

    objects = []
    for i, obj in enumerate(scene.get("objects", [])):
        where = f"/objects/{i}"
        kind = obj.get("type")
        name = obj.get("name", f"{kind} {i}")
        if "material" not in obj:
            material = dict(DEFAULT_MATERIAL)
        elif isinstance(obj["material"], str):
            if obj["material"] not in materials:
                fail(f"{where}/material", f'no material named "{obj["material"]}"')
            material = materials[obj["material"]]
        else:
            material = read_material(obj["material"], f"{where}/material")
        common = {"type", "name", "material", "style"}  # style: hatching, not rendered by POV
        if kind == "mesh":
            # terminator_offset: POV-Ray has no such lift; its shadows are the triangles' own.
            only_keys(obj, common | {"file", "terminator_offset"}, where)
            if not isinstance(obj.get("file"), str):
                fail(f"{where}/file", "expected the OBJ file name")
            geometry = load_obj(os.path.join(base, obj["file"]))
        elif kind == "plane":
            only_keys(obj, common | {"point", "normal", "size"}, where)
            point = get_vec3(obj, "point", [0.0, 0.0, 0.0], where)
            normal = get_vec3(obj, "normal", [0.0, 1.0, 0.0], where)
            if length(normal) == 0:
                fail(f"{where}/normal", "must not be zero")
            size = obj.get("size", [10.0, 10.0])
            if (not isinstance(size, list) or len(size) != 2
                    or not all(isinstance(s, (int, float)) and s > 0 for s in size)):
                fail(f"{where}/size", "expected two positive numbers")
            geometry = make_plane(point, normalize(normal), [float(s) for s in size])
        else:
            fail(f"{where}/type", f'object type "{kind}" is not supported (only mesh and plane)')
        objects.append(mesh2_block(f"{kind} \"{name}\"", *geometry, material, ambient))

    half_tan = math.tan(math.radians(fov) / 2.0)
    out = [
        f"// Converted from {os.path.basename(scene_path)} by tools/scene-to-pov.py (inkgrid).",
        "// Render with +A0.0 +AM1 +R2 for supersampling on every pixel (see povray-compare.sh).",
        "#version 3.7;",
        "",
        "// Colours are linear like inkgrid's; the PNG is written sRGB-encoded (File_Gamma default).",
        "global_settings { assumed_gamma 1.0 ambient_light rgb 1 }",
        "",
        f"background {{ rgb {vec(background)} }}",
        "",
        "// inkgrid's fov is vertical; POV-Ray's angle is horizontal: 2 atan(tan(fov / 2) x aspect).",
        "// POV-Ray is left-handed: `right -x*aspect` makes this camera right-handed like inkgrid's,",
        "// so the image is not mirrored. `sky` is inkgrid's up vector.",
        "camera {",
        "  perspective",
        f"  location {vec(position)}",
        "  up y",
        "  right -x*image_width/image_height",
        f"  sky {vec(up)}",
        f"  angle 2*degrees(atan({num(half_tan)}*image_width/image_height))  // vertical fov {num(fov)}",
        f"  look_at {vec(look_at)}",
        "}",
        "",
        "// Point lights: hard shadows, no falloff (POV-Ray's default, fade_power 0), like inkgrid's.",
    ]
    for p, c in lights:
        out.append(f"light_source {{ {vec(p)} color rgb {vec(c)} }}")
    out += [
        "",
        "// Materials: Phong = ambient x kd + sum of visible lights (kd N.L + ks (R.V)^n) x light.",
        "// POV-Ray's `phong p phong_size n` adds p x (R.V)^n x light colour, with R the mirror of",
        "// the view ray and V the light direction, which equals inkgrid's (R.V)^n with R the",
        "// mirrored light; `metallic` is off so the highlight is not tinted by the pigment. The",
        "// amount is one number: a coloured ks becomes its mean. `specular` (Blinn) is off.",
        "",
    ]
    out += objects
    with open(out_path, "w", encoding="utf-8") as f:
        f.write("\n".join(out))


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print("usage: scene-to-pov.py SCENE.json OUT.pov", file=sys.stderr)
        return 2
    try:
        convert(argv[1], argv[2])
    except Unsupported as e:
        print(f"scene-to-pov.py: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"scene-to-pov.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/env python3
"""Generates the scenes' textures (assets/textures/*.png) procedurally, with the standard library
only. Run from anywhere: python3 tools/make-textures.py. The PNGs are committed; this script is
how they were made and how to make them again."""
import math
import os
import random
import struct
import zlib

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets", "textures")


def write_png(path, width, height, pixel, channels=3):
    """pixel(x, y) -> (r, g, b), or (r, g, b, a) with channels=4, in 0..255; rows top to bottom;
    8-bit sRGB (the alpha linear, as PNG has it)."""
    rows = bytearray()
    for y in range(height):
        rows.append(0)  # filter: none
        for x in range(width):
            rows.extend(bytes(max(0, min(255, int(round(c)))) for c in pixel(x, y)))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6 if channels == 4 else 2, 0, 0, 0))
    png += chunk(b"sRGB", b"\x00") + chunk(b"IDAT", zlib.compress(bytes(rows), 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def floor_tiles(size=512, tiles=2, grout=6):
    """Checkered kitchen tiles, two tones, with grout lines and a little variation per tile."""
    rng = random.Random(1)
    shade = [[rng.uniform(-8, 8) for _ in range(tiles)] for _ in range(tiles)]
    tile = size // tiles

    def pixel(x, y):
        tx, ty = x // tile, y // tile
        lx, ly = x % tile, y % tile
        if lx < grout // 2 or lx >= tile - grout // 2 or ly < grout // 2 or ly >= tile - grout // 2:
            return (150, 150, 145)
        base = (238, 236, 228) if (tx + ty) % 2 == 0 else (120, 150, 178)
        s = shade[ty][tx]
        return tuple(c + s for c in base)

    write_png(os.path.join(OUT, "floor-tiles.png"), size, size, pixel)


def wallpaper(size=512, stripes=8):
    """Soft vertical stripes with a thin line between them."""
    width = size // stripes

    def pixel(x, y):
        lx = x % width
        if lx < 2:
            return (196, 168, 110)
        t = 0.5 + 0.5 * math.cos(2 * math.pi * (x // width) / 2)
        return (245 - 12 * t, 232 - 14 * t, 190 - 20 * t)

    write_png(os.path.join(OUT, "wallpaper.png"), size, size, pixel)


def leaves(size=256, count=34, sub=4):
    """A spray of leaves for a cut-out card: RGBA, the alpha each texel's share of leaf (sub x sub
    samples a texel), so that the edge a threshold draws through it is smooth, not a texel
    staircase. The colour is the topmost leaf's wherever a leaf touches the texel, and the
    leaves' mean green where none does, so that filtering the colour near a leaf's edge neither
    darkens nor lightens it."""
    rng = random.Random(7)
    shapes = []
    for i in range(count):
        angle = rng.uniform(0, 2 * math.pi)
        reach = math.sqrt(rng.uniform(0.02, 1.0)) * 0.36 * size
        cx, cy = size / 2 + reach * math.cos(angle), size / 2 + reach * math.sin(angle)
        turn = angle + rng.uniform(-0.5, 0.5)  # leaves point away from the middle
        length, width = rng.uniform(0.08, 0.12) * size, rng.uniform(0.03, 0.045) * size
        tone = rng.uniform(-25, 25)
        shapes.append((cx, cy, math.cos(turn), math.sin(turn), length, width, tone))
    mean = (70, 135, 60)

    def leaf_at(px, py):
        """The topmost leaf's colour at a point, or None."""
        for cx, cy, c, s, length, width, tone in reversed(shapes):  # the last drawn on top
            dx, dy = px - cx, py - cy
            if abs(dx) > length or abs(dy) > length:
                continue
            along, across = dx * c + dy * s, -dx * s + dy * c
            # A pointed leaf: an ellipse narrowed towards its tip.
            taper = 1.0 - 0.45 * max(0.0, along / length)
            if (along / length) ** 2 + (across / (width * taper)) ** 2 <= 1.0:
                vein = abs(across) < 1.2 and abs(along) < 0.85 * length
                return (150, 190, 110) if vein else (70 + tone, 135 + tone, 60 + tone / 2)
        return None

    def pixel(x, y):
        centre = leaf_at(x + 0.5, y + 0.5)
        hits, first = 0, None
        for j in range(sub):
            for i in range(sub):
                colour = leaf_at(x + (i + 0.5) / sub, y + (j + 0.5) / sub)
                if colour is not None:
                    hits += 1
                    first = first or colour
        colour = centre or first or mean
        return colour + (255 * hits / (sub * sub),)

    write_png(os.path.join(OUT, "leaves.png"), size, size, pixel, channels=4)


def trellis(size=128, bars=2, bar=14, sub=4):
    """A diagonal wooden lattice for a cut-out screen: RGBA, the alpha each texel's share of bar
    (sub x sub samples a texel) and 0 between the bars."""
    period = size // bars

    def wood(px, py):
        a, b = (px + py) % period, (px - py) % period
        on_a, on_b = a < bar, b < bar
        if not (on_a or on_b):
            return None
        # The bars of one direction pass over the other's, a little lighter.
        grain = 8 * math.sin(0.9 * (a if on_a else b))
        tone = 14 if on_a else 0
        return (176 + tone + grain, 128 + tone + grain, 82 + tone)

    def pixel(x, y):
        samples = [wood(x + (i + 0.5) / sub, y + (j + 0.5) / sub) for j in range(sub) for i in range(sub)]
        covered = [c for c in samples if c is not None]
        colour = wood(x + 0.5, y + 0.5) or (covered[0] if covered else (176, 128, 82))
        return colour + (255 * len(covered) / (sub * sub),)

    write_png(os.path.join(OUT, "trellis.png"), size, size, pixel, channels=4)


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    floor_tiles()
    wallpaper()
    leaves()
    trellis()

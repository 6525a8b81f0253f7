#!/usr/bin/env python3
"""Generates the kitchen's textures (assets/textures/*.png) procedurally, with the standard library
only. Run from anywhere: python3 tools/make-textures.py. The PNGs are committed; this script is
how they were made and how to make them again."""
import math
import os
import random
import struct
import zlib

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets", "textures")


def write_png(path, width, height, pixel):
    """pixel(x, y) -> (r, g, b) in 0..255; rows top to bottom; 8-bit sRGB."""
    rows = bytearray()
    for y in range(height):
        rows.append(0)  # filter: none
        for x in range(width):
            rows.extend(bytes(max(0, min(255, int(round(c)))) for c in pixel(x, y)))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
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


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    floor_tiles()
    wallpaper()

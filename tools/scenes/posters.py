"""Poster and sign images for the scenes' walls: deterministic PNGs of random shapes (standard
library only), so that a camera can recognise places (issue 15). Each poster seed gives one image;
scenes reuse one image on purpose where real buildings repeat themselves (the same sign at every
door)."""

import random
import struct
import zlib


def write_png(path, width, height, rgb):
    """8-bit RGB PNG; `rgb` is a bytearray of width * height * 3 values, row-major, top row first."""
    rows = b"".join(b"\x00" + bytes(rgb[y * width * 3:(y + 1) * width * 3]) for y in range(height))

    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    with open(path, "wb") as fh:
        fh.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) +
                 chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


def poster(seed, width=128, height=128):
    """A poster: a pale background with 30 filled rectangles, discs and bars in random colors."""
    rnd = random.Random(seed)
    bg = [rnd.randrange(170, 250) for _ in range(3)]
    rgb = bytearray(bg * (width * height))
    for _ in range(30):
        color = [rnd.randrange(0, 256) for _ in range(3)]
        kind = rnd.randrange(3)
        cx, cy = rnd.randrange(width), rnd.randrange(height)
        r = rnd.randrange(5, 22)
        for y in range(max(0, cy - r), min(height, cy + r)):
            for x in range(max(0, cx - r), min(width, cx + r)):
                dx, dy = x - cx, y - cy
                inside = (dx * dx + dy * dy <= r * r if kind == 0 else
                          abs(dy) <= r // 3 if kind == 1 else True)
                if inside:
                    i = 3 * (y * width + x)
                    rgb[i:i + 3] = bytes(color)
    # A dark frame, as printed posters have.
    for y in range(height):
        for x in range(width):
            if x < 3 or y < 3 or x >= width - 3 or y >= height - 3:
                i = 3 * (y * width + x)
                rgb[i:i + 3] = b"\x20\x20\x20"
    return rgb

#!/usr/bin/env python3
"""Checks the studio's scripted screenshots (docs/studio.md): the pictures are not blank, the
wire's colour is found where the chosen wire projects, and different candidates give different
pictures. PNGs are decoded here with zlib (no imaging package needed).

usage: check_shots.py SHOT.png WIRE_PIXELS.json [OTHER_SHOT.png ...]
  SHOT.png is compared with WIRE_PIXELS.json (written by the script's "wire_pixels" action right
  after the screenshot); every OTHER_SHOT.png must differ from SHOT.png.
"""
import json
import struct
import sys
import zlib

PANEL = 380  # the left panel's width in pixels (app.cpp kPanelWidth); the viewport is right of it


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    pos, idat, width = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise SystemExit(f"{path}: expected 8-bit RGB or RGBA, not interlaced")
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        f = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pr) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def pixel(img, x, y):
    w, h, bpp, rows = img
    o = x * bpp
    return rows[y][o], rows[y][o + 1], rows[y][o + 2]


def is_wire(rgb):
    """The wire's orange (app: 0.95, 0.45, 0.08), lit or in shade: its hue, not its brightness.
    Not the grey model, the blue feature lines, the red and magenta markers or the background."""
    r, g, b = rgb
    return r >= 70 and 0.3 < g / r < 0.65 and b / r < 0.25


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    shot = read_png(sys.argv[1])
    w, h = shot[0], shot[1]
    # 1. Not blank: the viewport shows many colours (the shaded model), not a flat background.
    colours = {pixel(shot, x, y) for y in range(0, h, 4) for x in range(PANEL, w, 4)}
    if len(colours) < 50:
        raise SystemExit(f"{sys.argv[1]}: looks blank ({len(colours)} colours in the viewport)")
    # 2. The wire's colour where the wire projects (a point may be hidden behind the model).
    meta = json.load(open(sys.argv[2]))
    pts = [(x, y) for x, y, seen in meta["points"]
           if seen and PANEL + 3 <= x < w - 3 and 3 <= y < h - 3]
    if len(pts) < 20:
        raise SystemExit(f"{sys.argv[2]}: too little of the wire in sight ({len(pts)} points)")
    hit = 0
    for x, y in pts:
        xi, yi = int(x), int(y)
        if any(is_wire(pixel(shot, xi + dx, yi + dy)) for dx in range(-3, 4) for dy in range(-3, 4)):
            hit += 1
    share = hit / len(pts)
    wire_total = sum(is_wire(pixel(shot, x, y)) for y in range(0, h, 2) for x in range(PANEL, w, 2))
    if share < 0.9:
        raise SystemExit(f"{sys.argv[1]}: wire colour at only {share:.0%} of the wire's points")
    # 3. Other candidates give other pictures.
    for other in sys.argv[3:]:
        o = read_png(other)
        if (o[0], o[1]) != (w, h):
            raise SystemExit(f"{other}: size differs from {sys.argv[1]}")
        differ = sum(pixel(shot, x, y) != pixel(o, x, y) for y in range(0, h, 2) for x in range(PANEL, w, 2))
        if differ < 200:
            raise SystemExit(f"{other}: same picture as {sys.argv[1]} ({differ} pixels differ)")
        print(f"{other}: {differ} sampled pixels differ from {sys.argv[1]}")
    print(f"{sys.argv[1]}: {len(colours)} colours, wire colour at {share:.0%} of {len(pts)} wire points in sight, "
          f"{wire_total} sampled wire pixels")


if __name__ == "__main__":
    main()

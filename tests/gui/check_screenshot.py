#!/usr/bin/python3.11
# SPDX-License-Identifier: MIT
# Checks that a formwork-gui screenshot shows a rendered, shaded mesh rather than a blank,
# black or background-only frame. Standard library only (zlib + struct PNG decoding), so the
# check does not share an image library with the program under test.
#
# usage: check_screenshot.py PNG [--size WxH] [--min-colours N] [--min-mesh-fraction F]
#                                [--max-mesh-fraction F]
# A pixel counts as background when it is within a small tolerance of the background colour
# of its row: the view's gradient is vertical, so each row has one background colour, taken
# from the row's two end pixels (the camera reset leaves a margin around the mesh).
import argparse
import struct
import sys
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CHANNELS = {0: 1, 2: 3, 4: 2, 6: 4}  # colour type -> samples per pixel (8-bit only)
TOLERANCE = 6  # per channel; covers rounding in the gradient, far below shading differences


class PngError(Exception):
    pass


def read_png(path):
    """Returns (width, height, rows) with rows a list of bytes objects of RGB triples."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(PNG_SIGNATURE):
        raise PngError("not a PNG file")
    pos = len(PNG_SIGNATURE)
    header = None
    idat = []
    while pos < len(data):
        if pos + 8 > len(data):
            raise PngError("truncated chunk header")
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if len(body) != length:
            raise PngError("truncated chunk " + kind.decode("latin-1"))
        crc = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
        if zlib.crc32(kind + body) & 0xFFFFFFFF != crc:
            raise PngError("bad CRC in chunk " + kind.decode("latin-1"))
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if header is None:
        raise PngError("no IHDR chunk")
    width, height, depth, colour_type, _, _, interlace = header
    if depth != 8 or colour_type not in CHANNELS or interlace != 0:
        raise PngError(f"unsupported PNG: depth {depth}, colour type {colour_type}, "
                       f"interlace {interlace} (expected 8-bit, non-interlaced)")
    raw = zlib.decompress(b"".join(idat))
    bpp = CHANNELS[colour_type]
    stride = width * bpp
    if len(raw) != height * (stride + 1):
        raise PngError("image data has the wrong size")

    rows = []
    previous = bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        filter_type = raw[start]
        line = bytearray(raw[start + 1:start + 1 + stride])
        if filter_type == 1:  # Sub
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 0xFF
        elif filter_type == 2:  # Up
            for i in range(stride):
                line[i] = (line[i] + previous[i]) & 0xFF
        elif filter_type == 3:  # Average
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + previous[i]) >> 1)) & 0xFF
        elif filter_type == 4:  # Paeth
            for i in range(stride):
                a = line[i - bpp] if i >= bpp else 0
                b = previous[i]
                c = previous[i - bpp] if i >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                predictor = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + predictor) & 0xFF
        elif filter_type != 0:
            raise PngError(f"bad filter type {filter_type} in row {y}")
        previous = line
        if bpp >= 3:
            rgb = bytes(b for i in range(0, stride, bpp) for b in line[i:i + 3])
        else:  # grey (+ alpha): replicate to RGB
            rgb = bytes(line[i] for i in range(0, stride, bpp) for _ in range(3))
        rows.append(rgb)
    return width, height, rows


def close(a, b):
    return abs(a[0] - b[0]) <= TOLERANCE and abs(a[1] - b[1]) <= TOLERANCE and \
        abs(a[2] - b[2]) <= TOLERANCE


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("png")
    parser.add_argument("--size", help="expected WxH")
    parser.add_argument("--min-colours", type=int, default=200,
                        help="least number of distinct colours on the mesh (shading)")
    parser.add_argument("--min-mesh-fraction", type=float, default=0.05)
    parser.add_argument("--max-mesh-fraction", type=float, default=0.95)
    args = parser.parse_args()

    try:
        width, height, rows = read_png(args.png)
    except (OSError, PngError, zlib.error) as error:
        print(f"{args.png}: {error}", file=sys.stderr)
        return 1

    failures = []
    if args.size:
        expected = tuple(int(v) for v in args.size.lower().split("x"))
        if (width, height) != expected:
            failures.append(f"size is {width}x{height}, expected {args.size}")

    all_colours = set()
    mesh_colours = set()
    mesh_pixels = 0
    for row in rows:
        left = row[0:3]
        right = row[-3:]
        for x in range(width):
            pixel = row[3 * x:3 * x + 3]
            all_colours.add(pixel)
            if not close(pixel, left) and not close(pixel, right):
                mesh_pixels += 1
                mesh_colours.add(pixel)
    fraction = mesh_pixels / float(width * height)

    print(f"{args.png}: {width}x{height}, {len(all_colours)} distinct colours, "
          f"{mesh_pixels} mesh pixels ({100 * fraction:.1f}%) with {len(mesh_colours)} colours")
    if len(all_colours) <= 1:
        failures.append("the image is a single colour (blank frame)")
    if fraction < args.min_mesh_fraction:
        failures.append(f"only {100 * fraction:.1f}% of the pixels differ from the background "
                        f"(at least {100 * args.min_mesh_fraction:.0f}% expected)")
    if fraction > args.max_mesh_fraction:
        failures.append(f"{100 * fraction:.1f}% of the pixels differ from the background: "
                        f"no background visible (camera not fitted?)")
    if len(mesh_colours) < args.min_colours:
        failures.append(f"the mesh shows {len(mesh_colours)} distinct colours, at least "
                        f"{args.min_colours} expected for smooth shading")
    for failure in failures:
        print(f"{args.png}: {failure}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

# SPDX-License-Identifier: MIT
"""Writes the fisheye benchmark case of image deformation into a folder: a 1000-pixel-wide
photo (opencv-doc's building.jpg, upscaled, or a chessboard when it is missing) distorted by the
equidistant lens of formwork.lens, and a constraints file straightening the fisheye images of a
grid of 10 + 10 straight lines. usage: make_fisheye_case.py OUT_DIR [MAX_EDGE_PX]"""
import json
import pathlib
import sys

import numpy as np

import formwork
from formwork import lens as lenses

BUILDING = pathlib.Path("/usr/share/doc/opencv-doc/examples/data/building.jpg")


def write_case(out, max_edge=20.0):
    """Writes OUT/fisheye.png and OUT/fisheye.json; returns what it wrote (paths, size, the lens
    and the number of curves). resources/sessions/photo_straighten.py imports this."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    width = 1000
    if BUILDING.exists():
        source = formwork.read_image(str(BUILDING))
        height = int(round(source.shape[0] * width / source.shape[1]))
        ys, xs = np.mgrid[0:height, 0:width]
        scale = source.shape[1] / width
        values, _ = lenses.sample_bilinear(source, ((xs + 0.5) * scale).ravel(), ((ys + 0.5) * scale).ravel())
        photo = values.reshape(height, width, -1).round().clip(0, 255).astype(np.uint8)
    else:
        height = 700
        ys, xs = np.mgrid[0:height, 0:width]
        photo = (((xs // 50 + ys // 50) % 2) * 200 + 30).astype(np.uint8)
    lens = lenses.EquidistantFisheye(width, height, hfov_deg=60.0, ratio=0.9)
    fisheye, _ = lens.distort_image(photo)
    formwork.write_image(str(out / "fisheye.png"), fisheye)
    curves = lenses.line_grid_curves(lens, rows=10, columns=10, samples=16)
    constraints = {"mesh": {"max_edge_px": max_edge},
                   "constraints": [{"type": "straight", "polyline": c.tolist()} for c in curves]}
    (out / "fisheye.json").write_text(json.dumps(constraints))
    return {"photo": str(out / "fisheye.png"), "constraints": str(out / "fisheye.json"),
            "source": str(BUILDING) if BUILDING.exists() else "chessboard", "width": width, "height": height,
            "lens": lens, "curves": len(curves), "max_edge_px": max_edge}


def main():
    out = pathlib.Path(sys.argv[1])
    max_edge = float(sys.argv[2]) if len(sys.argv) > 2 else 20.0
    case = write_case(out, max_edge)
    print(f"wrote {case['photo']} ({case['width']}x{case['height']}) and {case['constraints']} "
          f"({case['curves']} curves)")


if __name__ == "__main__":
    main()

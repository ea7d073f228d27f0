#!/usr/bin/env python3
"""Writes a dense scanned-looking model on a ground plate: a lumpy sphere of about `--triangles`
triangles (a UV grid whose radius varies like a sculpt), for the benchmark "a 1M-triangle model
under a sky: 200 shots in under 60 s" (issue #11, BENCHMARKS.md). No lights and no camera.

    make_dense_model.py --triangles 1000000 model.gltf
"""
import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import gltf_writer as gw  # noqa: E402


def lumpy_sphere(rings, segments):
    points, indices = [], []
    for j in range(rings + 1):
        theta = math.pi * j / rings
        for i in range(segments + 1):
            phi = 2.0 * math.pi * i / segments
            # Every term that varies with phi vanishes at the poles (sin 5 theta, sin theta),
            # so that each pole is one point and the surface is closed, as a sculpt is.
            bump = 1.0 + 0.08 * math.sin(5 * theta) * math.cos(7 * phi) + \
                0.03 * math.sin(theta) * math.sin(23 * theta + 3 * phi)
            r = bump
            points.append([r * math.sin(theta) * math.cos(phi), 1.2 + r * math.cos(theta),
                           -r * math.sin(theta) * math.sin(phi)])
    row = segments + 1
    for j in range(rings):
        for i in range(segments):
            a = j * row + i
            if j > 0:
                indices += [a, a + row + 1, a + 1]
            if j < rings - 1:
                indices += [a, a + row, a + row + 1]
    return points, indices


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("output", type=Path)
    parser.add_argument("--triangles", type=int, default=1_000_000)
    args = parser.parse_args()
    segments = max(8, round(math.sqrt(args.triangles)))
    rings = max(4, round(args.triangles / (2 * segments)))
    points, indices = lumpy_sphere(rings, segments)

    document = gw.GltfDocument()
    clay = document.add_material("clay", base_color=(0.7, 0.62, 0.55))
    ground = document.add_material("ground", base_color=(0.4, 0.42, 0.38))
    model = document.add_mesh("model", [document.add_primitive_data(
        points, indices, index_component=gw.UNSIGNED_INT, material=clay)])
    plate = [[-4, 0, 4], [4, 0, 4], [4, 0, -4], [-4, 0, -4]]
    floor = document.add_mesh("ground", [document.add_primitive_data(
        plate, [0, 1, 2, 0, 2, 3], material=ground)])
    document.set_scene([document.add_node(name="model", mesh=model),
                        document.add_node(name="ground", mesh=floor)])
    document.write(args.output)
    print("%s: %d triangles" % (args.output, len(indices) // 3 + 2))


if __name__ == "__main__":
    main()

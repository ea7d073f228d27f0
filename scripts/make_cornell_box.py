#!/usr/bin/env python3
"""Writes assets/cornell_box.gltf from the Cornell Program of Computer Graphics' published
Cornell Box data (https://www.graphics.cornell.edu/online/box/data.html), in millimetres.

Geometry: the walls, the short and tall blocks and the light, vertex for vertex as published.
The published light lies in the ceiling's plane; here the ceiling is cut around the light (eight
triangles) so the light sits flush in its opening, with no coplanar overlap to z-fight.

Colours: the published data are spectral. The RGB reflectances are the usual fits of those
spectra used by Mitsuba's "cbox" scene (white 0.725 0.71 0.68, red 0.63 0.065 0.05, green
0.14 0.45 0.091); the light's colour is that scene's emitter, radiance (18.387, 13.9873,
6.75357), given here as emitted radiosity (pi times the radiance) through
KHR_materials_emissive_strength.

Camera: the published camera at (278, 273, -800) looking along +z, up +y, focal length 0.035
and a 0.025 x 0.025 film, so yfov = 2 atan(0.0125 / 0.035).

With `--cells N` every triangle but the light's is cut into an N x N grid of smaller ones, as a
dense export (a subdivided Blender room) has them: `make_cornell_box.py --cells 20 dense.gltf`
writes 14,402 triangles, for the benchmarks of patches gathered from small
triangles (BENCHMARKS.md). The bundled asset is the plain one.
"""
import base64
import json
import math
import struct
import sys
from pathlib import Path

WHITE = (0.725, 0.71, 0.68)
RED = (0.63, 0.065, 0.05)
GREEN = (0.14, 0.45, 0.091)
LIGHT_RADIANCE = (18.387, 13.9873, 6.75357)

ROOM_INSIDE = (278.0, 274.4, 279.6)

# Each quad as published (the order of corners is fixed below so fronts face the light).
FLOOR = [(552.8, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 559.2), (549.6, 0.0, 559.2)]
BACK_WALL = [(549.6, 0.0, 559.2), (0.0, 0.0, 559.2), (0.0, 548.8, 559.2), (556.0, 548.8, 559.2)]
RIGHT_WALL = [(0.0, 0.0, 559.2), (0.0, 0.0, 0.0), (0.0, 548.8, 0.0), (0.0, 548.8, 559.2)]
LEFT_WALL = [(552.8, 0.0, 0.0), (549.6, 0.0, 559.2), (556.0, 548.8, 559.2), (556.0, 548.8, 0.0)]
CEILING = [(556.0, 548.8, 0.0), (556.0, 548.8, 559.2), (0.0, 548.8, 559.2), (0.0, 548.8, 0.0)]
LIGHT = [(343.0, 548.8, 227.0), (343.0, 548.8, 332.0), (213.0, 548.8, 332.0), (213.0, 548.8, 227.0)]
SHORT_BLOCK = [
    [(130.0, 165.0, 65.0), (82.0, 165.0, 225.0), (240.0, 165.0, 272.0), (290.0, 165.0, 114.0)],
    [(290.0, 0.0, 114.0), (290.0, 165.0, 114.0), (240.0, 165.0, 272.0), (240.0, 0.0, 272.0)],
    [(130.0, 0.0, 65.0), (130.0, 165.0, 65.0), (290.0, 165.0, 114.0), (290.0, 0.0, 114.0)],
    [(82.0, 0.0, 225.0), (82.0, 165.0, 225.0), (130.0, 165.0, 65.0), (130.0, 0.0, 65.0)],
    [(240.0, 0.0, 272.0), (240.0, 165.0, 272.0), (82.0, 165.0, 225.0), (82.0, 0.0, 225.0)],
]
TALL_BLOCK = [
    [(423.0, 330.0, 247.0), (265.0, 330.0, 296.0), (314.0, 330.0, 456.0), (472.0, 330.0, 406.0)],
    [(423.0, 0.0, 247.0), (423.0, 330.0, 247.0), (472.0, 330.0, 406.0), (472.0, 0.0, 406.0)],
    [(472.0, 0.0, 406.0), (472.0, 330.0, 406.0), (314.0, 330.0, 456.0), (314.0, 0.0, 456.0)],
    [(314.0, 0.0, 456.0), (314.0, 330.0, 456.0), (265.0, 330.0, 296.0), (265.0, 0.0, 296.0)],
    [(265.0, 0.0, 296.0), (265.0, 330.0, 296.0), (423.0, 330.0, 247.0), (423.0, 0.0, 247.0)],
]


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def centroid(points):
    return tuple(sum(p[i] for p in points) / len(points) for i in range(3))


def oriented(triangle, toward):
    """The triangle wound counter-clockwise as seen from the point `toward`."""
    a, b, c = triangle
    normal = cross(sub(b, a), sub(c, a))
    return [a, b, c] if dot(normal, sub(toward, a)) > 0 else [a, c, b]


def quad_triangles(quad):
    return [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]]


def ceiling_with_opening(outer, hole):
    """Eight triangles covering `outer` minus the rectangle `hole` (both in one plane)."""
    def corner(points, x_high, z_high):
        return next(p for p in points if (p[0] > 278) == x_high and (p[2] > 279.6) == z_high)

    ring = [(True, False), (True, True), (False, True), (False, False)]
    triangles = []
    for i in range(4):
        o0, o1 = corner(outer, *ring[i]), corner(outer, *ring[(i + 1) % 4])
        h0, h1 = corner(hole, *ring[i]), corner(hole, *ring[(i + 1) % 4])
        triangles += [[o0, o1, h1], [o0, h1, h0]]
    return triangles


def subdivided(triangle, cells):
    """The triangle cut into cells^2 smaller ones along a barycentric grid, wound as it is."""
    a, b, c = triangle

    def at(i, j):
        u, v = i / cells, j / cells
        return tuple(a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]) for k in range(3))

    pieces = []
    for i in range(cells):
        for j in range(cells - i):
            pieces.append([at(i, j), at(i + 1, j), at(i, j + 1)])
            if i + j + 1 < cells:
                pieces.append([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)])
    return pieces


def main(out_path, cells=1):
    below_light = (278.0, 0.0, 279.5)
    groups = [
        ("Floor", "White", [oriented(t, ROOM_INSIDE) for t in quad_triangles(FLOOR)]),
        ("Ceiling", "White",
         [oriented(t, ROOM_INSIDE) for t in ceiling_with_opening(CEILING, LIGHT)]),
        ("BackWall", "White", [oriented(t, ROOM_INSIDE) for t in quad_triangles(BACK_WALL)]),
        ("RightWall", "Green", [oriented(t, ROOM_INSIDE) for t in quad_triangles(RIGHT_WALL)]),
        ("LeftWall", "Red", [oriented(t, ROOM_INSIDE) for t in quad_triangles(LEFT_WALL)]),
        ("Light", "Light", [oriented(t, below_light) for t in quad_triangles(LIGHT)]),
    ]
    for name, block in (("ShortBlock", SHORT_BLOCK), ("TallBlock", TALL_BLOCK)):
        inside = centroid([p for quad in block for p in quad])
        triangles = []
        for quad in block:
            for t in quad_triangles(quad):
                # Block faces look away from the block's centre.
                away = tuple(2 * c - i for c, i in zip(centroid(t), inside))
                triangles.append(oriented(t, away))
        groups.append((name, "White", triangles))
    if cells > 1:
        groups = [(name, material, triangles if material == "Light" else
                   [piece for t in triangles for piece in subdivided(t, cells)])
                  for name, material, triangles in groups]

    materials = [
        {"name": "White", "pbrMetallicRoughness": {"baseColorFactor": [*WHITE, 1.0],
                                                   "metallicFactor": 0.0}},
        {"name": "Red", "pbrMetallicRoughness": {"baseColorFactor": [*RED, 1.0],
                                                 "metallicFactor": 0.0}},
        {"name": "Green", "pbrMetallicRoughness": {"baseColorFactor": [*GREEN, 1.0],
                                                   "metallicFactor": 0.0}},
    ]
    peak = max(LIGHT_RADIANCE)
    materials.append({
        "name": "Light",
        "pbrMetallicRoughness": {"baseColorFactor": [0.78, 0.78, 0.78, 1.0], "metallicFactor": 0.0},
        "emissiveFactor": [round(c / peak, 6) for c in LIGHT_RADIANCE],
        "extensions": {"KHR_materials_emissive_strength": {
            "emissiveStrength": round(math.pi * peak, 4)}},
    })
    material_index = {m["name"]: i for i, m in enumerate(materials)}

    blob = bytearray()
    accessors, views, meshes, nodes = [], [], [], []
    for name, material, triangles in groups:
        points = [p for t in triangles for p in t]
        offset = len(blob)
        for p in points:
            blob += struct.pack("<3f", *p)
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(points) * 12,
                      "target": 34962})
        accessors.append({
            "bufferView": len(views) - 1, "componentType": 5126, "count": len(points),
            "type": "VEC3",
            "min": [min(p[i] for p in points) for i in range(3)],
            "max": [max(p[i] for p in points) for i in range(3)],
        })
        meshes.append({"name": name, "primitives": [
            {"attributes": {"POSITION": len(accessors) - 1}, "material": material_index[material]}]})
        nodes.append({"name": name, "mesh": len(meshes) - 1})

    yfov = 2.0 * math.atan(0.0125 / 0.035)
    # glTF cameras look down their local -Z: a half turn about +Y makes it look along +z.
    nodes.append({"name": "CornellCamera", "camera": 0, "translation": [278.0, 273.0, -800.0],
                  "rotation": [0.0, 1.0, 0.0, 0.0]})
    document = {
        "asset": {"version": "2.0", "generator": "radiosity scripts/make_cornell_box.py",
                  "copyright": "Geometry: Cornell University Program of Computer Graphics"},
        "extensionsUsed": ["KHR_materials_emissive_strength"],
        "scene": 0,
        "scenes": [{"name": "CornellBox", "nodes": list(range(len(nodes)))}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "cameras": [{"name": "CornellCamera", "type": "perspective",
                     "perspective": {"yfov": round(yfov, 6), "aspectRatio": 1.0,
                                     "znear": 10.0, "zfar": 3000.0}}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," +
                     base64.b64encode(bytes(blob)).decode("ascii")}],
    }
    Path(out_path).write_text(json.dumps(document, indent=1) + "\n")


if __name__ == "__main__":
    arguments = sys.argv[1:]
    cells = 1
    if arguments[:1] == ["--cells"]:
        cells = int(arguments[1])
        arguments = arguments[2:]
    main(arguments[0] if arguments else
         str(Path(__file__).resolve().parent.parent / "assets" / "cornell_box.gltf"), cells)

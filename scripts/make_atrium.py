#!/usr/bin/env python3
"""Writes a textured two-storey atrium open to the sky, built the way a game level is: columns
and arches as dense meshes, curtains as finely gridded double-sided sheets, walls and floors as
grids of small quads, a tiled courtyard floor with a texture. No lights and no camera: it is lit
by `--sky` alone, like most files people download.

    make_atrium.py atrium.gltf               # about 250,000 triangles
    make_atrium.py --detail 2 atrium.gltf    # about four times as many

It is a benchmark scene for issue #11 (BENCHMARKS.md): the cost of a solve should follow the
light and the surface, not the triangle count. Units are metres, +Y up; one camera stands in
a corner of the courtyard (`--no-camera` leaves it out, for the framing of camera-less files).
"""
import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import gltf_writer as gw  # noqa: E402

COURT = 12.0  # half the courtyard's side
OUTER = 17.0  # half the building's side
STOREY = 5.0
BAY = 3.0  # column spacing


class Geometry:
    """One material's triangles, as positions, indices and texture coordinates."""

    def __init__(self):
        self.points, self.uvs, self.indices = [], [], []

    def grid(self, corner, u_axis, v_axis, cells_u, cells_v, uv_scale=1.0, shape=None):
        """A cells_u x cells_v grid over the parallelogram corner + s u_axis + t v_axis, front
        towards u_axis x v_axis; `shape(s, t)` may move each point (curtains, arches)."""
        first = len(self.points)
        for j in range(cells_v + 1):
            for i in range(cells_u + 1):
                s, t = i / cells_u, j / cells_v
                if shape:
                    p = shape(s, t)
                else:
                    p = [corner[k] + s * u_axis[k] + t * v_axis[k] for k in range(3)]
                self.points.append(p)
                self.uvs.append((s * uv_scale, t * uv_scale))
        row = cells_u + 1
        for j in range(cells_v):
            for i in range(cells_u):
                a = first + j * row + i
                self.indices += [a, a + 1, a + row + 1, a, a + row + 1, a + row]

    def triangle_count(self):
        return len(self.indices) // 3


def column(geometry, x, z, y0, height, radius, segments, rings):
    def shape(s, t):
        angle = -2.0 * math.pi * s
        y = y0 + t * height
        # A little entasis and fluting, so that the normals vary like a sculpted column's.
        r = radius * (1.0 - 0.08 * t) * (1.0 + 0.03 * math.cos(angle * 16))
        return [x + r * math.cos(angle), y, z + r * math.sin(angle)]

    geometry.grid(None, None, None, segments, rings, shape=shape)


def arch(geometry, centre, along, y_spring, span, depth, segments):
    """The underside (intrados) of a round arch between two columns; `along` is the unit
    direction from one column to the next, the arch is `depth` thick across it."""
    across = [-along[2], 0.0, along[0]]
    half = span / 2.0

    def shape(s, t):
        angle = math.pi * (1.0 - s)
        a = half * math.cos(angle)
        y = y_spring + half * math.sin(angle)
        d = (t - 0.5) * depth
        return [centre[0] + a * along[0] + d * across[0], y, centre[2] + a * along[2] + d * across[2]]

    geometry.grid(None, None, None, segments, max(2, segments // 6), shape=shape)


def curtain(geometry, start, along, width, y_top, drop, folds, cells_u, cells_v):
    def shape(s, t):
        wave = 0.12 * math.sin(2.0 * math.pi * folds * s)
        across = [-along[2], 0.0, along[0]]
        return [start[0] + s * width * along[0] + wave * across[0],
                y_top - t * drop,
                start[2] + s * width * along[2] + wave * across[2]]

    geometry.grid(None, None, None, cells_u, cells_v, shape=shape)


def box_sides(geometry, half, y0, height, cells_per_metre, inward):
    """Four vertical walls of a square of side 2 half, facing in (or out)."""
    corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
    cells_u = max(1, round(2 * half * cells_per_metre))
    cells_v = max(1, round(height * cells_per_metre))
    for k in range(4):
        (x0, z0), (x1, z1) = corners[k], corners[(k + 1) % 4]
        if not inward:
            (x0, z0), (x1, z1) = (x1, z1), (x0, z0)
        geometry.grid([x0, y0, z0], [x1 - x0, 0, z1 - z0], [0, height, 0], cells_u, cells_v)


def ring_slab(geometry, y, inner, outer, cells_per_metre, up):
    """The square ring between two squares at height y, facing up or down, as four strips."""
    strips = [(-outer, -outer, 2 * outer, outer - inner), (-outer, inner, 2 * outer, outer - inner),
              (-outer, -inner, outer - inner, 2 * inner), (inner, -inner, outer - inner, 2 * inner)]
    for x, z, width, depth in strips:
        cells_x = max(1, round(width * cells_per_metre))
        cells_z = max(1, round(depth * cells_per_metre))
        if up:  # +z then +x: (0, 0, 1) x (1, 0, 0) = +Y
            geometry.grid([x, y, z], [0, 0, depth], [width, 0, 0], cells_z, cells_x)
        else:
            geometry.grid([x, y, z], [width, 0, 0], [0, 0, depth], cells_x, cells_z)


def build(detail):
    stone, plaster, floor, cloth, wood = (Geometry() for _ in range(5))
    segments, rings = 32 * detail, 24 * detail
    bays = round(2 * COURT / BAY)
    for storey in range(2):
        y0 = storey * STOREY
        column_height = STOREY - 1.6
        for side in range(4):
            for b in range(bays):
                # Columns along the courtyard's edge, counter-clockwise.
                t = -COURT + b * BAY
                x, z = [(t, -COURT), (COURT, t), (-t, COURT), (-COURT, -t)][side]
                along = [(1, 0, 0), (0, 0, 1), (-1, 0, 0), (0, 0, -1)][side]
                column(stone, x, z, y0, column_height, 0.3, segments, rings)
                centre = [x + along[0] * BAY / 2, 0, z + along[2] * BAY / 2]
                arch(stone, centre, along, y0 + column_height, BAY, 0.6, 8 * detail * 3)
                if storey == 1 and b % 2 == 0:
                    start = [x + along[0] * 0.35, 0, z + along[2] * 0.35]
                    curtain(cloth, start, along, BAY - 0.7, y0 + column_height, column_height - 0.2,
                            4, 40 * detail, 30 * detail)
    dense = 2.0 * detail  # cells per metre on walls and slabs
    box_sides(plaster, OUTER, 0.0, 2 * STOREY, dense, inward=True)
    box_sides(plaster, COURT, STOREY - 1.0, 1.0, dense, inward=True)  # the gallery's fascia
    box_sides(plaster, COURT, 2 * STOREY - 1.0, 1.0, dense, inward=True)
    ring_slab(wood, STOREY - 1.0, COURT, OUTER, dense, up=False)  # gallery ceiling, ground floor
    ring_slab(wood, STOREY, COURT, OUTER, dense, up=True)  # gallery floor
    ring_slab(wood, 2 * STOREY - 1.0, COURT, OUTER, dense, up=False)  # the roof, from below
    tiles = round(2 * OUTER * 6 * detail)
    floor.grid([-OUTER, 0.0, OUTER], [2 * OUTER, 0, 0], [0, 0, -2 * OUTER], tiles, tiles,
               uv_scale=2 * OUTER)
    return stone, plaster, floor, cloth, wood


def checker_png(size=16):
    light, dark = (205, 190, 160), (120, 95, 80)
    return gw.png_bytes([[light if (x // (size // 2) + y // (size // 2)) % 2 == 0 else dark
                          for x in range(size)] for y in range(size)])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("output", type=Path)
    parser.add_argument("--detail", type=int, default=1, help="mesh density (default 1)")
    parser.add_argument("--no-camera", action="store_true", help="write no camera")
    args = parser.parse_args()
    stone, plaster, floor, cloth, wood = build(args.detail)

    document = gw.GltfDocument()
    document.json["extensionsUsed"] = []
    image = document.add_png_image("tiles", checker_png(), args.output.stem + "_tiles.png")
    texture = document.add_texture(image, document.add_sampler(gw.REPEAT, gw.REPEAT))
    materials = {
        "stone": document.add_material("stone", base_color=(0.62, 0.58, 0.52)),
        "plaster": document.add_material("plaster", base_color=(0.78, 0.74, 0.66)),
        "floor": document.add_material("floor tiles", base_color=(1.0, 1.0, 1.0),
                                       base_color_texture={"index": texture}),
        "cloth": document.add_material("curtain", base_color=(0.55, 0.12, 0.10)),
        "wood": document.add_material("wood", base_color=(0.45, 0.30, 0.18)),
    }
    # Blender writes doubleSided: true unless backface culling is ticked; the curtains have it.
    document.json["materials"][materials["cloth"]]["doubleSided"] = True
    primitives = []
    total = 0
    for name, geometry in zip(["stone", "plaster", "floor", "cloth", "wood"],
                              [stone, plaster, floor, cloth, wood]):
        primitives.append(document.add_primitive_data(
            geometry.points, geometry.indices, index_component=gw.UNSIGNED_INT,
            material=materials[name], uv_sets=[geometry.uvs]))
        total += geometry.triangle_count()
    document.json.pop("extensionsUsed")
    mesh = document.add_mesh("atrium", primitives)
    roots = [document.add_node(name="atrium", mesh=mesh)]
    if not args.no_camera:
        eye, target = [-10.0, 1.7, 10.0], [8.0, 4.5, -8.0]
        camera = document.add_perspective_camera("courtyard", yfov=1.0, znear=0.05)
        roots.append(document.add_node(name="courtyard camera", camera=camera, translation=eye,
                                       rotation=gw.look_at_rotation(eye, target)))
    document.set_scene(roots)
    document.write(args.output)
    print("%s: %d triangles" % (args.output, total))


if __name__ == "__main__":
    main()

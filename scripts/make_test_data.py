#!/usr/bin/env python3
"""Writes the glTF fixtures of the loader's unit tests into tests/data/ (bad ones into
tests/data/bad/), and through make_coverage_data.py those of test_gltf_coverage.cpp into
tests/data/coverage/. The values asserted in tests/radiosity/scene/gltf/test_gltf_loader.cpp are chosen here, so
keep the two in step. Run from anywhere: python3 scripts/make_test_data.py
"""

import math
import pathlib
import struct

import make_coverage_data
import make_texture_source_data

from gltf_writer import (CLAMP_TO_EDGE, FLOAT, LINE_LOOP, LINE_STRIP, LINES, MIRRORED_REPEAT,
                         POINTS, REPEAT, TRIANGLE_FAN, TRIANGLE_STRIP, UNSIGNED_BYTE,
                         UNSIGNED_INT, UNSIGNED_SHORT, GltfDocument, png_bytes)

DATA = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data"
BAD = DATA / "bad"

TRIANGLE = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]  # counter-clockwise seen from +Z
QUAD = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
QUAD_INDICES = [0, 1, 2, 0, 2, 3]
QUAD_UV = [(0, 0), (1, 0), (1, 1), (0, 1)]


def one_mesh_document(points, indices=None, mode=None, material=None):
    doc = GltfDocument()
    mesh = doc.add_mesh("Mesh", [doc.add_primitive_data(points, indices, mode=mode,
                                                        material=material)])
    doc.set_scene([doc.add_node(name="MeshNode", mesh=mesh)])
    return doc


def transforms():
    """Root (TRS) > Child (matrix) > Grandchild (TRS), each drawing the same triangle; the file's
    default scene is scene 1, so the node only scene 0 holds must not appear."""
    doc = GltfDocument()
    mesh = doc.add_mesh("Triangle", [doc.add_primitive_data(TRIANGLE)])
    half = math.sqrt(0.5)
    grandchild = doc.add_node(name="Grandchild", mesh=mesh, translation=[1, 0, 0])
    child = doc.add_node(name="Child", mesh=mesh, children=[grandchild],
                         matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1])
    root = doc.add_node(name="Root", mesh=mesh, children=[child], translation=[1, 2, 3],
                        rotation=[0, 0, half, half], scale=[2, 2, 2])
    elsewhere = doc.add_node(name="Elsewhere", mesh=mesh, translation=[100, 0, 0])
    doc.json["scenes"] = [{"name": "NotDefault", "nodes": [elsewhere]},
                          {"name": "Default", "nodes": [root]}]
    doc.json["scene"] = 1
    doc.write(DATA / "transforms.gltf")


def without_scene_list():
    """No `scenes`: every root node is drawn (node 0 with its child node 1, and node 2)."""
    doc = GltfDocument()
    mesh = doc.add_mesh("Triangle", [doc.add_primitive_data(TRIANGLE)])
    doc.add_node(name="Parent", mesh=mesh, children=[1])
    doc.add_node(name="Child", mesh=mesh, translation=[0, 0, 1])
    doc.add_node(name="Loner", mesh=mesh, translation=[0, 0, 2])
    doc.write(DATA / "no_scene_list.gltf")


def mirrored():
    doc = GltfDocument()
    mesh = doc.add_mesh("Triangle", [doc.add_primitive_data(TRIANGLE)])
    mirror_x = doc.add_node(name="MirrorX", mesh=mesh, scale=[-1, 1, 1])
    mirror_z = doc.add_node(name="MirrorZ", mesh=mesh, scale=[1, 1, -1], translation=[0, 0, -2])
    unmirror = doc.add_node(name="MirrorXAgain", mesh=mesh, scale=[-1, 1, 1])
    twice = doc.add_node(name="MirroredTwice", scale=[-1, 1, 1], translation=[0, 0, 4],
                         children=[unmirror])
    doc.set_scene([mirror_x, mirror_z, twice])
    doc.write(DATA / "mirrored.gltf")


def index_kinds():
    """Quads at x = 0, 2, 4, 6 with u8, u16, u32 and no indices, a two-primitive mesh at x = 8
    and a quad at x = 10 read through an interleaved (strided) buffer view."""
    doc = GltfDocument()
    red = doc.add_material("A", base_color=(1, 0, 0))
    blue = doc.add_material("B", base_color=(0, 0, 1))
    meshes = [
        doc.add_mesh("U8", [doc.add_primitive_data(QUAD, QUAD_INDICES, UNSIGNED_BYTE)]),
        doc.add_mesh("U16", [doc.add_primitive_data(QUAD, QUAD_INDICES, UNSIGNED_SHORT)]),
        doc.add_mesh("U32", [doc.add_primitive_data(QUAD, QUAD_INDICES, UNSIGNED_INT)]),
        doc.add_mesh("NonIndexed", [doc.add_primitive_data([QUAD[i] for i in QUAD_INDICES])]),
        doc.add_mesh("TwoPrimitives", [doc.add_primitive_data(TRIANGLE, material=red),
                                       doc.add_primitive_data(TRIANGLE, material=blue)]),
    ]
    interleaved = b"".join(struct.pack("<5f", *p, *uv) for p, uv in zip(QUAD, QUAD_UV))
    view = doc.add_view(interleaved, stride=20)
    position = doc.add("accessors", {"bufferView": view, "componentType": FLOAT, "count": 4,
                                         "type": "VEC3"})
    uv = doc.add("accessors", {"bufferView": view, "byteOffset": 12, "componentType": FLOAT,
                                   "count": 4, "type": "VEC2"})
    primitive = {"attributes": {"POSITION": position, "TEXCOORD_0": uv},
                 "indices": doc.add_indices(QUAD_INDICES)}
    meshes.append(doc.add_mesh("Interleaved", [primitive]))
    doc.set_scene([doc.add_node(name=doc.json["meshes"][m]["name"], mesh=m,
                                translation=[2 * k, 0, 0]) for k, m in enumerate(meshes)])
    doc.write(DATA / "index_kinds.gltf")


def strips_and_fans():
    """A non-indexed strip of 3 triangles and an indexed fan of 3 triangles at x = 5, all facing
    +Z when the strip's alternating winding is undone."""
    doc = GltfDocument()
    strip = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 2, 0)]
    fan = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (-1, 1, 0)]
    strip_mesh = doc.add_mesh("Strip", [doc.add_primitive_data(strip, mode=TRIANGLE_STRIP)])
    fan_mesh = doc.add_mesh("Fan", [doc.add_primitive_data(fan, range(5), mode=TRIANGLE_FAN)])
    doc.set_scene([doc.add_node(mesh=strip_mesh),
                   doc.add_node(mesh=fan_mesh, translation=[5, 0, 0])])
    doc.write(DATA / "strips_fans.gltf")


def points_and_lines():
    doc = GltfDocument()
    surface = doc.add_mesh("Surface", [doc.add_primitive_data(TRIANGLE)])
    wires = doc.add_mesh("Wires", [doc.add_primitive_data(QUAD, mode=mode)
                                   for mode in (POINTS, LINES, LINE_LOOP, LINE_STRIP)])
    doc.set_scene([doc.add_node(mesh=surface), doc.add_node(mesh=wires)])
    doc.write(DATA / "points_lines.gltf")


def materials():
    doc = GltfDocument()
    red = doc.add_material("Red", base_color=(0.8, 0.1, 0.2))
    lamp = doc.add_material("Lamp", emissive=(1, 0.5, 0.25), emissive_strength=4)
    glow = doc.add_material("Glow", emissive=(0.5, 0.5, 0.5))
    quads = [doc.add_primitive_data(QUAD, QUAD_INDICES, material=m) for m in (red, lamp, glow)]
    quads.append(doc.add_primitive_data(QUAD, QUAD_INDICES))  # glTF's default material
    doc.set_scene([doc.add_node(mesh=doc.add_mesh("Quads", quads))])
    doc.write(DATA / "materials.gltf")


# 2x2 texels: red, green on the top row (v = 0), blue and sRGB grey 128 below.
CHECKER = [[(255, 0, 0), (0, 255, 0)], [(0, 0, 255), (128, 128, 128)]]


def textured():
    """One image behind three samplers (repeat, clamp, mirrored). "Repeat" and "RepeatToo" share
    texture 0 and "EmissiveTex" uses it too (through TEXCOORD_1), so the scene stores 3 textures."""
    doc = GltfDocument()
    image = doc.add_png_image("checker", png_bytes(CHECKER), "checker_2x2.png")
    repeat = doc.add_texture(image, doc.add_sampler(REPEAT, REPEAT))
    clamp = doc.add_texture(image, doc.add_sampler(CLAMP_TO_EDGE, CLAMP_TO_EDGE))
    mirror = doc.add_texture(image, doc.add_sampler(MIRRORED_REPEAT, MIRRORED_REPEAT))
    names_and_materials = [
        doc.add_material("Repeat", base_color_texture={"index": repeat}),
        doc.add_material("RepeatToo", base_color=(0.5, 0.5, 0.5),
                         base_color_texture={"index": repeat}),
        doc.add_material("Clamp", base_color_texture={"index": clamp}),
        doc.add_material("Mirror", base_color_texture={"index": mirror}),
        doc.add_material("EmissiveTex", emissive=(1, 1, 1),
                         emissive_texture={"index": repeat, "texCoord": 1}),
        doc.add_material("Plain", base_color=(0.25, 0.25, 0.25)),
    ]
    second_uv = [(u / 2, v / 2) for u, v in QUAD_UV]
    quads = [doc.add_primitive_data(QUAD, QUAD_INDICES, material=m, uv_sets=(QUAD_UV, second_uv))
             for m in names_and_materials]
    doc.set_scene([doc.add_node(mesh=doc.add_mesh("Quads", quads))])
    doc.write(DATA / "textured.gltf")
    doc.write(DATA / "textured.glb", "glb")


def small_room():
    """Written three ways (external buffer, data URI, GLB) that must load identically. Holds two
    perspective cameras (one under a translated parent) and one orthographic camera."""
    doc = GltfDocument()
    floor_material = doc.add_material("Floor", base_color=(0.7, 0.7, 0.7))
    light_material = doc.add_material("Light", emissive=(1, 1, 1), emissive_strength=10)
    floor = [(-1, 0, 1), (1, 0, 1), (1, 0, -1), (-1, 0, -1)]  # faces +Y
    light = [(-0.2, 2, -0.2), (0.2, 2, -0.2), (0.2, 2, 0.2), (-0.2, 2, 0.2)]  # faces -Y
    mesh = doc.add_mesh("Room", [
        doc.add_primitive_data(floor, QUAD_INDICES, material=floor_material),
        doc.add_primitive_data(light, QUAD_INDICES, material=light_material)])
    main = doc.add_perspective_camera("Main", yfov=0.7, znear=0.1, zfar=100, aspect=1.5)
    side = doc.add_perspective_camera("Side", yfov=0.9, znear=0.05)
    top = doc.add("cameras", {"name": "Top", "type": "orthographic",
                                  "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1,
                                                   "zfar": 10}})
    turn = math.radians(30) / 2
    side_node = doc.add_node(name="SideCamera", camera=side, translation=[0, 1, 0])
    doc.set_scene([
        doc.add_node(name="Room", mesh=mesh),
        doc.add_node(name="MainCamera", camera=main, translation=[0, 1, 5],
                     rotation=[0, math.sin(turn), 0, math.cos(turn)]),
        doc.add_node(name="Rig", translation=[2, 0, 0], children=[side_node]),
        doc.add_node(name="TopCamera", camera=top, translation=[0, 5, 0]),
    ])
    doc.write(DATA / "small_room.gltf")
    doc.write(DATA / "small_room_embedded.gltf", "embedded")
    doc.write(DATA / "small_room.glb", "glb")


def no_emitter():
    """Valid but dark: the only emissive material is used by no triangle."""
    doc = GltfDocument()
    grey = doc.add_material("Grey", base_color=(0.5, 0.5, 0.5))
    doc.add_material("UnusedLamp", emissive=(1, 1, 1))
    doc.set_scene([doc.add_node(mesh=doc.add_mesh("Floor", [
        doc.add_primitive_data(QUAD, QUAD_INDICES, material=grey)]))])
    doc.write(DATA / "no_emitter.gltf")
    # JSON under a .glb name: the loader must go by the content, not the extension.
    doc.write(DATA / "json_named.glb")


def mixed_degenerate():
    """Three usable triangles and three degenerate ones: a repeated index, three collinear
    corners, and one whose 1e-6 edges are some 17 float steps at its corners (the loader drops
    triangles under 64)."""
    points = QUAD + [(2, 0, 0), (2, 0.5, 0), (0.5, 0.5, 0), (0.5 + 1e-6, 0.5, 0),
                     (0.5, 0.5 + 1e-6, 0)]
    indices = [0, 1, 2, 0, 2, 3, 0, 0, 1, 0, 1, 4, 1, 5, 2, 6, 7, 8]
    one_mesh_document(points, indices).write(DATA / "mixed_degenerate.gltf")


def bad_fixtures():
    triangle = one_mesh_document(TRIANGLE)
    (BAD / "malformed_json.gltf").write_text('{"asset": {"version": "2.0"}, "meshes": [{"prim\n')

    triangle.write(BAD / "missing_buffer.gltf")
    (BAD / "missing_buffer.bin").unlink()

    triangle.write(BAD / "short_buffer.gltf")
    short = BAD / "short_buffer.bin"
    short.write_bytes(short.read_bytes()[:20])

    def grow_view(document):
        document["bufferViews"][0]["byteLength"] += 64
    triangle.write(BAD / "buffer_view_out_of_range.gltf", edit=grow_view)

    def grow_accessor(document):
        document["accessors"][0]["count"] = 10
    triangle.write(BAD / "accessor_out_of_range.gltf", edit=grow_accessor)

    one_mesh_document(TRIANGLE, [0, 1, 7]).write(BAD / "index_out_of_range.gltf")
    one_mesh_document([(0, 0, 0), (1, float("nan"), 0), (0, 1, 0)]).write(
        BAD / "nan_position.gltf")
    one_mesh_document([(0, 0, 0), (1, 0, 0), (0, float("inf"), 0)]).write(
        BAD / "inf_position.gltf")
    one_mesh_document(QUAD + [(2, 0, 0)], [0, 0, 1, 0, 1, 4, 2, 2, 2]).write(
        BAD / "degenerate_triangles.gltf")

    doc = GltfDocument()
    wires = doc.add_mesh("Wires", [doc.add_primitive_data(QUAD, mode=LINES),
                                   doc.add_primitive_data(QUAD, mode=POINTS)])
    doc.set_scene([doc.add_node(mesh=wires)])
    doc.write(BAD / "no_triangles.gltf")

    for name, image_bytes in (("missing_image", None), ("corrupt_image", b"not a PNG at all")):
        doc = GltfDocument()
        image = doc.add_png_image(name, png_bytes(CHECKER), name + ".png")
        material = doc.add_material("Textured", base_color_texture={
            "index": doc.add_texture(image)})
        doc.set_scene([doc.add_node(mesh=doc.add_mesh("Quad", [doc.add_primitive_data(
            QUAD, QUAD_INDICES, material=material, uv_sets=(QUAD_UV,))]))])
        doc.write(BAD / (name + ".gltf"))
        if image_bytes is None:
            (BAD / (name + ".png")).unlink()
        else:
            (BAD / (name + ".png")).write_bytes(image_bytes)
        if name == "missing_image":
            def grow_image_view(document):
                document["bufferViews"][-1]["byteLength"] += 1000
            doc.write(BAD / "image_view_out_of_range.glb", "glb", edit=grow_image_view)

    triangle.write(BAD / "truncated.glb", "glb")
    truncated = BAD / "truncated.glb"
    truncated.write_bytes(truncated.read_bytes()[:40])

    # Draco on the primitive, whose uncompressed accessors stay as a fallback, so that tinygltf
    # loads the file and the loader's own check refuses it.
    def require_draco(document):
        document["extensionsUsed"] = document["extensionsRequired"] = [
            "KHR_draco_mesh_compression"]
        document["meshes"][0]["primitives"][0]["extensions"] = {"KHR_draco_mesh_compression": {
            "bufferView": 0, "attributes": {"POSITION": 0}}}
    triangle.write(BAD / "unsupported_extension.gltf", edit=require_draco)


def blend_vertex_alpha():
    # alphaMode BLEND multiplies its coverage by COLOR_0's alpha, written as Blender writes vertex
    # colours (RGBA, unsigned short, normalized). "Veil" (alpha 0.5) over z = 1 with vertex alpha
    # 0 at x = 0 and 1 at x = 1, and again over z = 2 without COLOR_0; "Wall" (opaque) at z = 0
    # with vertex alpha 0.5, which an opaque material ignores.
    doc = GltfDocument()
    veil = doc.add_material("Veil", base_color=(1.0, 1.0, 1.0))
    doc.json["materials"][veil]["pbrMetallicRoughness"]["baseColorFactor"][3] = 0.5
    doc.json["materials"][veil]["alphaMode"] = "BLEND"
    wall = doc.add_material("Wall", base_color=(1.0, 1.0, 1.0))

    def quad(z, material, alphas):
        primitive = doc.add_primitive_data([(x, y, z) for x, y, _ in QUAD], QUAD_INDICES,
                                           material=material)
        if alphas is not None:
            colours = [c for a in alphas for c in (65535, 65535, 65535, round(65535 * a))]
            primitive["attributes"]["COLOR_0"] = doc.add_accessor(colours, UNSIGNED_SHORT, "VEC4",
                                                                  normalized=True)
        return primitive

    mesh = doc.add_mesh("Layers", [quad(0.0, wall, [0.5] * 4), quad(1.0, veil, [0, 1, 1, 0]),
                                   quad(2.0, veil, None)])
    doc.set_scene([doc.add_node(name="Layers", mesh=mesh)])
    doc.write(DATA / "glass" / "blend_vertex_alpha.gltf", "embedded")


def main():
    BAD.mkdir(parents=True, exist_ok=True)
    transforms()
    without_scene_list()
    mirrored()
    index_kinds()
    strips_and_fans()
    points_and_lines()
    materials()
    textured()
    small_room()
    no_emitter()
    mixed_degenerate()
    blend_vertex_alpha()
    bad_fixtures()
    make_coverage_data.main()
    make_texture_source_data.main()


if __name__ == "__main__":
    main()

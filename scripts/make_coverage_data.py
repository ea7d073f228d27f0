#!/usr/bin/env python3
"""Writes the fixtures of tests/radiosity/scene/gltf/test_gltf_coverage.cpp into tests/data/coverage/: one small
file per glTF feature that real exporters write (sparse and quantized accessors, interleaved
buffers, vertex colours, several UV sets, texture transforms, wrap modes, morph targets, skins,
several scenes, an orthographic camera, extensions, alphaMode MASK). The values the tests assert
are chosen here, so keep the two in step. Called by make_test_data.py.
"""

import math
import pathlib
import struct

from gltf_writer import (BYTE, CLAMP_TO_EDGE, FLOAT, MIRRORED_REPEAT, REPEAT, SHORT,
                         UNSIGNED_BYTE, UNSIGNED_INT, UNSIGNED_SHORT, GltfDocument, png_bytes)

COVERAGE = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "coverage"

TRIANGLE = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]  # counter-clockwise seen from +Z
QUAD = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
QUAD_INDICES = [0, 1, 2, 0, 2, 3]
QUAD_UV = [(0, 0), (1, 0), (1, 1), (0, 1)]


def packed(code, values):
    return struct.pack("<%d%s" % (len(values), code), *values)


def scene_of_meshes(doc, meshes, spacing=(0, 0, 0)):
    doc.set_scene([doc.add_node(mesh=m, translation=[k * d for d in spacing])
                   for k, m in enumerate(meshes)])


def sparse():
    """Mesh 0: a quad whose vertex 2 a sparse substitution moves to (2, 2, 0) (u8 indices).
    Mesh 1, at z = 5: a triangle from an accessor without bufferView (all zeros) whose vertices
    1 and 2 sparse substitutions set to (1, 0, 0) and (0, 1, 0) (u32 indices)."""
    doc = GltfDocument()
    base = doc.add_positions(QUAD)
    doc.json["accessors"][base]["sparse"] = {
        "count": 1,
        "indices": {"bufferView": doc.add_view(packed("B", [2])), "componentType": UNSIGNED_BYTE},
        "values": {"bufferView": doc.add_view(packed("f", [2, 2, 0]))}}
    doc.json["accessors"][base]["max"] = [2, 2, 0]
    zeros = doc.add("accessors", {
        "componentType": FLOAT, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0],
        "sparse": {"count": 2,
                   "indices": {"bufferView": doc.add_view(packed("I", [1, 2])),
                               "componentType": UNSIGNED_INT},
                   "values": {"bufferView": doc.add_view(packed("f", [1, 0, 0, 0, 1, 0]))}}})
    quad = doc.add_mesh("SparseQuad", [{"attributes": {"POSITION": base},
                                        "indices": doc.add_indices(QUAD_INDICES)}])
    triangle = doc.add_mesh("SparseZeros", [{"attributes": {"POSITION": zeros}}])
    scene_of_meshes(doc, [quad, triangle], (0, 0, 5))
    doc.write(COVERAGE / "sparse.gltf")


def interleaved():
    """One buffer view, stride 20: float position, normalized u8 RGBA colour, normalized u16 uv.
    The base colour texture is plain white, so only the colours and UVs matter."""
    doc = GltfDocument()
    colours = [(255, 0, 0, 255), (0, 255, 0, 255), (0, 0, 255, 255), (255, 255, 255, 255)]
    uvs = [(0, 0), (65535, 0), (65535, 65535), (0, 32768)]
    data = b"".join(struct.pack("<3f4B2H", *p, *c, *uv) for p, c, uv in zip(QUAD, colours, uvs))
    view = doc.add_view(data, stride=20)
    position = doc.add("accessors", {"bufferView": view, "componentType": FLOAT, "count": 4,
                                     "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]})
    colour = doc.add("accessors", {"bufferView": view, "byteOffset": 12, "count": 4,
                                   "componentType": UNSIGNED_BYTE, "normalized": True,
                                   "type": "VEC4"})
    uv = doc.add("accessors", {"bufferView": view, "byteOffset": 16, "count": 4,
                               "componentType": UNSIGNED_SHORT, "normalized": True,
                               "type": "VEC2"})
    white = doc.add_png_image("white", png_bytes([[(255, 255, 255)]]), "white_1x1.png")
    material = doc.add_material("White", base_color_texture={"index": doc.add_texture(white)})
    mesh = doc.add_mesh("Interleaved", [{
        "attributes": {"POSITION": position, "COLOR_0": colour, "TEXCOORD_0": uv},
        "indices": doc.add_indices(QUAD_INDICES), "material": material}])
    scene_of_meshes(doc, [mesh])
    doc.write(COVERAGE / "interleaved.gltf", "embedded")


def quantized():
    """KHR_mesh_quantization, required. Mesh 0: signed short positions (0 or 1024) with a node
    scale of 1/1024, normalized signed byte normals and normalized u16 texture coordinates.
    Mesh 1, at x = 3: normalized signed byte positions (0, 127 or -127: 0, 1 or -1) padded to a
    stride of 4, and non-normalized u8 texture coordinates."""
    doc = GltfDocument()
    doc.json["extensionsUsed"] = doc.json["extensionsRequired"] = ["KHR_mesh_quantization"]
    grid = doc.add_png_image("grid", png_bytes([[(255, 255, 255), (0, 0, 0)]]), "grid_2x1.png")
    material = doc.add_material("Grid", base_color_texture={"index": doc.add_texture(grid)})
    shorts = [c * 1024 for p in QUAD for c in p]
    position = doc.add_accessor(shorts + [0] * 0, SHORT, "VEC3")
    doc.json["accessors"][position].update({"min": [0, 0, 0], "max": [1024, 1024, 0]})
    # VEC3 of bytes: each vertex is padded to 4 bytes, as glTF requires for vertex attributes.
    normal_view = doc.add_view(b"".join(struct.pack("<3bx", 0, 0, 127) for _ in QUAD), stride=4)
    normal = doc.add("accessors", {"bufferView": normal_view, "componentType": BYTE,
                                   "normalized": True, "count": 4, "type": "VEC3"})
    uv = doc.add_accessor([c * 65535 for t in QUAD_UV for c in t], UNSIGNED_SHORT, "VEC2",
                          normalized=True)
    shorts_mesh = doc.add_mesh("ShortPositions", [{
        "attributes": {"POSITION": position, "NORMAL": normal, "TEXCOORD_0": uv},
        "indices": doc.add_indices(QUAD_INDICES), "material": material}])
    byte_points = [(0, 0, 0), (127, 0, 0), (0, 127, 0), (0, 0, -127)]
    byte_view = doc.add_view(b"".join(struct.pack("<3bx", *p) for p in byte_points), stride=4)
    byte_position = doc.add("accessors", {"bufferView": byte_view, "componentType": BYTE,
                                          "normalized": True, "count": 4, "type": "VEC3",
                                          "min": [0, 0, -127], "max": [127, 127, 0]})
    byte_uv = doc.add_accessor([0, 0, 1, 0, 0, 1, 2, 2], UNSIGNED_BYTE, "VEC2")
    bytes_mesh = doc.add_mesh("BytePositions", [{
        "attributes": {"POSITION": byte_position, "TEXCOORD_0": byte_uv},
        "indices": doc.add_indices([0, 1, 2, 0, 3, 1]), "material": material}])
    doc.set_scene([doc.add_node(mesh=shorts_mesh, scale=[1 / 1024] * 3),
                   doc.add_node(mesh=bytes_mesh, translation=[3, 0, 0])])
    doc.write(COVERAGE / "quantized.gltf")


def vertex_colours():
    """Base colour (0.9, 0.6, 0.3) times COLOR_0. Primitive 0: normalized u8 RGBA red, green,
    blue at the corners (mean 1/3 each). Primitive 1: float RGB (1, 0.5, 0.25) everywhere.
    Primitive 2: no COLOR_0 (white). Primitive 3: normalized u16 RGB 0.5 grey under an unlit
    material, where COLOR_0 is baked light and is ignored."""
    doc = GltfDocument()
    base = doc.add_material("Tinted", base_color=(0.9, 0.6, 0.3))
    unlit = doc.add_material("Unlit", base_color=(0.9, 0.6, 0.3))
    doc.json["materials"][unlit]["extensions"] = {"KHR_materials_unlit": {}}
    doc.json["extensionsUsed"] = ["KHR_materials_unlit"]
    primitives = []
    for colour, component, kind, normalized, material in (
            ([255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255], UNSIGNED_BYTE, "VEC4", True, base),
            ([1, 0.5, 0.25] * 3, FLOAT, "VEC3", False, base),
            (None, None, None, None, base),
            ([32768] * 9, UNSIGNED_SHORT, "VEC3", True, unlit)):
        primitive = doc.add_primitive_data(TRIANGLE, material=material)
        if colour is not None:
            primitive["attributes"]["COLOR_0"] = doc.add_accessor(colour, component, kind,
                                                                  normalized)
        primitives.append(primitive)
    mesh = doc.add_mesh("Coloured", primitives)
    doc.set_scene([doc.add_node(mesh=mesh)])
    doc.write(COVERAGE / "vertex_colours.gltf")


def two_uv_sets():
    """The base colour texture reads TEXCOORD_1 (texCoord 1); TEXCOORD_0 is all zeros."""
    doc = GltfDocument()
    image = doc.add_png_image("checker", png_bytes([[(255, 0, 0), (0, 255, 0)]]), "rg_2x1.png")
    material = doc.add_material("SecondSet", base_color_texture={
        "index": doc.add_texture(image), "texCoord": 1})
    second = [(0.5 * u + 0.25, 0.5 * v) for u, v in QUAD_UV]
    primitive = doc.add_primitive_data(QUAD, QUAD_INDICES, material=material,
                                       uv_sets=([(0, 0)] * 4, second))
    scene_of_meshes(doc, [doc.add_mesh("Quad", [primitive])])
    doc.write(COVERAGE / "two_uv_sets.gltf", "embedded")


def texture_transform():
    """KHR_texture_transform on the base colour texture: offset (0.5, 0.25), rotation pi/2,
    scale (2, 3), and texCoord 1 overriding the texture's texCoord 0. TEXCOORD_1 = QUAD_UV and
    TEXCOORD_0 is all zeros. The emissive texture has no transform and reads TEXCOORD_0."""
    doc = GltfDocument()
    doc.json["extensionsUsed"] = ["KHR_texture_transform"]
    image = doc.add_png_image("grey", png_bytes([[(128, 128, 128)]]), "grey_1x1.png")
    texture = doc.add_texture(image)
    material = doc.add_material("Transformed", emissive=(1, 1, 1), base_color_texture={
        "index": texture, "texCoord": 0,
        "extensions": {"KHR_texture_transform": {
            "offset": [0.5, 0.25], "rotation": math.pi / 2, "scale": [2, 3], "texCoord": 1}}},
        emissive_texture={"index": texture})
    primitive = doc.add_primitive_data(QUAD, QUAD_INDICES, material=material,
                                       uv_sets=([(0, 0)] * 4, QUAD_UV))
    scene_of_meshes(doc, [doc.add_mesh("Quad", [primitive])])
    doc.write(COVERAGE / "texture_transform.gltf", "embedded")


def wrap_modes():
    """A 2x1 texture, black then white, under REPEAT, CLAMP_TO_EDGE and MIRRORED_REPEAT, on
    quads at x = 0, 2, 4 whose u runs over [1, 1.5], beyond the image. Exact means over u in
    [1, 1.5] of the bilinear profile: repeat 0.25, clamp 1, mirrored 0.875."""
    doc = GltfDocument()
    image = doc.add_png_image("black_white", png_bytes([[(0, 0, 0), (255, 255, 255)]]),
                              "black_white_2x1.png")
    meshes = []
    for name, mode in (("Repeat", REPEAT), ("Clamp", CLAMP_TO_EDGE), ("Mirror", MIRRORED_REPEAT)):
        texture = doc.add_texture(image, doc.add_sampler(mode, mode))
        material = doc.add_material(name, base_color_texture={"index": texture})
        uv = [(1 + 0.5 * u, v) for u, v in QUAD_UV]
        meshes.append(doc.add_mesh(name, [doc.add_primitive_data(
            QUAD, QUAD_INDICES, material=material, uv_sets=(uv,))]))
    scene_of_meshes(doc, meshes, (2, 0, 0))
    doc.write(COVERAGE / "wrap_modes.gltf", "embedded")


def morph_target():
    """A triangle with one POSITION target moving vertex 2 by (0, 0, 2) and the mesh's default
    weight 0.5 (vertex 2 at (0, 1, 1)); a second node at x = 5 sets its own weight 1
    ((5, 1, 2)). A TEXCOORD_0 target is ignored."""
    doc = GltfDocument()
    primitive = doc.add_primitive_data(TRIANGLE)
    primitive["targets"] = [{"POSITION": doc.add_positions([(0, 0, 0), (0, 0, 0), (0, 0, 2)]),
                             "TEXCOORD_0": doc.add_texcoords([(1, 1)] * 3)}]
    mesh = doc.add("meshes", {"name": "Morphed", "primitives": [primitive], "weights": [0.5]})
    doc.set_scene([doc.add_node(name="Default", mesh=mesh),
                   doc.add_node(name="Own", mesh=mesh, translation=[5, 0, 0], weights=[1.0])])
    doc.write(COVERAGE / "morph_target.gltf")


def skinned():
    """A skinned triangle (JOINTS_0, WEIGHTS_0, a skin with two joints, one of them turned) on a
    node at z = 3: drawn with that node's transform, the joints ignored."""
    doc = GltfDocument()
    primitive = doc.add_primitive_data(TRIANGLE)
    primitive["attributes"]["JOINTS_0"] = doc.add_accessor([0, 1, 0, 0] * 3, UNSIGNED_BYTE, "VEC4")
    primitive["attributes"]["WEIGHTS_0"] = doc.add_accessor([0.5, 0.5, 0, 0] * 3, FLOAT, "VEC4")
    mesh = doc.add_mesh("Skinned", [primitive])
    identity = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
    bind = doc.add_accessor(identity * 2, FLOAT, "MAT4")
    tip = doc.add_node(name="Tip", translation=[0, 1, 0], rotation=[0, 0, 0.7071068, 0.7071068])
    root_joint = doc.add_node(name="RootJoint", children=[tip])
    doc.add("skins", {"joints": [root_joint, tip], "inverseBindMatrices": bind})
    body = doc.add_node(name="Body", mesh=mesh, skin=0, translation=[0, 0, 3])
    doc.set_scene([root_joint, body])
    doc.write(COVERAGE / "skinned.gltf")


def two_scenes():
    """Scene 0 "Small": one emissive triangle. Scene 1 "Large", the file's `scene`: an emissive
    quad at z = 1."""
    doc = GltfDocument()
    lamp = doc.add_material("Lamp", emissive=(1, 1, 1))
    triangle = doc.add_mesh("Triangle", [doc.add_primitive_data(TRIANGLE, material=lamp)])
    quad = doc.add_mesh("Quad", [doc.add_primitive_data(QUAD, QUAD_INDICES, material=lamp)])
    small = doc.add_node(name="TriangleNode", mesh=triangle)
    large = doc.add_node(name="QuadNode", mesh=quad, translation=[0, 0, 1])
    doc.json["scenes"] = [{"name": "Small", "nodes": [small]}, {"name": "Large", "nodes": [large]}]
    doc.json["scene"] = 1
    doc.write(COVERAGE / "two_scenes.gltf")


def orthographic():
    """An emissive floor x in [-2, 2], z in [-1, 1] facing +Y, seen straight down by "Plan", an
    orthographic camera at (0, 5, 0) with xmag 2 and ymag 1 (its view is exactly the floor),
    and by "Persp", a perspective camera at the same place that sees more than the floor."""
    doc = GltfDocument()
    lamp = doc.add_material("Glow", emissive=(0.5, 0.5, 0.5))
    floor = [(-2, 0, 1), (2, 0, 1), (2, 0, -1), (-2, 0, -1)]
    mesh = doc.add_mesh("Floor", [doc.add_primitive_data(floor, QUAD_INDICES, material=lamp)])
    plan = doc.add("cameras", {"name": "Plan", "type": "orthographic",
                               "orthographic": {"xmag": 2, "ymag": 1, "znear": 0.5,
                                                "zfar": 10}})
    persp = doc.add_perspective_camera("Persp", yfov=1.2, znear=0.1, aspect=2)
    down = [-math.sqrt(0.5), 0, 0, math.sqrt(0.5)]  # local -Z to world -Y, local +Y to -Z
    doc.set_scene([doc.add_node(name="Floor", mesh=mesh),
                   doc.add_node(name="PlanCamera", camera=plan, translation=[0, 5, 0],
                                rotation=down),
                   doc.add_node(name="PerspCamera", camera=persp, translation=[0, 5, 0],
                                rotation=down)])
    doc.write(COVERAGE / "orthographic.gltf")


def lamp_triangle():
    """One emissive triangle on node 0, the body of the extension fixtures."""
    doc = GltfDocument()
    lamp = doc.add_material("Lamp", emissive=(1, 1, 1))
    mesh = doc.add_mesh("Triangle", [doc.add_primitive_data(TRIANGLE, material=lamp)])
    doc.set_scene([doc.add_node(mesh=mesh)])
    return doc


def extensions():
    """Extensions this loader does not support. Required and carried by an object (refused,
    naming the object): EXT_mesh_gpu_instancing on node 0 (.gltf and .glb), MSFT_texture_dds on
    texture 0, and a made-up one on material 0's baseColorTexture, two levels down. Required
    and carried by nothing (loaded, one warning): MSFT_texture_dds with an empty extensionsUsed,
    as an exporter wrote it (.gltf and .glb). Used optionally: two, each warned about once."""
    instanced = lamp_triangle()
    instanced.json["nodes"][0]["extensions"] = {"EXT_mesh_gpu_instancing": {"attributes": {
        "TRANSLATION": instanced.add_positions([(0, 0, 0), (2, 0, 0)])}}}
    instanced.json["extensionsUsed"] = ["EXT_mesh_gpu_instancing"]
    instanced.json["extensionsRequired"] = ["EXT_mesh_gpu_instancing"]
    instanced.write(COVERAGE / "required_unsupported.gltf", "embedded")
    instanced.write(COVERAGE / "required_unsupported.glb", "glb")

    unused = lamp_triangle()
    unused.json["extensionsUsed"] = []
    unused.json["extensionsRequired"] = ["MSFT_texture_dds"]
    unused.write(COVERAGE / "required_unused.gltf", "embedded")
    unused.write(COVERAGE / "required_unused.glb", "glb")

    dds = GltfDocument()
    png = dds.add_png_image("white", png_bytes([[(255, 255, 255)]]), "white_1x1.png")
    dds_image = dds.add("images", {"name": "white_dds", "mimeType": "image/vnd-ms.dds",
                                   "bufferView": dds.add_view(b"DDS " + bytes(124))})
    texture = dds.add("textures", {"source": png,
                                   "extensions": {"MSFT_texture_dds": {"source": dds_image}}})
    material = dds.add_material("Dds", emissive=(1, 1, 1),
                                base_color_texture={"index": texture})
    dds.set_scene([dds.add_node(mesh=dds.add_mesh("Triangle", [dds.add_primitive_data(
        TRIANGLE, material=material, uv_sets=([(0, 0), (1, 0), (0, 1)],))]))])
    dds.json["extensionsUsed"] = dds.json["extensionsRequired"] = ["MSFT_texture_dds"]
    dds.write(COVERAGE / "required_texture_dds.gltf", "embedded")

    nested = GltfDocument()
    white = nested.add_png_image("white", png_bytes([[(255, 255, 255)]]), "white_1x1.png")
    material = nested.add_material("Nested", emissive=(1, 1, 1), base_color_texture={
        "index": nested.add_texture(white),
        "extensions": {"EXT_made_up_texture_info": {"factor": 0.5}}})
    nested.set_scene([nested.add_node(mesh=nested.add_mesh("Triangle", [
        nested.add_primitive_data(TRIANGLE, material=material,
                                  uv_sets=([(0, 0), (1, 0), (0, 1)],))]))])
    nested.json["extensionsUsed"] = ["EXT_made_up_texture_info"]
    nested.json["extensionsRequired"] = ["EXT_made_up_texture_info"]
    nested.write(COVERAGE / "required_nested.gltf", "embedded")

    def use_unknown(document):
        document["extensionsUsed"] = ["EXT_made_up_extension", "KHR_materials_specular"]
        document["materials"][0]["extensions"] = {"KHR_materials_specular": {
            "specularFactor": 0.5}}
    lamp_triangle().write(COVERAGE / "optional_unknown.gltf", "embedded", edit=use_unknown)


def alpha_modes():
    """Six triangles. "Cutout" is MASK (cutoff 0.5) with an RGBA texture whose left texel has
    alpha 0 and right alpha 255, clamped: triangle 0 lies over u in [0, 0.2] (alpha 0, left
    out), triangle 1 over u in [0.8, 1] (alpha 1, kept). "Faint" is MASK with factor alpha 0.3
    (left out), "Solid" MASK with alpha 0.6 (kept), "Glass" BLEND with alpha 0.2 (kept, opaque,
    warned about), "Fade" MASK with cutoff 0.4 and COLOR_0 alpha 0.3 (left out)."""
    doc = GltfDocument()
    image = doc.add_png_image("cutout", png_bytes([[(255, 255, 255, 0), (255, 255, 255, 255)]]),
                              "cutout_2x1.png")
    texture = doc.add_texture(image, doc.add_sampler(CLAMP_TO_EDGE, CLAMP_TO_EDGE))
    cutout = doc.add_material("Cutout", base_color_texture={"index": texture})
    faint = doc.add_material("Faint", base_color=(1, 1, 1))
    solid = doc.add_material("Solid", base_color=(1, 1, 1))
    glass = doc.add_material("Glass", base_color=(1, 1, 1))
    fade = doc.add_material("Fade", base_color=(1, 1, 1))
    for material, mode, alpha, cutoff in ((cutout, "MASK", 1, 0.5), (faint, "MASK", 0.3, None),
                                          (solid, "MASK", 0.6, None), (glass, "BLEND", 0.2, None),
                                          (fade, "MASK", 1, 0.4)):
        entry = doc.json["materials"][material]
        entry["alphaMode"] = mode
        entry.setdefault("pbrMetallicRoughness", {})["baseColorFactor"] = [1, 1, 1, alpha]
        if cutoff is not None:
            entry["alphaCutoff"] = cutoff
    primitives = [
        doc.add_primitive_data(TRIANGLE, material=cutout, uv_sets=([(0, 0), (0.2, 0), (0, 1)],)),
        doc.add_primitive_data(TRIANGLE, material=cutout,
                               uv_sets=([(0.8, 0), (1, 0), (0.8, 1)],)),
        doc.add_primitive_data(TRIANGLE, material=faint),
        doc.add_primitive_data(TRIANGLE, material=solid),
        doc.add_primitive_data(TRIANGLE, material=glass),
        doc.add_primitive_data(TRIANGLE, material=fade)]
    primitives[5]["attributes"]["COLOR_0"] = doc.add_accessor([1, 1, 1, 0.3] * 3, FLOAT, "VEC4")
    doc.set_scene([doc.add_node(mesh=doc.add_mesh("Triangle%d" % k, [p]), translation=[2 * k, 0, 0])
                   for k, p in enumerate(primitives)])
    doc.write(COVERAGE / "alpha_modes.gltf", "embedded")


def main():
    COVERAGE.mkdir(parents=True, exist_ok=True)
    sparse()
    interleaved()
    quantized()
    vertex_colours()
    two_uv_sets()
    texture_transform()
    wrap_modes()
    morph_target()
    skinned()
    two_scenes()
    orthographic()
    extensions()
    alpha_modes()


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes the fixtures of tests/radiosity/scene/gltf/test_gltf_texture_sources.cpp into
tests/data/texture_sources/: textures as exporters write them when they add a format this loader
does not read (DDS, WebP) beside the PNG or JPEG `source` that glTF makes the fallback, images no
material of the scene uses, a texture with no fallback, and an image shared by textures. The
values the tests assert are chosen here, so keep the two in step. Called by make_test_data.py.
"""

import pathlib

from gltf_writer import CLAMP_TO_EDGE, REPEAT, GltfDocument, png_bytes

SOURCES = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "texture_sources"

QUAD = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
QUAD_INDICES = [0, 1, 2, 0, 2, 3]
QUAD_UV = [(0, 0), (1, 0), (1, 1), (0, 1)]

# What a DDS file starts with (its magic and a 124-byte header); stb_image decodes none of it.
DDS = b"DDS " + bytes([124]) + bytes(123)
WEBP = b"RIFF" + bytes([4, 0, 0, 0]) + b"WEBP"
DAMAGED_PNG = b"\x89PNG\r\n\x1a\n" + b"not a PNG past its signature"


def uniform_png(colour, size=2):
    return png_bytes([[colour] * size] * size)


def textured_quads(doc, materials):
    """One quad per material, side by side along x, each with TEXCOORD_0 over [0, 1]^2."""
    meshes = [doc.add_mesh("Quad%d" % k, [doc.add_primitive_data(
        QUAD, QUAD_INDICES, material=m, uv_sets=(QUAD_UV,))]) for k, m in enumerate(materials)]
    doc.set_scene([doc.add_node(mesh=mesh, translation=[2 * k, 0, 0])
                   for k, mesh in enumerate(meshes)])


def with_extension_image(doc, name, png_colour, extension, other_bytes, other_name, mime,
                         sampler=None):
    """A texture whose `source` is a uniform PNG and whose `extension` names a second image,
    written as `other_name` (a file beside a .gltf, or a buffer view in a .glb)."""
    png = doc.add_png_image(name, uniform_png(png_colour), name + ".png")
    other = doc.add_png_image(name + "_" + mime.split("/")[-1], other_bytes, other_name)
    doc.json["images"][other]["mimeType"] = mime
    texture = {"source": png, "extensions": {extension: {"source": other}}}
    if sampler is not None:
        texture["sampler"] = sampler
    return doc.add("textures", texture)


def dds_fallback():
    """Texture 0: PNG source (255, 128, 0) plus MSFT_texture_dds pointing at marble.dds, which is
    no PNG. Written twice: with marble.dds beside it, and naming missing.dds, which is not there
    (nothing may look for it). Optional (extensionsUsed only), as exporters write it."""
    for file_name, dds_name, write_dds in (("dds_fallback.gltf", "marble.dds", True),
                                          ("dds_missing.gltf", "missing.dds", False)):
        doc = GltfDocument()
        texture = with_extension_image(doc, "marble", (255, 128, 0), "MSFT_texture_dds", DDS,
                                       dds_name, "image/vnd-ms.dds")
        material = doc.add_material("Marble", base_color_texture={"index": texture})
        textured_quads(doc, [material])
        doc.json["extensionsUsed"] = ["MSFT_texture_dds"]
        doc.write(SOURCES / file_name)
        if not write_dds:
            (SOURCES / dds_name).unlink()


def webp_fallback():
    """The same with EXT_texture_webp in a .glb: the PNG source (0, 255, 128) is read, the WebP
    image in its buffer view is not."""
    doc = GltfDocument()
    texture = with_extension_image(doc, "leaf", (0, 255, 128), "EXT_texture_webp", WEBP,
                                   "leaf.webp", "image/webp")
    material = doc.add_material("Leaf", base_color_texture={"index": texture})
    textured_quads(doc, [material])
    doc.json["extensionsUsed"] = ["EXT_texture_webp"]
    doc.write(SOURCES / "webp_fallback.glb", "glb")


def unused_damaged():
    """Image 0 (used, uniform (0, 0, 255)) and three damaged PNGs no material of scene 0 uses:
    image 1, which no texture names; image 2 behind texture 1 of material "Unused", which no
    primitive has; image 3 behind material "OtherScene", drawn only by scene 1."""
    doc = GltfDocument()
    good = doc.add_png_image("good", uniform_png((0, 0, 255)), "good.png")
    doc.add_png_image("orphan", DAMAGED_PNG, "orphan.png")
    unused_image = doc.add_png_image("unused", DAMAGED_PNG, "unused.png")
    other_image = doc.add_png_image("other", DAMAGED_PNG, "other.png")
    used = doc.add_material("Used", base_color_texture={"index": doc.add_texture(good)})
    doc.add_material("Unused", base_color_texture={"index": doc.add_texture(unused_image)})
    other = doc.add_material("OtherScene", base_color_texture={"index": doc.add_texture(other_image)})
    textured_quads(doc, [used])
    other_mesh = doc.add_mesh("Other", [doc.add_primitive_data(QUAD, QUAD_INDICES, material=other,
                                                               uv_sets=(QUAD_UV,))])
    doc.json["scenes"].append({"name": "Other", "nodes": [doc.add_node(mesh=other_mesh)]})
    doc.write(SOURCES / "unused_damaged.gltf")


def no_fallback():
    """Texture 0 has no `source`, only MSFT_texture_dds (image 0, a .dds); materials "Stone"
    (base colour factor (0.5, 0.25, 1)) and "Glow" (emissive factor (1, 0.5, 0), emissive texture 0)
    both use it: one warning, and the factors alone."""
    doc = GltfDocument()
    dds = doc.add_png_image("stone_dds", DDS, "stone.dds")
    doc.json["images"][dds]["mimeType"] = "image/vnd-ms.dds"
    texture = doc.add("textures", {"extensions": {"MSFT_texture_dds": {"source": dds}}})
    stone = doc.add_material("Stone", base_color=(0.5, 0.25, 1),
                             base_color_texture={"index": texture})
    glow = doc.add_material("Glow", emissive=(1, 0.5, 0), emissive_texture={"index": texture})
    textured_quads(doc, [stone, glow])
    doc.json["extensionsUsed"] = ["MSFT_texture_dds"]
    doc.write(SOURCES / "no_fallback.gltf")


def shared_image():
    """Image 0 (uniform (255, 255, 0)) behind three textures: 0 and 2 repeat, 1 clamps. Three
    materials use them: one decode, two scene textures (repeat and clamp)."""
    doc = GltfDocument()
    image = doc.add_png_image("shared", uniform_png((255, 255, 0)), "shared.png")
    repeat = doc.add_sampler(REPEAT, REPEAT)
    clamp = doc.add_sampler(CLAMP_TO_EDGE, CLAMP_TO_EDGE)
    textures = [doc.add_texture(image, repeat), doc.add_texture(image, clamp),
                doc.add_texture(image, repeat)]
    materials = [doc.add_material("Shared%d" % k, base_color_texture={"index": t})
                 for k, t in enumerate(textures)]
    textured_quads(doc, materials)
    doc.write(SOURCES / "shared_image.gltf")


# The breakfast room's shape: 14 materials, 6 images, 3 of them .dds behind MSFT_texture_dds
# beside PNG sources. Texture k's PNG is uniform ROOM_COLOURS[k]; materials 0..2 use textures
# 0..2, material 3 texture 0 again with base colour factor (0.5, 0.5, 0.5); materials 4..13 are
# factor-only, grey (k / 16), and material 13 emits (1, 1, 1), so that the scene bakes.
ROOM_COLOURS = [(255, 128, 0), (64, 255, 192), (192, 64, 128)]


def breakfast_room():
    doc = GltfDocument()
    textures = [with_extension_image(doc, "room%d" % k, colour, "MSFT_texture_dds", DDS,
                                     "room%d.dds" % k, "image/vnd-ms.dds")
                for k, colour in enumerate(ROOM_COLOURS)]
    materials = [doc.add_material("Textured%d" % k, base_color_texture={"index": t})
                 for k, t in enumerate(textures)]
    materials.append(doc.add_material("Tinted", base_color=(0.5, 0.5, 0.5),
                                      base_color_texture={"index": textures[0]}))
    materials += [doc.add_material("Plain%d" % k, base_color=(k / 16, k / 16, k / 16))
                  for k in range(4, 13)]
    materials.append(doc.add_material("Lamp", base_color=(13 / 16, 13 / 16, 13 / 16),
                                      emissive=(1, 1, 1)))
    textured_quads(doc, materials)
    doc.json["extensionsUsed"] = ["MSFT_texture_dds"]
    doc.write(SOURCES / "breakfast_room.gltf")


def main():
    SOURCES.mkdir(parents=True, exist_ok=True)
    dds_fallback()
    webp_fallback()
    unused_damaged()
    no_fallback()
    shared_image()
    breakfast_room()


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Writes the KHR_lights_punctual fixtures of tests/renderer/lights/test_lights.cpp into tests/data/: a floor
lit by a point light (every property left to the extension's defaults, placed through a parent
node), a spot light (only outerConeAngle given) and a directional light (turned to shine down,
with a scale the extension ignores). The values asserted in the test are chosen here, so keep the
two in step. Run from anywhere: python3 scripts/make_light_fixtures.py
"""

import math
import pathlib

from gltf_writer import GltfDocument

DATA = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data"

# A 10 x 10 floor in the XZ plane facing +Y, counter-clockwise seen from above.
FLOOR = [(-5, 0, 5), (5, 0, 5), (5, 0, -5), (-5, 0, -5)]
FLOOR_INDICES = [0, 1, 2, 0, 2, 3]
# Turns the lights' local -Z (where they shine) to -Y: -90 degrees about X, as x, y, z, w.
DOWN = [-math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4)]


def lights():
    doc = GltfDocument()
    grey = doc.add_material("Grey", base_color=(0.5, 0.5, 0.5))
    floor = doc.add_node(name="Floor", mesh=doc.add_mesh("Floor", [
        doc.add_primitive_data(FLOOR, FLOOR_INDICES, material=grey)]))
    bulb = doc.add_node(name="Bulb", translation=[1, 2, 3],
                        extensions={"KHR_lights_punctual": {"light": 0}})
    rig = doc.add_node(name="Rig", translation=[1, 0, 0], children=[bulb])
    spot = doc.add_node(name="Spot", translation=[0, 4, 0], rotation=DOWN,
                        extensions={"KHR_lights_punctual": {"light": 1}})
    sun = doc.add_node(name="Sun", translation=[7, 7, 7], rotation=DOWN, scale=[2, 2, 2],
                       extensions={"KHR_lights_punctual": {"light": 2}})
    doc.set_scene([floor, rig, spot, sun])
    doc.json["extensionsUsed"] = ["KHR_lights_punctual"]
    doc.json["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "point"},
        {"type": "spot", "name": "Stage", "color": [1.0, 0.5, 0.25], "intensity": 20.0,
         "range": 8.0, "spot": {"outerConeAngle": 0.5}},
        {"type": "directional", "name": "Sun", "intensity": 3.0},
    ]}}
    doc.write(DATA / "lights.gltf")


def main():
    lights()


if __name__ == "__main__":
    main()

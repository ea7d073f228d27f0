#version 450 core
// Writes which element each pixel sees (its id + 1, from the triangle's provoking vertex), with
// kBackFace set where it sees the element's back, and 0 (the clear value) where it sees nothing.
// The caller maps a back to the element's back side where its material is double-sided; any
// other back blocks light but receives none, kept apart from "nothing seen" so that what a
// shooter's hemisphere sees of the open sky excludes it.

flat in uint triangle_item;
layout(location = 0) out uint item_out;

const uint kBackFace = 0x80000000u;

void main() {
  item_out = triangle_item | (gl_FrontFacing ? 0u : kBackFace);
}

#version 450 core
// Writes which triangle of the shot's draw list each hemicube pixel sees (its position in the
// list, + 1), with kBackFace set where it sees the triangle's back, and 0 (the clear value) where
// it sees nothing. The caller maps positions to elements, and a back to the element's back side
// where its material is double-sided; any other back blocks light but receives none, kept apart
// from "nothing seen" so that what a shooter's hemisphere sees of the open sky excludes it.

uniform uint first_triangle;  // this draw's start in the shot's list
layout(location = 0) out uint item_out;

const uint kBackFace = 0x80000000u;

void main() {
  item_out = (first_triangle + uint(gl_PrimitiveID) + 1u) | (gl_FrontFacing ? 0u : kBackFace);
}

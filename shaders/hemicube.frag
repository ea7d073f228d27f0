#version 450 core
// Writes which triangle of the shot's draw list each hemicube pixel sees (its position in the
// list, + 1), kBackFace where it sees the back of a surface, and 0 (the clear value) where it
// sees nothing. The caller maps positions to elements.

uniform uint first_triangle;  // this draw's start in the shot's list
layout(location = 0) out uint item_out;

// The back of a surface blocks light but receives none: it is marked apart from "nothing seen"
// (0), so that what a shooter's hemisphere sees of the open sky excludes it.
const uint kBackFace = 0xffffffffu;

void main() {
  item_out = gl_FrontFacing ? first_triangle + uint(gl_PrimitiveID) + 1u : kBackFace;
}

#version 450 core
// Depth and which way the surface faces the view (the sky's opaque maps: light_buffers.h):
// 1 for a front face (counter-clockwise on screen), 2 for a back face, in the items attachment.

layout(location = 0) out uint facing;

void main() {
  facing = gl_FrontFacing ? 1u : 2u;
}

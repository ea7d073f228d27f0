#version 450 core
// Hemicube item buffer: one hemicube face per draw, each into its own rows of one atlas
// (viewport and scissor set by the caller). The one clip plane is the shooter's horizon:
// what lies below it cannot receive the shooter's light.

layout(location = 0) in vec3 position;  // a mesh vertex, relative to the mesh origin
// Element + 1 at the vertex that ends an element's corners (item_buffer.h's ItemVertices): the
// provoking vertex, whose value the whole triangle takes.
layout(location = 1) in uint item;
flat out uint triangle_item;

uniform mat4 view_projection;  // the face's; reversed Z, no far plane
uniform vec4 horizon;          // the shooter's plane: dot(horizon.xyz, p) + horizon.w >= 0 above

out gl_PerVertex {
  vec4 gl_Position;
  float gl_ClipDistance[1];
};

void main() {
  triangle_item = item;
  gl_Position = view_projection * vec4(position, 1.0);
  gl_ClipDistance[0] = dot(horizon.xyz, position) + horizon.w;
}

#version 450 core
// Depth alone (the sky's parallel passes: light_buffers.h): the position, nothing else.

layout(location = 0) in vec3 position;  // a welded mesh vertex, relative to the mesh origin

uniform mat4 view_projection;  // reversed Z

void main() {
  gl_Position = view_projection * vec4(position, 1.0);
}

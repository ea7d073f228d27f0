#version 450 core
// Display pass: welded element vertices with their solved (linear) radiosity as colour.

layout(location = 0) in vec3 position;  // relative to the mesh origin
layout(location = 1) in vec3 color;
layout(location = 2) in float one_sided;  // 1: a one-sided material's, whose back is culled
layout(location = 3) in vec3 transmittance;  // what the surface lets through (0: opaque)
layout(location = 4) in vec3 back_color;     // a two-sided material's back (else the front's)

uniform mat4 view_projection;

out vec3 radiosity;
out vec3 back_radiosity;
flat out float culled_from_behind;
out vec3 view_offset;  // from the eye, for the optional headlight shading
out vec3 passed;       // the transmittance, for the blending of transmissive surfaces

uniform vec3 eye;  // relative to the mesh origin

void main() {
  radiosity = color;
  passed = transmittance;
  back_radiosity = back_color;
  culled_from_behind = one_sided;
  view_offset = position - eye;
  gl_Position = view_projection * vec4(position, 1.0);
}

#version 450 core
// One invocation per hemicube face: a triangle goes to face f (viewport f) only where the CPU's
// culling found it may touch that face's frustum, as the per-face draws do. Within each face the
// triangles arrive in the same order as there, so the item buffer comes out the same.

layout(triangles, invocations = 5) in;
layout(triangle_strip, max_vertices = 3) out;

in vec3 mesh_position[];
in uint vertex_item[];  // the last corner's is the triangle's (item_buffer.h's ItemVertices)
flat out uint triangle_item;

uniform mat4 face_view_projection[5];  // reversed Z, no far plane
uniform vec4 horizon;                  // the shooter's plane

// Per drawn triangle: bit f set where it may touch face f.
layout(std430, binding = 0) readonly buffer FaceMasks {
  uint face_mask[];
};

out gl_PerVertex {
  vec4 gl_Position;
  float gl_ClipDistance[1];
};

void main() {
  if ((face_mask[gl_PrimitiveIDIn] & (1u << uint(gl_InvocationID))) == 0u) return;
  for (int k = 0; k < 3; ++k) {
    const vec3 p = mesh_position[k];
    gl_Position = face_view_projection[gl_InvocationID] * vec4(p, 1.0);
    gl_ClipDistance[0] = dot(horizon.xyz, p) + horizon.w;
    gl_ViewportIndex = gl_InvocationID;
    triangle_item = vertex_item[2];
    EmitVertex();
  }
  EndPrimitive();
}

#version 450 core
// The hemicube in one draw per shot (HemicubeOptions::single_draw): vertices pass through in
// mesh coordinates; hemicube_layered.geom sends each triangle to the faces it can touch.

layout(location = 0) in vec3 position;  // a mesh vertex, relative to the mesh origin
layout(location = 1) in uint item;      // element + 1 at an element's own vertex (hemicube.vert)

out vec3 mesh_position;
out uint vertex_item;

void main() {
  mesh_position = position;
  vertex_item = item;
}

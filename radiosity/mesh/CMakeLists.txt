# In: a Scene and the element and patch sizes. Out: ElementMesh, immutable geometry (elements
# and patches with their areas, normals, welded vertices and material values), its adaptive
# refinement, small scene triangles gathered into patches, a bounding volume hierarchy, the
# closed solids whose backs a view from outside may drop, and vertex clustering for depth maps of
# dense meshes.
radiosity_add_library(radiosity_mesh
  element_mesh.cpp
  element_builder.cpp
  adaptive_refinement.cpp
  patch_gathering.cpp
  vertex_clustering.cpp
  bvh.cpp
  closed_solids.cpp
  closest_point.cpp)
target_link_libraries(radiosity_mesh PUBLIC radiosity_scene Threads::Threads)

# In: a Scene and the element and patch sizes. Out: ElementMesh, immutable geometry (elements
# and patches with their areas, normals, welded vertices and material values), its adaptive
# refinement, small scene triangles gathered into patches, and a bounding volume hierarchy.
radiosity_add_library(radiosity_mesh
  element_mesh.cpp
  element_builder.cpp
  adaptive_refinement.cpp
  patch_gathering.cpp
  bvh.cpp)
target_link_libraries(radiosity_mesh PUBLIC radiosity_scene Threads::Threads)

# In: an ElementMesh, a FormFactorSource, and the light from outside the mesh (punctual lights,
# sky). Out: radiosity B and unshot B per element, by progressive refinement, or exactly by
# Gauss-Seidel over the full matrix for reference.
radiosity_add_library(radiosity_solve
  shooter_queue.cpp
  progressive_solver.cpp
  direct_solver.cpp
  lights.cpp
  light_rays.cpp)
target_link_libraries(radiosity_solve PUBLIC radiosity_form_factors radiosity_mesh)

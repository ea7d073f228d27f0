# In: an ElementMesh and a shooting patch. Out: its row of form factors to the elements
# (FormFactorSource): the exact CPU reference, and what the GPU hemicube (renderer/hemicube)
# needs that is not GL: the delta form factor layout, the exact near field, the factors taken at
# the receivers, the rows pooled per element group and the row cache.
radiosity_add_library(radiosity_form_factors
  polygon_form_factor.cpp
  element_form_factor.cpp
  gathered_patch_tree.cpp
  near_field.cpp
  receiver_side.cpp
  grouped_rows.cpp
  coincident_faces.cpp
  form_factor_cache.cpp
  reference_form_factors.cpp
  hemicube_layout.cpp)
target_link_libraries(radiosity_form_factors PUBLIC radiosity_mesh Threads::Threads)

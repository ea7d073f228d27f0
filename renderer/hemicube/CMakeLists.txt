# In: an ElementMesh and the shooting patches. Out: their form-factor rows (a FormFactorSource),
# from the elements rendered into the five faces of a hemicube as an item buffer of ids.
radiosity_add_library(radiosity_hemicube item_buffer.cpp hemicube.cpp hemicube_culling.cpp
  hemicube_glass.cpp)
target_link_libraries(radiosity_hemicube PUBLIC radiosity_gl radiosity_form_factors)

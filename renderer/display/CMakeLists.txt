# In: an ElementMesh, colours per vertex and a view. Out: the shaded picture, on screen or read
# back as an Image (the snapshots the bake writes and the tests compare).
radiosity_add_library(radiosity_display display_pass.cpp gpu_mesh.cpp snapshot.cpp)
target_link_libraries(radiosity_display PUBLIC radiosity_gl radiosity_mesh radiosity_output)

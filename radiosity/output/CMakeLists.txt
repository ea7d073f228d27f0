# In: an ElementMesh and B per element. Out: colours per welded vertex, and files written
# atomically: PNG pictures, the baked glTF, the element table and the convergence log.
radiosity_add_library(radiosity_output
  vertex_colors.cpp
  exposure.cpp
  result_files.cpp
  gltf_export.cpp
  png_io.cpp)
target_link_libraries(radiosity_output
  PUBLIC radiosity_mesh radiosity_common
  PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PkgConfig::STB)

# In: a glTF 2.0 file (.gltf or .glb), untrusted. Out: a Scene, or an InputError that names the
# file, the place and the fix.
radiosity_add_library(radiosity_gltf
  gltf_loader.cpp
  gltf_file.cpp
  gltf_schema.cpp
  gltf_external_files.cpp
  gltf_extensions.cpp
  gltf_nodes.cpp
  gltf_accessors.cpp
  gltf_accessor_budget.cpp
  gltf_images.cpp
  gltf_materials.cpp
  gltf_lights.cpp)
target_link_libraries(radiosity_gltf
  PUBLIC radiosity_scene
  PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PkgConfig::STB)

# In: nothing (the loader in gltf/ fills it). Out: Scene, world-space triangles with their
# materials, textures, cameras and punctual lights; the views its cameras give.
radiosity_add_library(radiosity_scene scene.cpp texture_mean.cpp view.cpp)
target_link_libraries(radiosity_scene PUBLIC radiosity_common glm::glm)

add_subdirectory(gltf)

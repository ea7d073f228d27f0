# In: an ElementMesh, the scene's punctual lights and sky. Out: the irradiance each element
# receives directly: from the lights by radiosity/solve/light_rays.h, from the sky by hemicube
# rows or orthographic depth maps (parallel passes).
radiosity_add_library(radiosity_light_buffers light_buffers.cpp sky.cpp)
target_link_libraries(radiosity_light_buffers PUBLIC radiosity_hemicube radiosity_solve)

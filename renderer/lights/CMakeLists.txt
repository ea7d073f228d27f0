# In: an ElementMesh and the scene's punctual lights. Out: the flux each element receives from
# them (radiosity/solve/lights.h's LightTransport), from cubes of item buffers around point and
# spot lights and orthographic ones along directional lights.
radiosity_add_library(radiosity_light_buffers light_buffers.cpp sky.cpp)
target_link_libraries(radiosity_light_buffers PUBLIC radiosity_hemicube radiosity_solve)

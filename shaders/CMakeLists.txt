# In: the GLSL files. Out: embedded_shader(name), their sources compiled into the binaries, so
# that the programs run from any directory.
set(RADIOSITY_SHADERS
  ${CMAKE_CURRENT_SOURCE_DIR}/display.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/display.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/depth.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/depth.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/depth_facing.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/hemicube.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/hemicube.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/hemicube_glass.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/hemicube_layered.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/hemicube_layered.geom
)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} "-DSHADERS=${RADIOSITY_SHADERS}"
          -P ${PROJECT_SOURCE_DIR}/scripts/embed_shaders.cmake
  DEPENDS ${RADIOSITY_SHADERS} ${PROJECT_SOURCE_DIR}/scripts/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)
add_library(radiosity_shaders STATIC ${embedded})
target_include_directories(radiosity_shaders PUBLIC ${PROJECT_SOURCE_DIR})

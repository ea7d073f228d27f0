# In: a request for a context (OSMesa, EGL surfaceless, a GLFW window or its hidden worker).
# Out: a current GL 4.5 core context with glad loaded, shader programs from the embedded GLSL,
# framebuffers and their read-back.
set(glad_dir ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${glad_dir}/src/gl.c ${glad_dir}/include/glad/gl.h
  COMMAND ${GLAD_EXECUTABLE} --api gl:core=4.5 --out-path ${glad_dir} --reproducible c
  COMMENT "Generating the glad2 OpenGL 4.5 core loader"
  VERBATIM)
# Generated code: built without the project's warning flags.
add_library(radiosity_glad STATIC ${glad_dir}/src/gl.c)
target_include_directories(radiosity_glad SYSTEM PUBLIC ${glad_dir}/include)
set_target_properties(radiosity_glad PROPERTIES POSITION_INDEPENDENT_CODE ON)

radiosity_add_library(radiosity_gl
  gl_context.cpp
  context_osmesa.cpp
  context_egl.cpp
  context_glfw.cpp
  shader_program.cpp
  framebuffer.cpp
  gl_turns.cpp)
target_link_libraries(radiosity_gl
  PUBLIC radiosity_glad radiosity_common
  PRIVATE radiosity_shaders PkgConfig::OSMESA PkgConfig::EGL PkgConfig::GLFW)

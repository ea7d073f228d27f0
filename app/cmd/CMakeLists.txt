# The executables: radiosity-bake (headless: file in, pictures and files out) and
# radiosity-viewer (the window). Each main() only parses, wires and reports.
radiosity_add_executable(radiosity-bake bake_main.cpp)
target_link_libraries(radiosity-bake PRIVATE
  radiosity_cli radiosity_gltf radiosity_mesh radiosity_form_factors radiosity_solve
  radiosity_output radiosity_hemicube radiosity_light_buffers radiosity_display radiosity_gl)

radiosity_add_executable(radiosity-viewer viewer_main.cpp)
target_link_libraries(radiosity-viewer PRIVATE
  radiosity_viewer radiosity_worker radiosity_output radiosity_gl ${CMAKE_DL_LIBS})

install(TARGETS radiosity-bake radiosity-viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# In: argv. Out: the bake's and the viewer's settings (or a UsageError naming the flag), the
# bundled scenes' place, and the bake's progress bar on the terminal.
radiosity_add_library(radiosity_cli cli_parsing.cpp bake_options.cpp progress_bar.cpp
                      bundled_assets.cpp)
target_compile_definitions(radiosity_cli PRIVATE
  RADIOSITY_ASSETS_FROM_BIN="${RADIOSITY_ASSETS_FROM_BIN}")
target_link_libraries(radiosity_cli PUBLIC radiosity_gltf radiosity_mesh radiosity_form_factors
                                           radiosity_display radiosity_gl
                                           radiosity_common)

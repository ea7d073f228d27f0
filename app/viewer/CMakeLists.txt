# The window: GLFW and Dear ImGui. In: the worker's snapshots and the user's input. Out: frames
# on screen, commands to the worker, screenshots.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
# Debian's libimgui.a holds the GLFW and OpenGL 3 backends; their headers sit apart.
find_path(IMGUI_BACKENDS_INCLUDE_DIR imgui_impl_glfw.h
          HINTS ${IMGUI_INCLUDE_DIRS} PATH_SUFFIXES backends imgui/backends REQUIRED
          DOC "Dear ImGui's backend headers (imgui_impl_glfw.h, imgui_impl_opengl3.h)")
# The cameras are plain maths on a View, apart so that their tests need no window.
radiosity_add_library(radiosity_cameras orbit_camera.cpp fly_camera.cpp)
target_link_libraries(radiosity_cameras PUBLIC radiosity_scene)
# Where a redraw spread over frames cuts its parts: arithmetic on measured costs, apart likewise.
radiosity_add_library(radiosity_redraw_parts redraw_parts.cpp)
radiosity_add_library(radiosity_viewer viewer.cpp viewer_panels.cpp viewer_options.cpp)
target_include_directories(radiosity_viewer SYSTEM PUBLIC ${IMGUI_BACKENDS_INCLUDE_DIR})
target_link_libraries(radiosity_viewer
  PUBLIC radiosity_cameras radiosity_redraw_parts radiosity_worker radiosity_display radiosity_scene PkgConfig::IMGUI PkgConfig::GLFW
  PRIVATE radiosity_output)

# Everything OpenGL, and nothing of ImGui or of threads. GL entry points come from a glad2 loader
# generated at build time; nothing links libGL, so OSMesa, EGL and GLX can each supply them.
add_subdirectory(gl)
add_subdirectory(hemicube)
add_subdirectory(lights)
add_subdirectory(display)

# The two programs and what only they need: command lines, the viewer's window and its solver
# thread. Thin: the work is in radiosity/ and renderer/.
add_subdirectory(cli)
add_subdirectory(worker)
add_subdirectory(viewer)
add_subdirectory(cmd)

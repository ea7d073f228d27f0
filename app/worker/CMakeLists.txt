# The viewer's solver thread. In: commands from the UI (open, run, step, settings, materials,
# sky). Out: immutable snapshots of the solve (colours per vertex, statistics) for the UI.
radiosity_add_library(radiosity_worker solver_worker.cpp worker_solve.cpp driver_lock.cpp)
target_link_libraries(radiosity_worker
  PUBLIC radiosity_cli radiosity_gltf radiosity_solve radiosity_gl Threads::Threads
  PRIVATE radiosity_hemicube radiosity_light_buffers radiosity_output)

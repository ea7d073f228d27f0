# Performance lives here, not in timed unit tests (BENCHMARKS.md has the results and commands).
find_package(benchmark REQUIRED)
radiosity_add_executable(bench_hemicube bench_hemicube.cpp)
target_link_libraries(bench_hemicube PRIVATE radiosity_hemicube radiosity_solve radiosity_gltf
                                             benchmark::benchmark)
target_compile_definitions(bench_hemicube PRIVATE RADIOSITY_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")

# Error against run time, against exact references (BENCHMARKS.md, "Accuracy").
radiosity_add_executable(radiosity-bench radiosity_bench.cpp)
target_link_libraries(radiosity-bench PRIVATE radiosity_cli radiosity_hemicube radiosity_solve
                                              radiosity_gltf)

# The sky by parallel passes against closed forms and the hemicube sky (BENCHMARKS.md, "The sky
# by parallel passes").
radiosity_add_executable(bench_sky bench_sky.cpp)
target_link_libraries(bench_sky PRIVATE radiosity_light_buffers radiosity_gltf)

# Direct light by closed form and shadow rays against a depth map's render time (BENCHMARKS.md,
# "Direct light by closed form").
radiosity_add_executable(bench_lights bench_lights.cpp)
target_link_libraries(bench_lights PRIVATE radiosity_light_buffers radiosity_gltf)

# The closed furnace's rows, columns and worst element against N and the mesh (BENCHMARKS.md,
# "The furnace per element").
radiosity_add_executable(bench_furnace bench_furnace.cpp)
target_link_libraries(bench_furnace PRIVATE radiosity_hemicube radiosity_solve)

# The framing and the automatic exposure on a 250,000-triangle room (BENCHMARKS.md, "Choosing
# the view").
radiosity_add_executable(bench_view bench_view.cpp)
target_link_libraries(bench_view PRIVATE radiosity_output benchmark::benchmark)

# Where a hemicube's time goes on any scene, against the bare rasterising of its triangles
# (BENCHMARKS.md, "Where a hemicube's time goes").
radiosity_add_executable(bench_hemicube_phases bench_hemicube_phases.cpp)
target_link_libraries(bench_hemicube_phases PRIVATE radiosity_hemicube radiosity_form_factors
                                                    radiosity_gltf)

# How long the viewer's worker takes to its first picture, the whole sky and convergence on any
# scene (BENCHMARKS.md, "The first picture in the viewer").
radiosity_add_executable(bench_first_picture bench_first_picture.cpp)
target_link_libraries(bench_first_picture PRIVATE radiosity_worker)

# The area-to-area triangle form factor's error and time against its quadrature's depth
# (BENCHMARKS.md, "The near field's area integrals").
radiosity_add_executable(bench_area_quadrature bench_area_quadrature.cpp)
target_link_libraries(bench_area_quadrature PRIVATE radiosity_form_factors)

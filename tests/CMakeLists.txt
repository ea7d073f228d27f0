# The tests mirror the source tree: tests/radiosity/mesh/ tests radiosity/mesh/, and so on. Each
# is labelled by what it needs to run:
#   unit        in-process, no GL context
#   gl          in-process with a GL context (OSMesa; the GLFW one under xvfb-run)
#   cli         runs the built executables and checks what they print and write
#   snapshot    renders and compares with a golden image
#   robustness  numerical stress: extreme scales, emissions, thin and coincident geometry
#   tsan        the viewer's worker again, built with ThreadSanitizer
#   fuzz        libFuzzer on the loader and mesher (tests/fuzz; the `fuzz` preset only)
# `ctest --preset release -L unit` runs one kind.
find_package(GTest REQUIRED)
include(GoogleTest)
find_program(XVFB_RUN xvfb-run REQUIRED)

# One GoogleTest executable per source file; the data folders and the executables under test
# are passed in as definitions so that the tests run from any directory.
function(radiosity_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS;NEEDS" ${ARGN})
  radiosity_add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RADIOSITY_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
    RADIOSITY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    RADIOSITY_BAKE_EXECUTABLE="$<TARGET_FILE:radiosity-bake>"
    RADIOSITY_VIEWER_EXECUTABLE="$<TARGET_FILE:radiosity-viewer>"
    RADIOSITY_XVFB_RUN="${XVFB_RUN}")
  if(ARG_NEEDS)
    add_dependencies(${name} ${ARG_NEEDS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${ARG_LABEL})
endfunction()

# radiosity/
radiosity_test(test_atomic_file LABEL unit
  SOURCES radiosity/common/test_atomic_file.cpp LIBS radiosity_common)
radiosity_test(test_gltf_loader LABEL unit
  SOURCES radiosity/scene/gltf/test_gltf_loader.cpp
  LIBS radiosity_gltf radiosity_mesh nlohmann_json::nlohmann_json)
radiosity_test(test_gltf_external_files LABEL unit
  SOURCES radiosity/scene/gltf/test_gltf_external_files.cpp LIBS radiosity_gltf)
radiosity_test(test_gltf_coverage LABEL unit
  SOURCES radiosity/scene/gltf/test_gltf_coverage.cpp LIBS radiosity_gltf radiosity_mesh)
radiosity_test(test_gltf_texture_sources LABEL unit
  SOURCES radiosity/scene/gltf/test_gltf_texture_sources.cpp LIBS radiosity_gltf radiosity_mesh)
radiosity_test(test_gltf_schema LABEL unit
  SOURCES radiosity/scene/gltf/test_gltf_schema.cpp
  LIBS radiosity_gltf nlohmann_json::nlohmann_json)
radiosity_test(test_gltf_limits LABEL unit
  SOURCES radiosity/scene/gltf/test_gltf_limits.cpp LIBS radiosity_gltf)
radiosity_test(test_meshing LABEL unit SOURCES radiosity/mesh/test_meshing.cpp LIBS radiosity_mesh)
radiosity_test(test_adaptive LABEL unit
  SOURCES radiosity/mesh/test_adaptive.cpp LIBS radiosity_mesh radiosity_solve)
radiosity_test(test_bvh LABEL unit SOURCES radiosity/mesh/test_bvh.cpp LIBS radiosity_mesh)
radiosity_test(test_patch_gathering LABEL unit
  SOURCES radiosity/mesh/test_patch_gathering.cpp LIBS radiosity_mesh)
radiosity_test(test_closed_solids LABEL unit
  SOURCES radiosity/mesh/test_closed_solids.cpp LIBS radiosity_mesh)
radiosity_test(test_vertex_clustering LABEL unit
  SOURCES radiosity/mesh/test_vertex_clustering.cpp LIBS radiosity_mesh)
radiosity_test(test_form_factors LABEL unit
  SOURCES radiosity/form_factors/test_polygon_form_factor.cpp
          radiosity/form_factors/test_reference_form_factors.cpp
  LIBS radiosity_form_factors)
radiosity_test(test_gathered_patch_tree LABEL unit
  SOURCES radiosity/form_factors/test_gathered_patch_tree.cpp LIBS radiosity_form_factors)
radiosity_test(test_hemicube_layout LABEL unit
  SOURCES radiosity/form_factors/test_hemicube_layout.cpp LIBS radiosity_form_factors)
radiosity_test(test_form_factor_decorators LABEL unit
  SOURCES radiosity/form_factors/test_form_factor_decorators.cpp LIBS radiosity_form_factors)
radiosity_test(test_grouped_rows LABEL unit
  SOURCES radiosity/form_factors/test_grouped_rows.cpp LIBS radiosity_form_factors)
radiosity_test(test_receiver_side LABEL unit
  SOURCES radiosity/form_factors/test_receiver_side.cpp LIBS radiosity_form_factors)
radiosity_test(test_solver LABEL unit SOURCES radiosity/solve/test_solver.cpp LIBS radiosity_solve)
radiosity_test(test_light_rays LABEL unit
  SOURCES radiosity/solve/test_light_rays.cpp LIBS radiosity_solve)
radiosity_test(test_view LABEL unit SOURCES radiosity/scene/test_view.cpp LIBS radiosity_scene)
radiosity_test(test_exposure LABEL unit
  SOURCES radiosity/output/test_exposure.cpp LIBS radiosity_output)
radiosity_test(test_vertex_colors LABEL unit
  SOURCES radiosity/output/test_vertex_colors.cpp LIBS radiosity_output)

# renderer/
radiosity_test(test_shader_log LABEL gl SOURCES renderer/gl/test_shader_log.cpp LIBS radiosity_gl)
# GLFW needs an X server: this one runs under xvfb-run, which install-deps.sh provides.
radiosity_add_executable(test_glfw_context renderer/gl/test_glfw_context.cpp)
target_link_libraries(test_glfw_context PRIVATE radiosity_gl PkgConfig::GLFW GTest::gtest
                                                GTest::gtest_main Threads::Threads)
add_test(NAME GlfwContext.WindowAndSharedWorkerContext
         COMMAND ${XVFB_RUN} -a $<TARGET_FILE:test_glfw_context>)
set_tests_properties(GlfwContext.WindowAndSharedWorkerContext PROPERTIES LABELS gl)
radiosity_test(test_hemicube LABEL gl
  SOURCES renderer/hemicube/test_hemicube.cpp LIBS radiosity_hemicube radiosity_gltf)
radiosity_test(test_solve_gl LABEL gl
  SOURCES renderer/hemicube/test_solve_gl.cpp
  LIBS radiosity_hemicube radiosity_light_buffers radiosity_solve radiosity_gltf)
radiosity_test(test_glass LABEL gl
  SOURCES renderer/hemicube/test_glass.cpp LIBS radiosity_light_buffers)
radiosity_test(test_furnace LABEL gl
  SOURCES renderer/hemicube/test_furnace.cpp LIBS radiosity_hemicube radiosity_solve)
radiosity_test(test_lights LABEL gl
  SOURCES renderer/lights/test_lights.cpp LIBS radiosity_light_buffers radiosity_gltf)
radiosity_test(test_two_sided LABEL gl
  SOURCES renderer/hemicube/test_two_sided.cpp LIBS radiosity_light_buffers radiosity_output)
radiosity_test(test_snapshot LABEL snapshot
  SOURCES renderer/display/test_snapshot.cpp LIBS radiosity_display radiosity_gltf)

# app/
radiosity_test(test_bake_cli LABEL cli SOURCES app/cli/test_bake_cli.cpp NEEDS radiosity-bake)
radiosity_test(test_bake_outputs LABEL cli SOURCES app/cli/test_bake_outputs.cpp
  LIBS radiosity_gltf nlohmann_json::nlohmann_json NEEDS radiosity-bake)
radiosity_test(test_bake_scene_selection LABEL cli SOURCES app/cli/test_bake_scene_selection.cpp
  LIBS radiosity_output NEEDS radiosity-bake)
radiosity_test(test_bake_lighting LABEL cli SOURCES app/cli/test_bake_lighting.cpp
  NEEDS radiosity-bake)
radiosity_test(test_solver_worker LABEL gl SOURCES app/worker/test_solver_worker.cpp
  LIBS radiosity_worker)
radiosity_test(test_cameras LABEL unit SOURCES app/viewer/test_cameras.cpp LIBS radiosity_cameras)
radiosity_test(test_redraw_parts LABEL unit SOURCES app/viewer/test_redraw_parts.cpp
  LIBS radiosity_redraw_parts)
radiosity_test(test_bake_framing LABEL cli SOURCES app/cli/test_bake_framing.cpp
  LIBS radiosity_output nlohmann_json::nlohmann_json NEEDS radiosity-bake)
radiosity_test(test_worker_solve LABEL gl SOURCES app/worker/test_worker_solve.cpp
  LIBS radiosity_worker)
radiosity_test(test_driver_lock LABEL unit SOURCES app/worker/test_driver_lock.cpp
  LIBS radiosity_worker)
radiosity_test(test_worker_command_sequence LABEL gl
  SOURCES app/worker/test_worker_command_sequence.cpp LIBS radiosity_worker)
radiosity_test(test_viewer_screenshot LABEL cli SOURCES app/viewer/test_viewer_screenshot.cpp
  LIBS radiosity_output NEEDS radiosity-viewer radiosity-bake)

# Numerical stress through the whole solve.
radiosity_test(test_stress LABEL robustness SOURCES stress/test_stress.cpp
  LIBS radiosity_hemicube radiosity_solve)
radiosity_test(test_stress_geometry LABEL robustness SOURCES stress/test_stress_geometry.cpp
  LIBS radiosity_hemicube radiosity_solve)

if(RADIOSITY_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The worker/UI hand-off again, built with ThreadSanitizer in a tree of its own, so that every
# test run checks it for data races (Mesa's own threads are suppressed: tests/tsan.supp).
option(RADIOSITY_TSAN_TEST "Build and run the worker test under ThreadSanitizer" ON)
if(RADIOSITY_TSAN_TEST AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(tsan_flags "-fsanitize=thread -fno-omit-frame-pointer")
  # name, target, extra TSAN_OPTIONS, extra environment; all build in one tree, so never at once
  # (RESOURCE_LOCK).
  function(radiosity_tsan_test name target extra_options extra_environment)
    add_test(NAME ThreadSanitizer.${name}
             COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${PROJECT_SOURCE_DIR}
                     ${CMAKE_BINARY_DIR}/tsan --build-generator ${CMAKE_GENERATOR}
                     --build-target ${target} --build-noclean
                     --build-options -DCMAKE_BUILD_TYPE=RelWithDebInfo
                                     "-DCMAKE_CXX_FLAGS=${tsan_flags}" "-DCMAKE_C_FLAGS=${tsan_flags}"
                                     "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread"
                                     -DRADIOSITY_BUILD_BENCH=OFF -DRADIOSITY_TSAN_TEST=OFF
                     --test-command ${CMAKE_BINARY_DIR}/tsan/bin/${target})
    set_tests_properties(ThreadSanitizer.${name} PROPERTIES
      LABELS tsan TIMEOUT 1500 RESOURCE_LOCK tsan_tree
      ENVIRONMENT "CMAKE_BUILD_PARALLEL_LEVEL=2;TSAN_OPTIONS=halt_on_error=1:exitcode=66:suppressions=${PROJECT_SOURCE_DIR}/tests/tsan.supp${extra_options}${extra_environment}")
  endfunction()
  radiosity_tsan_test(SolverWorker test_solver_worker "" "")
  # Thousands of solves built and dropped: TSan's deadlock detector then overflowed its table of
  # 64 locks held by one thread (a CHECK failure in sanitizer_deadlock_detector.h, not a
  # report), so that detector is off here; races are still reported.
  radiosity_tsan_test(WorkerCommandSequence test_worker_command_sequence ":detect_deadlocks=0"
                      ";RADIOSITY_COMMANDS=2000")
endif()

# cmake --install: the programs and the bundled scenes under a prefix, and both run from there.
add_test(NAME Install.ProgramsRunFromThePrefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/cmd/install_and_run.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} ${XVFB_RUN})
set_tests_properties(Install.ProgramsRunFromThePrefix PROPERTIES LABELS cli)

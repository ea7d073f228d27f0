# In: arbitrary bytes, as a .gltf or .glb file. Out: a refusal (InputError) or a Scene and its
# ElementMesh; a crash, a sanitizer report or any other exception is a finding. Built by the
# `fuzz` preset (clang, ASan, UBSan, libFuzzer); the libraries it links carry
# -fsanitize=fuzzer-no-link from that preset's flags, the harness alone links libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "RADIOSITY_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                      "use `cmake --preset fuzz` (scripts/install-deps.sh --fuzz installs clang)")
endif()

# Seed corpus: every glTF fixture of the tests and the bundled scenes, copied flat into the build
# tree. The files they reference (buffers, images) go to a folder of their own, which the harness
# copies beside each input so that the seeds load whole instead of failing on a missing buffer.
file(GLOB_RECURSE fuzz_seeds CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/tests/data/*.gltf ${PROJECT_SOURCE_DIR}/tests/data/*.glb
     ${PROJECT_SOURCE_DIR}/assets/*.gltf)
file(GLOB_RECURSE fuzz_side_files CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/tests/data/*.bin ${PROJECT_SOURCE_DIR}/tests/data/*.png
     ${PROJECT_SOURCE_DIR}/tests/data/*.dds)
set(fuzz_seed_dir ${CMAKE_CURRENT_BINARY_DIR}/seed_corpus)
set(fuzz_side_dir ${CMAKE_CURRENT_BINARY_DIR}/side_files)
file(REMOVE_RECURSE ${fuzz_seed_dir} ${fuzz_side_dir})
file(COPY ${fuzz_seeds} DESTINATION ${fuzz_seed_dir})
file(COPY ${fuzz_side_files} DESTINATION ${fuzz_side_dir})
# What the run adds (the growing corpus, crash inputs, leftover work folders) stays in the build
# tree; libFuzzer writes new inputs into the first corpus folder only.
set(fuzz_corpus_dir ${CMAKE_CURRENT_BINARY_DIR}/corpus)
set(fuzz_artifact_dir ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
set(fuzz_tmp_dir ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${fuzz_corpus_dir} ${fuzz_artifact_dir} ${fuzz_tmp_dir})

radiosity_add_executable(fuzz_load_gltf fuzz_load_gltf.cpp)
target_link_libraries(fuzz_load_gltf PRIVATE radiosity_gltf radiosity_mesh)
target_link_options(fuzz_load_gltf PRIVATE -fsanitize=fuzzer)
target_compile_definitions(fuzz_load_gltf PRIVATE
  RADIOSITY_FUZZ_SIDE_FILES_DIR="${fuzz_side_dir}")

set(RADIOSITY_FUZZ_SECONDS 60 CACHE STRING "How long the Fuzz.LoadGltf test fuzzes, in seconds")
add_test(NAME Fuzz.LoadGltf
         COMMAND fuzz_load_gltf -max_total_time=${RADIOSITY_FUZZ_SECONDS} -rss_limit_mb=2048
                 -timeout=10 -print_final_stats=1
                 -dict=${CMAKE_CURRENT_SOURCE_DIR}/gltf.dict
                 -artifact_prefix=${fuzz_artifact_dir}/
                 ${fuzz_corpus_dir} ${fuzz_seed_dir})
math(EXPR fuzz_timeout "${RADIOSITY_FUZZ_SECONDS} + 120")
set_tests_properties(Fuzz.LoadGltf PROPERTIES
  LABELS fuzz TIMEOUT ${fuzz_timeout}
  ENVIRONMENT "TMPDIR=${fuzz_tmp_dir};UBSAN_OPTIONS=print_stacktrace=1")

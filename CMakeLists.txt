cmake_minimum_required(VERSION 3.25)
project(radiosity VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(RADIOSITY_BUILD_TESTS "Build the unit, snapshot and robustness tests" ON)
option(RADIOSITY_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
# The libFuzzer harness (tests/fuzz) and its short CTest run; clang only, so off but in the `fuzz`
# preset, and CI's gcc build never needs clang.
option(RADIOSITY_FUZZ "Build the libFuzzer harness in tests/fuzz (clang only)" OFF)

# Every dependency is a Debian 12 package (scripts/install-deps.sh installs them).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_program(GLAD_EXECUTABLE glad REQUIRED
             DOC "glad2 generator from Debian's python3-glad")

include(GNUInstallDirs)

# The programs live in bin/ and find the bundled scenes in share/radiosity/assets beside it, in
# the build tree as under an install prefix: no source path is compiled into a binary.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(RADIOSITY_ASSETS_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/radiosity/assets)
file(RELATIVE_PATH RADIOSITY_ASSETS_FROM_BIN /${CMAKE_INSTALL_BINDIR} /${RADIOSITY_ASSETS_INSTALL_DIR})

# The project's own code gets the warnings, as errors unless switched off; generated code (the
# glad loader, the embedded shaders) and the system's headers do not.
option(RADIOSITY_WARNINGS_AS_ERRORS "Treat warnings in the project's own code as errors" ON)
function(radiosity_own_code target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                         $<$<BOOL:${RADIOSITY_WARNINGS_AS_ERRORS}>:-Werror>)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()
function(radiosity_add_library name)
  add_library(${name} STATIC ${ARGN})
  radiosity_own_code(${name})
endfunction()
function(radiosity_add_executable name)
  add_executable(${name} ${ARGN})
  radiosity_own_code(${name})
endfunction()

add_subdirectory(shaders)
add_subdirectory(radiosity)
add_subdirectory(renderer)
add_subdirectory(app)
add_subdirectory(assets)

if(RADIOSITY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RADIOSITY_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

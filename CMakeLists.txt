cmake_minimum_required(VERSION 3.20)
project(maggi_gen VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# ccache when the machine has it: worktrees and CI on the same machine share compiled objects.
find_program(MAGGI_CCACHE ccache)
if(MAGGI_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MAGGI_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Warnings)
include(Dependencies)
include(EmbedTemplates)

# The CLI lands at build/maggi-gen: scripts, benches and hooks depend on that path.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_subdirectory(src)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/run/CMakeLists.txt)
  add_subdirectory(src/run)
endif()
add_subdirectory(src/cli)
include(Install)  # cmake --install: the CLI, models, the CMake package (maggi_add_model), pkg-config

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# bench/scenes/run.sh: specialized vs full model per shipped scene (a benchmark, built on demand)
if(TARGET maggi_run)
  add_executable(bench_scenes EXCLUDE_FROM_ALL bench/scenes/bench_scenes.cpp)
  target_link_libraries(bench_scenes PRIVATE maggi_run maggi_core fmt::fmt)
  target_compile_definitions(bench_scenes PRIVATE MAGGI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  maggi_warnings(bench_scenes)
endif()

# Fuzzing (issue 13): configure with clang and -DMAGGI_FUZZ=ON (scripts/fuzz.sh does), then build
# fuzz_parsers: libFuzzer over the model parser, the scene request reader and input expressions.
option(MAGGI_FUZZ "Build the libFuzzer target fuzz_parsers (needs clang)" OFF)
if(MAGGI_FUZZ)
  find_package(Boost 1.66 REQUIRED)  # free_sled.cpp's quadrature, which scene.cpp calls
  # the parse stage's sources only (not all of maggi_core): the CI stage builds it in about a minute
  add_executable(fuzz_parsers EXCLUDE_FROM_ALL tests/fuzz/fuzz_parsers.cpp src/run/time_function.cpp
    src/run/scene.cpp src/run/free_sled.cpp src/run/compiled_model.cpp
    src/diag/diagnostics.cpp src/parse/parse_model.cpp src/parse/expr_parser.cpp src/parse/scene_request.cpp
    src/parse/parse_frames.cpp src/kinematics/frames.cpp src/kinematics/joints.cpp src/kinematics/points.cpp
    src/kinematics/wheels.cpp src/kinematics/ground.cpp src/kinematics/closures.cpp src/kinematics/resolve.cpp src/derive/calculus.cpp)
  target_include_directories(fuzz_parsers PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(fuzz_parsers PRIVATE MAGGI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(fuzz_parsers PRIVATE PkgConfig::GINAC fmt::fmt yaml-cpp Eigen3::Eigen Boost::headers
    ${CMAKE_DL_LIBS})
  target_link_options(fuzz_parsers PRIVATE -fsanitize=fuzzer)
  maggi_warnings(fuzz_parsers)
endif()

# A project of its own that uses an installed maggi-gen: the sled's header is generated at build
# time from the model and scene (again when either changes) and integrated with Boost.Odeint.
#   cmake -S examples/downstream -B build-downstream -DCMAKE_PREFIX_PATH=/where/maggi-gen/is/installed
#   cmake --build build-downstream && build-downstream/free_sleigh
cmake_minimum_required(VERSION 3.20)
project(free_sleigh LANGUAGES CXX)

find_package(maggi-gen 0.1 CONFIG REQUIRED)
find_package(Boost 1.66 REQUIRED)  # header-only: Odeint

# The force-free Chaplygin sleigh from maggi-gen's model library; give your own files instead.
set(SLEIGH_MODEL "${MAGGI_GEN_MODELS_DIR}/sled.yaml" CACHE FILEPATH "model file")
set(SLEIGH_SCENE "${MAGGI_GEN_MODELS_DIR}/scenes/sled_free.yaml" CACHE FILEPATH "scene file (effects, outputs)")

# header free_sled.hpp, namespace free_sled: the push compiled out (the scene's effects: []),
# kinetic_energy emitted (its outputs: list energy)
maggi_add_model(sleigh_model "${SLEIGH_MODEL}" SCENE "${SLEIGH_SCENE}" NAMESPACE free_sled HEADER free_sled.hpp)

add_executable(free_sleigh main.cpp)
target_link_libraries(free_sleigh PRIVATE sleigh_model Boost::headers)
target_compile_options(free_sleigh PRIVATE -Wall -Wextra -Wpedantic -Werror)

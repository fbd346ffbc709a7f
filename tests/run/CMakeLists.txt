# Runtime tests (src/run): one Catch2 executable, registered as a few ctest entries by tag so a
# failure names its area. Compiled models are shared between entries and reruns through the
# build tree's cache (compiling one takes a few seconds).
add_executable(test_run
  support.cpp
  test_time_function.cpp
  test_scene.cpp
  test_compile_cache.cpp
  test_integrators.cpp
  test_commands.cpp
  test_hard_cases.cpp
  test_formulations.cpp
  test_specialization.cpp
  test_stabilization.cpp
  test_linearize.cpp
  test_evaluator.cpp
  test_user_facing.cpp
  test_work_precision.cpp
  test_frames.cpp
  test_quaternion.cpp
  test_snakeboard.cpp
  test_ground.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/routh_voss.cpp)
target_include_directories(test_run PRIVATE ${CATCH2_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(test_run PRIVATE maggi_run maggi_core fmt::fmt)
target_compile_definitions(test_run PRIVATE
  MAGGI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MAGGI_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/maggi-cache")
maggi_warnings(test_run)

foreach(area time_function scene compile_cache contract integrators commands hard_cases formulations
             stabilization specialization linearize evaluator user_facing work_precision frames quaternion snakeboard ground)
  add_test(NAME run.${area} COMMAND test_run "[${area}]")
endforeach()

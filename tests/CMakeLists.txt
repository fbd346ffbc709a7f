# One-line helpers; every test is a ctest entry run by scripts/test.sh.
add_library(maggi_test_main OBJECT support/catch_main.cpp)
target_include_directories(maggi_test_main PUBLIC ${CATCH2_INCLUDE_DIR})
target_link_libraries(maggi_test_main PRIVATE maggi_core)

function(maggi_add_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:maggi_test_main>)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CATCH2_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE maggi_core)
  target_compile_definitions(${name} PRIVATE MAGGI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  maggi_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
endfunction()

maggi_add_test(test_parse parse/test_invalid_models.cpp parse/test_expressions.cpp)
maggi_add_test(test_derive derive/test_sled_symbolic.cpp derive/test_assemble.cpp derive/test_hadamard.cpp
  derive/test_readable.cpp derive/test_kinematics.cpp derive/test_quaternion_kinematics.cpp)
target_link_libraries(test_derive PRIVATE Eigen3::Eigen)
maggi_add_test(test_emit emit/test_printers.cpp emit/test_latex.cpp emit/test_tape_slots.cpp)
maggi_add_test(test_optimize optimize/test_cse.cpp)

# Emit headers at build time with the CLI itself, then compile a test against them.
set(MAGGI_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${MAGGI_GENERATED_DIR})
function(maggi_generate out_var model)
  get_filename_component(stem ${model} NAME_WE)
  set(header ${MAGGI_GENERATED_DIR}/${stem}.hpp)
  add_custom_command(OUTPUT ${header}
    COMMAND maggi-gen ${PROJECT_SOURCE_DIR}/models/${model} -o ${header} --quiet ${ARGN}
    DEPENDS maggi-gen ${PROJECT_SOURCE_DIR}/models/${model}
    COMMENT "maggi-gen ${model}")
  set(${out_var} ${${out_var}} ${header} PARENT_SCOPE)
endfunction()
# The same model in the null-space formulation, into its own namespace STEM_ns (header STEM_ns.hpp).
function(maggi_generate_null_space out_var model)
  get_filename_component(stem ${model} NAME_WE)
  set(header ${MAGGI_GENERATED_DIR}/${stem}_ns.hpp)
  add_custom_command(OUTPUT ${header}
    COMMAND maggi-gen ${PROJECT_SOURCE_DIR}/models/${model} -o ${header} --quiet --formulation null_space
            --namespace ${stem}_ns
    DEPENDS maggi-gen ${PROJECT_SOURCE_DIR}/models/${model}
    COMMENT "maggi-gen ${model} --formulation null_space")
  set(${out_var} ${${out_var}} ${header} PARENT_SCOPE)
endfunction()
# The same model with the jacobian on rhs's tape (--jacobian tape), into namespace STEM_tape (or
# STEM_ns_tape with --formulation null_space): test_autodiff compares it with the header's own.
function(maggi_generate_tape out_var model)
  get_filename_component(stem ${model} NAME_WE)
  set(ns ${stem}_tape)
  if(ARGN)
    set(ns ${stem}_ns_tape)
  endif()
  set(header ${MAGGI_GENERATED_DIR}/${ns}.hpp)
  add_custom_command(OUTPUT ${header}
    COMMAND maggi-gen ${PROJECT_SOURCE_DIR}/models/${model} -o ${header} --quiet --jacobian tape --namespace ${ns} ${ARGN}
    DEPENDS maggi-gen ${PROJECT_SOURCE_DIR}/models/${model}
    COMMENT "maggi-gen ${model} --jacobian tape ${ARGN}")
  set(${out_var} ${${out_var}} ${header} PARENT_SCOPE)
endfunction()
set(headers)
# every formulation (maggi with diagonal and full Mbar, hadamard, null space), a structured
# elimination (fourbar), sqrt and powers (chaplygin ball), inputs and none
foreach(model sled.yaml sled_dependent.yaml vehicle.yaml vehicle_dependent.yaml fourbar_cartesian.yaml chaplygin_ball.yaml
              rolling_disk.yaml double_pendulum.yaml turntable_ball.yaml)
  maggi_generate_tape(headers ${model})
endforeach()
foreach(model sled.yaml rolling_disk.yaml double_pendulum.yaml)
  maggi_generate_tape(headers ${model} --formulation null_space)
endforeach()
# Every elementary function on the tape (tests/generated/models/elementary_functions.yaml), AD of
# rhs's code (namespace elementary_functions) and of its tape (elementary_functions_tape).
set(elementary ${PROJECT_SOURCE_DIR}/tests/generated/models/elementary_functions.yaml)
foreach(kind ad tape)
  set(ns elementary_functions)
  if(kind STREQUAL "tape")
    set(ns elementary_functions_tape)
  endif()
  add_custom_command(OUTPUT ${MAGGI_GENERATED_DIR}/${ns}.hpp
    COMMAND maggi-gen ${elementary} -o ${MAGGI_GENERATED_DIR}/${ns}.hpp --quiet --jacobian ${kind} --namespace ${ns}
    DEPENDS maggi-gen ${elementary}
    COMMENT "maggi-gen elementary_functions.yaml --jacobian ${kind}")
  list(APPEND headers ${MAGGI_GENERATED_DIR}/${ns}.hpp)
endforeach()
foreach(model sled.yaml sled_dependent.yaml ntrailer/ntrailer_N4.yaml cartesian_pendulum.yaml double_pendulum.yaml
              turntable_ball.yaml rolling_disk.yaml diff_drive.yaml)
  maggi_generate_null_space(headers ${model})
endforeach()
# N = 16 with a low split threshold, so the part-function form of large kernels is checked too.
maggi_generate(headers ntrailer/ntrailer_N16.yaml --split-at 300)
foreach(model sled.yaml sled_dependent.yaml ntrailer/ntrailer_N1.yaml ntrailer/ntrailer_N4.yaml
              sled_bodies.yaml cartesian_pendulum.yaml double_pendulum.yaml turntable_ball.yaml rolling_disk.yaml
              diff_drive.yaml vehicle.yaml vehicle_dependent.yaml fourbar_cartesian.yaml fourbar_cartesian_dependent.yaml
              chaplygin_ball.yaml)
  maggi_generate(headers ${model})
endforeach()
# A header specialized to a scene (no reactions, energy or residual code, d folded, three effects
# out), in its own namespace: it must compile warning-free like the full ones.
set(flat_header ${MAGGI_GENERATED_DIR}/diff_drive_flat.hpp)
add_custom_command(OUTPUT ${flat_header}
  COMMAND maggi-gen ${PROJECT_SOURCE_DIR}/models/diff_drive.yaml --scene ${PROJECT_SOURCE_DIR}/models/scenes/diff_drive_flat.yaml
          -o ${flat_header} --quiet --namespace diff_drive_flat
  DEPENDS maggi-gen ${PROJECT_SOURCE_DIR}/models/diff_drive.yaml ${PROJECT_SOURCE_DIR}/models/scenes/diff_drive_flat.yaml
  COMMENT "maggi-gen diff_drive.yaml --scene diff_drive_flat.yaml")
list(APPEND headers ${flat_header})
# Emitted code must be warning-free under the strict flags: this is the only TU that includes it.
add_library(maggi_emitted_models STATIC generated/emitted_models.cpp ${headers})
target_include_directories(maggi_emitted_models PRIVATE ${MAGGI_GENERATED_DIR})
target_link_libraries(maggi_emitted_models PRIVATE Eigen3::Eigen)
target_compile_options(maggi_emitted_models PRIVATE ${MAGGI_STRICT_FLAGS} -O1)
# The kernels on automatic-differentiation scalars (Eigen's AutoDiffScalar, a dual number of the
# test's own): compiling them under the strict flags is part of the check.
add_library(maggi_autodiff_models STATIC generated/autodiff_models.cpp ${headers})
target_include_directories(maggi_autodiff_models PRIVATE ${MAGGI_GENERATED_DIR})
target_link_libraries(maggi_autodiff_models PRIVATE Eigen3::Eigen)
# -O0: Eigen's expression templates on every kernel are slow to optimize, and speed does not matter here
target_compile_options(maggi_autodiff_models PRIVATE ${MAGGI_STRICT_FLAGS} -O0)
maggi_add_test(test_generated generated/test_generated.cpp generated/test_models.cpp generated/test_null_space.cpp generated/test_scaling.cpp
  generated/test_hadamard.cpp
  generated/test_autodiff.cpp
  support/routh_voss.cpp
  support/allocation_counter.cpp)
target_link_libraries(test_generated PRIVATE maggi_emitted_models maggi_autodiff_models)

# CLI-level checks: nothing half-written on error; the LaTeX document compiles.
add_test(NAME cli_backends_and_cache_damage
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/backends_and_cache_damage.sh $<TARGET_FILE:maggi-gen> ${PROJECT_SOURCE_DIR})
add_test(NAME cli_errors_leave_no_output
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/errors_leave_no_output.sh $<TARGET_FILE:maggi-gen> ${PROJECT_SOURCE_DIR})
# Issue 13: every must-fail model and scene through the CLI from an empty cache, runtime limits,
# all-or-none outputs (needs the runtime for simulate).
if(TARGET maggi_run)
  add_test(NAME cli_hostile_inputs
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/hostile_inputs.sh $<TARGET_FILE:maggi-gen> ${PROJECT_SOURCE_DIR})
endif()
# Issue 17: maggi-gen sweep (bit-for-bit rows, thread-count independence, failing runs, located
# errors; the same table under mpirun -n 2 when the runtime is built with MPI)
if(TARGET maggi_run)
  foreach(case simulate threads failing design errors linearize_point linearize_threshold linearize_threads
          linearize_failing)
    add_test(NAME sweep_${case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep.sh ${case} $<TARGET_FILE:maggi-gen> ${PROJECT_SOURCE_DIR})
    set_tests_properties(sweep_${case} PROPERTIES ENVIRONMENT MAGGI_TEST_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/sweep-cache)
  endforeach()
  if(MAGGI_SWEEP_MPIEXEC)
    add_test(NAME sweep_mpi
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep.sh mpi $<TARGET_FILE:maggi-gen> ${PROJECT_SOURCE_DIR}
              ${MAGGI_SWEEP_MPIEXEC})
    set_tests_properties(sweep_mpi PROPERTIES ENVIRONMENT MAGGI_TEST_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/sweep-cache)
  endif()
endif()
add_test(NAME simplify_never_worse
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/simplify_never_worse.sh $<TARGET_FILE:maggi-gen> ${PROJECT_SOURCE_DIR})
add_test(NAME frames_not_costlier
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/frames_not_costlier.sh $<TARGET_FILE:maggi-gen> ${PROJECT_SOURCE_DIR})
add_test(NAME latex_sled_golden
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/latex_golden.sh $<TARGET_FILE:maggi-gen> ${PROJECT_SOURCE_DIR})
# The installed package: find_package + maggi_add_model in examples/downstream, against a temporary prefix.
add_test(NAME install_downstream
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_downstream.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
if(PDFLATEX)
  add_test(NAME latex_document_compiles
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/latex_compiles.sh $<TARGET_FILE:maggi-gen> ${PROJECT_SOURCE_DIR} ${PDFLATEX})
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/run/CMakeLists.txt AND TARGET maggi_run)
  add_subdirectory(run)
endif()

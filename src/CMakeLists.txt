# maggi_core: the four stages as one library; each folder is a stage with one public header.
maggi_embed_templates(${CMAKE_CURRENT_BINARY_DIR}/templates_embedded.cpp
  ${PROJECT_SOURCE_DIR}/templates/model.hpp.in
  ${PROJECT_SOURCE_DIR}/templates/null_space_solve.hpp.in
  ${PROJECT_SOURCE_DIR}/templates/latex_doc.tex.in)

add_library(maggi_core STATIC
  diag/diagnostics.cpp
  parse/parse_model.cpp
  parse/expr_parser.cpp
  parse/scene_request.cpp
  parse/parse_frames.cpp
  kinematics/frames.cpp
  kinematics/joints.cpp
  kinematics/points.cpp
  kinematics/wheels.cpp
  kinematics/ground.cpp
  kinematics/closures.cpp
  kinematics/resolve.cpp
  derive/calculus.cpp
  derive/euler_lagrange.cpp
  derive/assemble.cpp
  derive/quasi_velocity_matrix.cpp
  derive/block_solve.cpp
  derive/maggi_equations.cpp
  derive/null_space.cpp
  derive/simplify.cpp
  derive/unit_norm.cpp
  derive/readable.cpp
  optimize/cse.cpp
  optimize/optimize.cpp
  emit/cpp_printer.cpp
  emit/latex_printer.cpp
  emit/render.cpp
  emit/emit_header.cpp
  emit/emit_latex.cpp
  emit/emit_tape.cpp
  driver/pipeline.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/templates_embedded.cpp)
target_include_directories(maggi_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maggi_core PUBLIC PkgConfig::GINAC Eigen3::Eigen fmt::fmt yaml-cpp)
maggi_warnings(maggi_core)

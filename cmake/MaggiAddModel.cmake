# maggi_add_model(TARGET MODEL.yaml [SCENE SCENE.yaml] [FORMULATION maggi|null_space|auto]
#                 [NAMESPACE NAME] [HEADER FILE.hpp] [OPTIONS ...])
#
# Generates the C++ header of MODEL.yaml into the build tree at build time, again whenever the
# model file, the scene file or the maggi-gen executable changes, and creates the INTERFACE
# library TARGET whose include path holds it: link TARGET and `#include "HEADER"` (default
# TARGET.hpp). The header's namespace is the model's `name:` unless NAMESPACE says otherwise.
# SCENE specializes the code to a scene (effects, fixed parameters, outputs, formulation), as
# `maggi-gen MODEL --scene SCENE`; FORMULATION overrides the model's (or the scene's) formulation;
# OPTIONS are passed to maggi-gen as they are (e.g. --split-at 300). Relative paths are relative
# to the calling CMakeLists.txt's folder. The target's property MAGGI_GEN_HEADER is the full path.
#
# Needs MAGGI_GEN_EXECUTABLE (set by maggi-genConfig.cmake) or a target maggi-gen::maggi-gen.
include_guard(GLOBAL)

function(maggi_add_model target model)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "SCENE;FORMULATION;NAMESPACE;HEADER" "OPTIONS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "maggi_add_model(${target} ...): unknown arguments ${arg_UNPARSED_ARGUMENTS}; "
                        "the keywords are SCENE, FORMULATION, NAMESPACE, HEADER, OPTIONS")
  endif()
  if(TARGET ${target})
    message(FATAL_ERROR "maggi_add_model: a target named ${target} already exists")
  endif()
  if(TARGET maggi-gen::maggi-gen)
    set(cli maggi-gen::maggi-gen)
    set(cli_file $<TARGET_FILE:maggi-gen::maggi-gen>)
  elseif(MAGGI_GEN_EXECUTABLE)
    set(cli ${MAGGI_GEN_EXECUTABLE})
    set(cli_file ${MAGGI_GEN_EXECUTABLE})
  else()
    message(FATAL_ERROR "maggi_add_model: no maggi-gen executable; call find_package(maggi-gen CONFIG REQUIRED) first")
  endif()

  get_filename_component(model_file "${model}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  if(NOT EXISTS "${model_file}")
    message(FATAL_ERROR "maggi_add_model(${target}): no model file ${model_file}")
  endif()
  set(args "${model_file}")
  set(depends "${model_file}" "${cli_file}")
  if(arg_SCENE)
    get_filename_component(scene_file "${arg_SCENE}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    if(NOT EXISTS "${scene_file}")
      message(FATAL_ERROR "maggi_add_model(${target}): no scene file ${scene_file}")
    endif()
    list(APPEND args --scene "${scene_file}")
    list(APPEND depends "${scene_file}")
  endif()
  if(arg_FORMULATION)
    if(NOT arg_FORMULATION MATCHES "^(maggi|null_space|auto)$")
      message(FATAL_ERROR "maggi_add_model(${target}): FORMULATION must be maggi, null_space or auto, "
                          "not ${arg_FORMULATION}")
    endif()
    list(APPEND args --formulation ${arg_FORMULATION})
  endif()
  if(arg_NAMESPACE)
    list(APPEND args --namespace ${arg_NAMESPACE})
  endif()
  if(NOT arg_HEADER)
    set(arg_HEADER ${target}.hpp)
  endif()

  set(include_dir "${CMAKE_CURRENT_BINARY_DIR}/maggi-gen/${target}")
  set(header "${include_dir}/${arg_HEADER}")
  get_filename_component(header_dir "${header}" DIRECTORY)
  file(MAKE_DIRECTORY "${header_dir}")
  file(RELATIVE_PATH shown "${CMAKE_BINARY_DIR}" "${header}")
  add_custom_command(
    OUTPUT "${header}"
    COMMAND ${cli} ${args} ${arg_OPTIONS} -o "${header}" --quiet
    DEPENDS ${depends}
    COMMENT "maggi-gen: generating ${shown}"
    VERBATIM)
  # The header is built by this target; the INTERFACE library depends on it, so every target that
  # links ${target} is compiled only after the header is up to date.
  add_custom_target(${target}_header DEPENDS "${header}")
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_header)
  target_include_directories(${target} INTERFACE "${include_dir}")
  target_compile_features(${target} INTERFACE cxx_std_20)
  set_target_properties(${target} PROPERTIES MAGGI_GEN_HEADER "${header}")
endfunction()

# `cmake --install build --prefix P`: the CLI, the model library, the CMake package (config,
# version, maggi_add_model) and a pkg-config file. The CLI needs nothing else at run time: its
# file skeletons are compiled in (EmbedTemplates.cmake), and the headers it emits (also the ones
# `simulate` compiles) need only the C++ standard library.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MAGGI_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/maggi-gen)
set(MAGGI_INSTALL_MODELSDIR ${CMAKE_INSTALL_DATADIR}/maggi-gen/models)

install(TARGETS maggi-gen EXPORT maggi-genTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT maggi-genTargets NAMESPACE maggi-gen:: DESTINATION ${MAGGI_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/maggi-genConfig.cmake.in
  ${PROJECT_BINARY_DIR}/maggi-genConfig.cmake
  INSTALL_DESTINATION ${MAGGI_INSTALL_CMAKEDIR}
  PATH_VARS MAGGI_INSTALL_MODELSDIR)
# 0.x: a minor release may change the emitted interface (docs/CONTRACT.md)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/maggi-genConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/maggi-genConfig.cmake ${PROJECT_BINARY_DIR}/maggi-genConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/MaggiAddModel.cmake
        DESTINATION ${MAGGI_INSTALL_CMAKEDIR})

# relocatable: the prefix is found from the .pc file's own folder
file(RELATIVE_PATH MAGGI_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/maggi-gen.pc.in ${PROJECT_BINARY_DIR}/maggi-gen.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/maggi-gen.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# the shipped models and scenes (a scene's `model:` is relative to it, so the layout is kept)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${MAGGI_INSTALL_MODELSDIR}
        FILES_MATCHING PATTERN "*.yaml" PATTERN "invalid" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/CONTRACT.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/maggi-gen)
install(FILES ${PROJECT_SOURCE_DIR}/src/run/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/maggi-gen RENAME runtime.md)

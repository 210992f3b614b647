# `cmake --install build [--prefix DIR]` (docs/install.md): the quicksand binary, the engine
# library with its headers, a CMake package (find_package(quicksand) gives quicksand::engine), a
# pkg-config file, the Python module and the plotting script under share/quicksand/. The binary
# finds that script relative to itself (apps/quicksand/data_dir.h), so the prefix can move.
include(CMakePackageConfigHelpers)

install(TARGETS quicksand RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS qs_engine EXPORT quicksandTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The engine's public headers (include/qs/*.h; the experiments' and the study's stay in the tree).
file(GLOB QS_ENGINE_HEADERS ${PROJECT_SOURCE_DIR}/include/qs/*.h)
install(FILES ${QS_ENGINE_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/qs)

set(QS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/quicksand)
install(EXPORT quicksandTargets NAMESPACE quicksand:: DESTINATION ${QS_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/quicksandConfig.cmake.in
  ${PROJECT_BINARY_DIR}/quicksandConfig.cmake INSTALL_DESTINATION ${QS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quicksandConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quicksandConfig.cmake
              ${PROJECT_BINARY_DIR}/quicksandConfigVersion.cmake
        DESTINATION ${QS_CMAKE_DIR})

# The .pc file names the prefix relative to itself, so that a moved prefix still works.
file(RELATIVE_PATH QS_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(${PROJECT_SOURCE_DIR}/cmake/quicksand.pc.in ${PROJECT_BINARY_DIR}/quicksand.pc
               @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/quicksand.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_study.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/quicksand)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/quicksand/examples)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/quicksand)

if(QS_PYTHON)
  # Where Debian's python3 looks for a prefix's modules (/usr/local/lib/python3.11/dist-packages
  # for the default prefix); PYTHONPATH for any other.
  set(QS_PYTHON_INSTALL_DIR
      ${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
      CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
  install(TARGETS quicksand_python LIBRARY DESTINATION ${QS_PYTHON_INSTALL_DIR})
endif()

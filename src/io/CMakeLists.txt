# qs_io: scene files, particle files, writers (CSV, VTP/PVD, PNG), checkpoints. Uses the engine;
# the engine never uses it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(qs_io
  build_info.cpp
  checkpoint.cpp
  error.cpp
  image.cpp
  memory.cpp
  particles.cpp
  sample_folder.cpp
  scene_parse.cpp
  series.cpp
  toml_reader.cpp
  viewer.cpp
  vtk.cpp
)
target_include_directories(qs_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
# The run viewer's page (viewer.html), embedded as a string.
file(READ viewer.html QS_VIEWER_TEMPLATE)
configure_file(viewer_template.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/io/viewer_template.h
               @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/viewer.html)
target_include_directories(qs_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(qs_io PUBLIC qs_engine qs_text PRIVATE PkgConfig::CAIRO)

# toml++: Debian ships it compiled (libtomlplusplus.so); the fuzz build compiles it header-only
# with the instrumented parser (QS_FUZZ).
if(QS_FUZZ)
  target_compile_definitions(qs_io PUBLIC TOML_HEADER_ONLY=1)
else()
  pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
  target_link_libraries(qs_io PUBLIC PkgConfig::TOMLPP)
endif()

# Version and build flags, baked in at configure time. CMake configures again after each commit
# (the reflog changes), so the revision follows HEAD.
find_package(Git QUIET)
set(QS_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} OUTPUT_VARIABLE QS_GIT_REVISION
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_result)
  if(NOT git_result EQUAL 0)
    set(QS_GIT_REVISION "unknown")
  else()
    execute_process(COMMAND ${GIT_EXECUTABLE} diff --quiet HEAD
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} RESULT_VARIABLE git_dirty ERROR_QUIET)
    if(NOT git_dirty EQUAL 0)
      string(APPEND QS_GIT_REVISION "+dirty")
    endif()
  endif()
  if(EXISTS "${PROJECT_SOURCE_DIR}/.git/logs/HEAD")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
      "${PROJECT_SOURCE_DIR}/.git/logs/HEAD")
  endif()
endif()
get_directory_property(qs_compile_options COMPILE_OPTIONS)
string(TOUPPER "${CMAKE_BUILD_TYPE}" qs_build_type_upper)
string(JOIN " " qs_build_flags ${qs_compile_options} ${CMAKE_CXX_FLAGS}
  ${CMAKE_CXX_FLAGS_${qs_build_type_upper}})
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "QS_PROJECT_VERSION=\"${PROJECT_VERSION}\";QS_GIT_REVISION=\"${QS_GIT_REVISION}\";QS_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";QS_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";QS_BUILD_FLAGS=\"${qs_build_flags}\"")

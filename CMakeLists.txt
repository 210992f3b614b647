cmake_minimum_required(VERSION 3.25)
project(quicksand VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Warnings are errors in the developers' and CI's builds (test.sh, .ci/run), not in a user's first
# build (run.sh), which a newer compiler's new warning must not stop.
option(QS_WERROR "Treat warnings as errors" OFF)
option(QS_PYTHON "Build the Python module (pybind11, for Python_EXECUTABLE)" ON)
option(QS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(QS_BUILD_TESTS "Build the tests" ON)
option(QS_BUILD_BENCH "Build the benchmarks" ON)
option(QS_FUZZ "Build the libFuzzer targets (needs clang++)" OFF)

# The libraries also go into the Python module, a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)

# Bit-reproducibility: no contraction of a*b+c into FMA, never fast-math (docs/decisions).
add_compile_options(-ffp-contract=off -fno-fast-math)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# g++ 12 reports false -Wrestrict overlaps inside std::string concatenation at -O3 (GCC bug
# 105329); the warning has no other use here.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(QS_WERROR)
  add_compile_options(-Werror)
endif()
if(QS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(QS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_library(qs_engine
  src/engine/broad_phase.cpp
  src/engine/diagnostics.cpp
  src/engine/geometry.cpp
  src/engine/hash.cpp
  src/engine/solver.cpp
  # the optimised kernels (src/engine/fast_rows.h)
  src/engine/fast_rows.cpp
  src/engine/kernel_fast.cpp
  src/engine/colouring.cpp
  src/engine/kernel_coloured.cpp
  src/engine/anderson.cpp
  src/engine/kernel_domains.cpp
  src/engine/threads.cpp
  src/engine/world.cpp
  # the stages of World::step (src/engine/stages.h)
  src/engine/contact_rows.cpp
  src/engine/free_velocity.cpp
  src/engine/solve.cpp
  src/engine/work.cpp
  src/engine/bonds.cpp
  src/engine/integrate.cpp
  src/engine/check.cpp
)
# The sweep kernels' functions start on a cache line, so that their hot loops do not run faster or
# slower with where the linker places them (docs/decisions/0006-solver-performance.md, "Layout").
set_source_files_properties(src/engine/kernel_fast.cpp src/engine/kernel_coloured.cpp
                            src/engine/kernel_domains.cpp src/engine/solver.cpp
                            PROPERTIES COMPILE_OPTIONS "-falign-functions=64")
target_include_directories(qs_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(qs_engine PUBLIC Threads::Threads)  # the colored solver kernel
# Installed as libquicksand_engine.a, quicksand::engine to find_package (cmake/install.cmake).
set_target_properties(qs_engine PROPERTIES OUTPUT_NAME quicksand_engine EXPORT_NAME engine)
add_library(quicksand::engine ALIAS qs_engine)

add_library(qs_experiments
  src/experiments/deposition.cpp
  src/experiments/loose_ends.cpp
  src/experiments/prepare.cpp
  src/experiments/relax.cpp
  src/experiments/volume_fraction.cpp
  # living quicksand: experiments and their measurements (docs/experiments.md)
  src/experiments/depth.cpp
  src/experiments/plateau.cpp
  src/experiments/living.cpp
  src/experiments/penetration.cpp
  src/experiments/pullout.cpp
  src/experiments/shear.cpp
)
target_link_libraries(qs_experiments PUBLIC qs_engine qs_text)  # text: CSV tables, summaries

add_subdirectory(src/text)
add_subdirectory(src/io)
# The study's analysis and report tables (docs/analysis.md), and its runner (docs/study.md).
add_subdirectory(src/analysis)
add_subdirectory(src/study)
add_subdirectory(apps/quicksand)
add_subdirectory(apps/qs_analyze)
if(QS_PYTHON)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)  # Debian: pybind11-dev, python3-dev
  add_subdirectory(python)
endif()
include(cmake/install.cmake)

if(QS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(QS_BUILD_BENCH)
  add_subdirectory(bench)
  add_subdirectory(tools)
  add_subdirectory(tools/experiments)  # long living-quicksand runs (docs/experiments.md)
endif()

if(QS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

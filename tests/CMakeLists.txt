include(GoogleTest)
add_executable(qs_engine_tests
  engine/broad_phase_test.cpp
  engine/check_test.cpp
  engine/rng_test.cpp
  engine/contact_law_test.cpp
  engine/pile_test.cpp
  engine/solver_kernel_test.cpp
  engine/world_test.cpp
  engine/work_test.cpp
)
target_link_libraries(qs_engine_tests PRIVATE qs_engine GTest::gtest_main)
# broad_phase_test.cpp holds the engine's private cell list (src/engine/) to a brute-force oracle.
target_include_directories(qs_engine_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
gtest_discover_tests(qs_engine_tests DISCOVERY_TIMEOUT 60)

add_executable(qs_experiments_tests
  experiments/preparation_test.cpp
  experiments/stability_test.cpp
)
target_link_libraries(qs_experiments_tests PRIVATE qs_experiments GTest::gtest_main)
# One process for the whole executable: its fixtures prepare a sample once for several tests.
add_test(NAME qs_experiments_tests COMMAND qs_experiments_tests)

# The living-quicksand bonds and experiments (docs/experiments.md).
add_executable(qs_living_quicksand_tests
  experiments/bonds_test.cpp
  experiments/analysis_test.cpp
  experiments/penetration_test.cpp
)
target_link_libraries(qs_living_quicksand_tests PRIVATE qs_experiments GTest::gtest_main)
# One process: the smoke tests share a small prepared sample and one deep penetration.
add_test(NAME qs_living_quicksand_tests COMMAND qs_living_quicksand_tests)

# The science layer against the paper's expectations (docs/fidelity.md section 6): one process, one
# calibrated sample shared by every test.
add_executable(qs_science_tests experiments/science_test.cpp)
target_link_libraries(qs_science_tests PRIVATE qs_experiments GTest::gtest_main)
add_test(NAME qs_science_tests COMMAND qs_science_tests)
set_tests_properties(qs_science_tests PROPERTIES LABELS slow)

add_subdirectory(text)
add_subdirectory(io)
add_subdirectory(analysis)
add_subdirectory(study)
add_subdirectory(apps)

# The Python module (docs/python.md) by Debian's pytest, with this build's module on the path.
if(QS_PYTHON)
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;QS_SOURCE_DIR=${PROJECT_SOURCE_DIR};QS_BINARY=$<TARGET_FILE:quicksand>")
endif()

# cmake --install into a temporary prefix, and a project outside quicksand built against it
# (docs/install.md). Not for instrumented builds, whose libraries need the sanitizers' runtime.
if(NOT QS_SANITIZE AND NOT QS_FUZZ)
  add_test(NAME install_and_consume
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_and_consume PROPERTIES TIMEOUT 300)
endif()

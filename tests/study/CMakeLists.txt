# The study runner (docs/study.md): the task sweep, and a whole study killed and resumed.
add_executable(qs_study_tests sweep_test.cpp densities_test.cpp inputs_test.cpp)
target_link_libraries(qs_study_tests PRIVATE qs_study GTest::gtest_main)
gtest_discover_tests(qs_study_tests DISCOVERY_TIMEOUT 60)

# A tiny study killed mid-way (SIGKILL) and resumed ends as an uninterrupted one (docs/study.md).
# Long for a sanitizer build: labelled slow, which the ASan pass of .ci/run leaves out. .ci/run
# runs the same script with an MPI build of quicksand under mpirun -np 2.
add_test(NAME study_resume
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_resume_test.sh $<TARGET_FILE:quicksand>
    ${CMAKE_CURRENT_SOURCE_DIR}/tiny_study.toml)
set_tests_properties(study_resume PROPERTIES TIMEOUT 900 LABELS slow)

# A density a seed cannot reach is left out of its runs, and the study and the report say so.
add_test(NAME study_left_out
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_left_out_test.sh $<TARGET_FILE:quicksand>
    ${CMAKE_CURRENT_SOURCE_DIR}/tiny_study.toml)
set_tests_properties(study_left_out PROPERTIES TIMEOUT 600 LABELS slow)

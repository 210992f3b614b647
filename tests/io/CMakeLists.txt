add_executable(qs_io_tests
  checkpoint_test.cpp
  particles_test.cpp
  scene_test.cpp
  writers_test.cpp
)
target_compile_definitions(qs_io_tests PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# cairo reads the PNG back (writers_test.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(QS_TEST_CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(qs_io_tests PRIVATE qs_io PkgConfig::QS_TEST_CAIRO GTest::gtest_main)
gtest_discover_tests(qs_io_tests DISCOVERY_TIMEOUT 60)

# libFuzzer targets (QS_FUZZ=ON, clang++ only), one per kind of file the program reads
# (docs/reliability.md). The whole build gets coverage instrumentation and AddressSanitizer; each
# target adds libFuzzer's main. .ci/run runs each briefly with the seeds of tests/fuzz/corpus/ and
# of files it makes.
foreach(target scene checkpoint particles sample_folder viewer)
  add_executable(qs_${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(qs_${target}_fuzz PRIVATE qs_io)
  target_link_options(qs_${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(qs_spec_fuzz spec_fuzz.cpp)
target_link_libraries(qs_spec_fuzz PRIVATE quicksand_app)
target_link_options(qs_spec_fuzz PRIVATE -fsanitize=fuzzer)

add_executable(qs_study_tables_fuzz study_tables_fuzz.cpp)
target_link_libraries(qs_study_tables_fuzz PRIVATE qs_study qs_analysis)
target_link_options(qs_study_tables_fuzz PRIVATE -fsanitize=fuzzer)

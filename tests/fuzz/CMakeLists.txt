# libFuzzer targets (QS_FUZZ=ON, clang++ only). The whole build gets coverage instrumentation and
# AddressSanitizer; the target adds libFuzzer's main.
add_executable(qs_scene_fuzz scene_fuzz.cpp)
target_link_libraries(qs_scene_fuzz PRIVATE qs_io)
target_link_options(qs_scene_fuzz PRIVATE -fsanitize=fuzzer)

add_executable(qs_checkpoint_fuzz checkpoint_fuzz.cpp)
target_link_libraries(qs_checkpoint_fuzz PRIVATE qs_io)
target_link_options(qs_checkpoint_fuzz PRIVATE -fsanitize=fuzzer)

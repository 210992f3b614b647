add_executable(qs_settle2d settle2d.cpp)
target_link_libraries(qs_settle2d PRIVATE qs_engine qs_io)
add_executable(qs_kernel_ab kernel_ab.cpp)
target_link_libraries(qs_kernel_ab PRIVATE qs_engine qs_io)
add_executable(qs_stream stream.cpp)
add_executable(qs_scaling scaling.cpp)
target_link_libraries(qs_scaling PRIVATE qs_engine qs_io)
add_executable(qs_penetration_ab penetration_ab.cpp)
target_link_libraries(qs_penetration_ab PRIVATE qs_experiments qs_io)
add_executable(qs_hold_ab hold_ab.cpp)
target_link_libraries(qs_hold_ab PRIVATE qs_experiments qs_io)
# Reliability: a long hold of a settled cohesive sample, and the memory of a large run
# (docs/reliability.md; bench/soak.sh, bench/memory.sh).
add_executable(qs_soak soak.cpp)
target_link_libraries(qs_soak PRIVATE qs_experiments qs_io)
# The workload (bench/workload.sh): a prepared sample held at fractions of its F_c.
add_executable(qs_hold hold.cpp)
target_link_libraries(qs_hold PRIVATE qs_experiments qs_io)

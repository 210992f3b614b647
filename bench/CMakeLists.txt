add_executable(qs_settle2d settle2d.cpp)
target_link_libraries(qs_settle2d PRIVATE qs_engine)

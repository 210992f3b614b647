# The quicksand command. Everything but main.cpp is a library, so that tests can link it.
add_library(quicksand_app
  args.cpp
  check_command.cpp
  help.cpp
  progress.cpp
  resume_command.cpp
  run_command.cpp
  runner.cpp
)
target_include_directories(quicksand_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quicksand_app PUBLIC qs_io)

add_executable(quicksand main.cpp)
target_link_libraries(quicksand PRIVATE quicksand_app)
# build/quicksand, where run.sh and the README expect it.
set_target_properties(quicksand PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

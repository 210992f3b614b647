# The quicksand command. Everything but main.cpp is a library, so that tests can link it.
add_library(quicksand_app
  args.cpp
  check_command.cpp
  folder_lock.cpp
  child_process.cpp
  data_dir.cpp
  experiment_command.cpp
  experiment_run.cpp
  experiment_spec.cpp
  experiment_state.cpp
  help.cpp
  progress.cpp
  resume_command.cpp
  run_command.cpp
  run_progress.cpp
  runner.cpp
  prepare_command.cpp
  prepare_spec.cpp
  study_command.cpp
  study_spec.cpp
  view_command.cpp
)
target_include_directories(quicksand_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(quicksand_app PUBLIC qs_io qs_study qs_analysis)
# The binary finds scripts/plot_study.py in share/quicksand/ beside itself (data_dir.h): the build
# folder gets a copy, kept up to date; `cmake --install` puts it under the prefix's share/.
set(QS_BUILD_DATA_DIR ${PROJECT_BINARY_DIR}/share/quicksand)
add_custom_command(OUTPUT ${QS_BUILD_DATA_DIR}/plot_study.py
  COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/scripts/plot_study.py
          ${QS_BUILD_DATA_DIR}/plot_study.py
  DEPENDS ${PROJECT_SOURCE_DIR}/scripts/plot_study.py)
add_custom_target(quicksand_data ALL DEPENDS ${QS_BUILD_DATA_DIR}/plot_study.py)

# The presets of `quicksand reproduce`, embedded from examples/.
file(READ ${PROJECT_SOURCE_DIR}/examples/study_quick.toml QS_PRESET_QUICK)
file(READ ${PROJECT_SOURCE_DIR}/examples/study_standard.toml QS_PRESET_STANDARD)
file(READ ${PROJECT_SOURCE_DIR}/examples/study_paper.toml QS_PRESET_PAPER)
configure_file(study_presets.h.in ${CMAKE_CURRENT_BINARY_DIR}/study_presets.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/examples/study_quick.toml
             ${PROJECT_SOURCE_DIR}/examples/study_standard.toml
             ${PROJECT_SOURCE_DIR}/examples/study_paper.toml)

add_executable(quicksand main.cpp)
target_link_libraries(quicksand PRIVATE quicksand_app)
add_dependencies(quicksand quicksand_data)
# build/quicksand, where run.sh and the README expect it.
set_target_properties(quicksand PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Fault injection on the built quicksand (docs/reliability.md): tests/faults/faults.py drives run,
# prepare, study and the experiments through kills, a full disk, hostile path names and a held
# lock. CI runs the kill harness in a reduced form (a few kills a command);
# bench/kill_anywhere.sh runs 50 a command. Each takes tens of seconds: labelled slow, which the ASan pass of .ci/run leaves out.
set(faults ${CMAKE_CURRENT_SOURCE_DIR}/faults.py)
set(faults_args --quicksand $<TARGET_FILE:quicksand> --source ${PROJECT_SOURCE_DIR})

foreach(spec "run:8" "prepare:5" "penetrate:5" "study:2")
  string(REPLACE ":" ";" parts ${spec})
  list(GET parts 0 command)
  list(GET parts 1 kills)
  add_test(NAME faults_kill_${command}
    COMMAND /usr/bin/python3 ${faults} kill ${faults_args} --commands ${command} --kills ${kills}
            --work ${CMAKE_CURRENT_BINARY_DIR}/kill_${command})
endforeach()
add_test(NAME faults_full_disk
  COMMAND /usr/bin/python3 ${faults} full-disk ${faults_args} --commands run,prepare,penetrate,study
          --work ${CMAKE_CURRENT_BINARY_DIR}/full_disk)
# Where no tmpfs can be mounted (not root), the harness says so and exits 77: reported as skipped.
set_tests_properties(faults_full_disk PROPERTIES SKIP_RETURN_CODE 77)
# Also reproduce, and qs_analyze on a runs table under hostile names (skipped without --analyze).
add_test(NAME faults_hostile_paths
  COMMAND /usr/bin/python3 ${faults} hostile-paths ${faults_args}
          --analyze $<TARGET_FILE:qs_analyze> --work ${CMAKE_CURRENT_BINARY_DIR}/hostile_paths)
add_test(NAME faults_lock
  COMMAND /usr/bin/python3 ${faults} lock ${faults_args} --work ${CMAKE_CURRENT_BINARY_DIR}/lock)
set_tests_properties(faults_kill_run faults_kill_prepare faults_kill_penetrate faults_kill_study
                     faults_full_disk faults_hostile_paths faults_lock
                     PROPERTIES LABELS "slow;faults" TIMEOUT 900)

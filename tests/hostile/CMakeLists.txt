# The adversarial suite (tests/hostile/run_hostile_suite.sh): hostile files for
# every reader and hostile output paths, fed to the plantkit commands with time
# and memory caps.
add_executable(make_hostile_inputs make_hostile_inputs.cc)
add_test(NAME hostile_inputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_hostile_suite.sh
          $<TARGET_FILE:plantkit> $<TARGET_FILE:make_hostile_inputs>
          ${CMAKE_CURRENT_BINARY_DIR}/work ${CMAKE_CURRENT_SOURCE_DIR}/../data)
set_tests_properties(hostile_inputs PROPERTIES TIMEOUT 1800)

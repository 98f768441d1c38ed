add_executable(harmoni_modes_tests
  mode_machine_test.cpp
  nav_mapping_test.cpp
  haptic_cue_test.cpp
  modes_config_test.cpp
  joint_trajectory_test.cpp
)
target_link_libraries(harmoni_modes_tests PRIVATE harmoni_test_support)
gtest_discover_tests(harmoni_modes_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

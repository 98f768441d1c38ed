# The YDLidar X4 (hal/ydlidar): the pure parser, assembler and binning against hand-built byte
# streams from the reference, and the driver against the emulator over a real pseudo-terminal
# and the robot's sensor source on it (not under qemu-user, where the reader threads and ptys hang like the other device tests).
add_executable(harmoni_ydlidar_tests ydlidar_parser_test.cpp ydlidar_scan_test.cpp)
target_link_libraries(harmoni_ydlidar_tests PRIVATE harmoni_test_support)
gtest_discover_tests(harmoni_ydlidar_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

if(NOT CMAKE_CROSSCOMPILING)
  add_executable(harmoni_ydlidar_pty_tests ydlidar_driver_test.cpp)
  target_link_libraries(harmoni_ydlidar_pty_tests PRIVATE harmoni_test_support harmoni_target)
  gtest_discover_tests(harmoni_ydlidar_pty_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 120)
endif()

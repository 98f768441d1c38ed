add_executable(harmoni_arm_tests haptic_laws_test.cpp drop_sequence_test.cpp)
target_link_libraries(harmoni_arm_tests PRIVATE harmoni_test_support)
gtest_discover_tests(harmoni_arm_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

if(HARMONI_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_controller bench_controller.cpp)
  target_link_libraries(bench_controller PRIVATE harmoni_firmware benchmark::benchmark)
endif()

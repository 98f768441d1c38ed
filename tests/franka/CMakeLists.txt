# The FCI adapter (hal/franka) and the libfranka stand-in, against the stand-in's simple bench.
# Only meaningful without a real libfranka (the bench is the stand-in's).
if(TARGET franka_standin_simple_bench)
  add_executable(harmoni_franka_tests
    mailbox_test.cpp
    standin_test.cpp
    franka_arm_test.cpp
    franka_hand_test.cpp)
  target_link_libraries(harmoni_franka_tests PRIVATE harmoni_franka franka_standin_simple_bench
    harmoni_test_support)
  gtest_discover_tests(harmoni_franka_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endif()

# The FCI loop's zero-allocation check replaces the allocator, as the sanitizers also do: native
# and aarch64 builds only.
if(TARGET franka_standin_simple_bench AND NOT HARMONI_SANITIZE)
  add_executable(harmoni_franka_alloc_tests franka_alloc_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/alloc_guard.cpp)
  target_link_libraries(harmoni_franka_alloc_tests PRIVATE harmoni_franka
    franka_standin_simple_bench harmoni_test_support)
  gtest_discover_tests(harmoni_franka_alloc_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

add_library(harmoni_test_support INTERFACE)
target_compile_definitions(harmoni_test_support INTERFACE
  HARMONI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(harmoni_test_support INTERFACE harmoni_hal GTest::gtest GTest::gtest_main)
if(CMAKE_CROSSCOMPILING)
  target_compile_definitions(harmoni_test_support INTERFACE HARMONI_UNDER_QEMU_USER=1)
endif()
if(HARMONI_SANITIZE)
  target_compile_definitions(harmoni_test_support INTERFACE HARMONI_SANITIZED=1)
endif()

# Unit and property tests of the core and the HAL's pure parts. Built natively, under
# ASan+UBSan, and for aarch64 (run through qemu-user by ctest).
add_executable(harmoni_unit_tests
  unit/fixed_containers_test.cpp
  unit/executive_test.cpp
  unit/params_test.cpp
  unit/param_pairs_test.cpp
  unit/log_format_test.cpp
  unit/torque_shaping_test.cpp
  unit/controller_test.cpp
  unit/leader_turn_test.cpp
  unit/operator_model_test.cpp
  unit/map_log_test.cpp
  unit/cycle_codec_test.cpp
  unit/determinism_test.cpp
  unit/hal_posix_test.cpp
  unit/file_io_test.cpp
  unit/frame_loop_test.cpp
  unit/frame_loop_link_test.cpp
  unit/robot_description_test.cpp
  unit/toml_fields_test.cpp
)
target_link_libraries(harmoni_unit_tests PRIVATE harmoni_test_support)
gtest_discover_tests(harmoni_unit_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# harmoni-fw --check (hal/target/bringup_check): fake /sys and /proc trees, loopback TCP, a pty,
# rtnetlink on lo, and the binary's exit statuses (not under qemu-user, which cannot start the
# aarch64 binary as a child).
add_executable(harmoni_bringup_tests unit/bringup_check_test.cpp)
target_link_libraries(harmoni_bringup_tests PRIVATE harmoni_test_support)
target_compile_definitions(harmoni_bringup_tests PRIVATE HARMONI_FW_BIN="$<TARGET_FILE:harmoni-fw>")
add_dependencies(harmoni_bringup_tests harmoni-fw)
gtest_discover_tests(harmoni_bringup_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# The zero-allocation check replaces the allocator, which the sanitizers also do: it runs in
# the native and aarch64 builds, not under ASan.
if(NOT HARMONI_SANITIZE)
  add_executable(harmoni_alloc_tests support/alloc_guard.cpp unit/zero_alloc_test.cpp)
  target_link_libraries(harmoni_alloc_tests PRIVATE harmoni_test_support)
  gtest_discover_tests(harmoni_alloc_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endif()

# HARMONI_SKIP_TEST_DIRS (a list) leaves suites out of a local build while they are rebuilt.
set(HARMONI_SKIP_TEST_DIRS "" CACHE STRING "Test folders to leave out of this build")
foreach(sub kin arm base nav loc modes host sim integration fuzz bench franka ydlidar vision)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt AND NOT sub IN_LIST HARMONI_SKIP_TEST_DIRS)
    add_subdirectory(${sub})
  endif()
endforeach()

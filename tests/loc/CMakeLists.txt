# Localisation: the particle filter and its distance field. Pure and single-threaded: runs
# natively, under ASan+UBSan and in the aarch64 build via qemu-user.
add_executable(harmoni_loc_tests particle_filter_test.cpp)
target_link_libraries(harmoni_loc_tests PRIVATE harmoni_test_support)
gtest_discover_tests(harmoni_loc_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300)

if(HARMONI_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_loc bench_loc.cpp)
  target_link_libraries(bench_loc PRIVATE harmoni_firmware benchmark::benchmark)
endif()

# Host link, parameter file and log decoder tests. The pure parts (frames, MAC, key files, the
# parameter file, the log-decoder mutation run) build everywhere, aarch64 included; the
# end-to-end tests spawn harmoni-fw and the harmoni CLI on loopback and need the host tools.
add_executable(harmoni_link_tests
  host_link_protocol_test.cpp
  param_file_test.cpp
  log_mutation_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_log_reader.cpp)
target_link_libraries(harmoni_link_tests PRIVATE harmoni_test_support)
gtest_discover_tests(harmoni_link_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

if(HARMONI_BUILD_HOST)
  add_executable(harmoni_host_e2e_tests host_e2e_test.cpp host_tools_test.cpp cli_args_test.cpp
                                        e2e_util.cpp)
  find_package(nlohmann_json CONFIG REQUIRED)
  target_link_libraries(harmoni_host_e2e_tests PRIVATE harmoni_test_support
                                                       nlohmann_json::nlohmann_json)
  target_compile_definitions(harmoni_host_e2e_tests PRIVATE
    HARMONI_FW_BIN="$<TARGET_FILE:harmoni-fw>" HARMONI_CLI_BIN="$<TARGET_FILE:harmoni>")
  find_program(HARMONI_CHROMIUM NAMES chromium chromium-browser)
  if(HARMONI_CHROMIUM)
    target_compile_definitions(harmoni_host_e2e_tests PRIVATE
      HARMONI_CHROMIUM="${HARMONI_CHROMIUM}")
  endif()
  add_dependencies(harmoni_host_e2e_tests harmoni-fw harmoni)
  if(HARMONI_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 under ASan warns inside <regex> (std::function "may be used uninitialized"): a
    # false positive in the standard library, not in these files.
    set_source_files_properties(host_e2e_test.cpp host_tools_test.cpp
      PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
  endif()
  # The host-link load test counts overruns, so it runs alone: no other ctest job shares the two
  # cores with it.
  gtest_discover_tests(harmoni_host_e2e_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "-*TwoThousandStatusRequests*" PROPERTIES TIMEOUT 60)
  gtest_discover_tests(harmoni_host_e2e_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "*TwoThousandStatusRequests*" PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)
endif()

# libFuzzer build of tests/fuzz/fuzz_log_reader.cpp with clang (not part of `all`):
#   cmake --build BUILD --target fuzz_log_reader && BUILD/bin/fuzz_log_reader -max_total_time=60
find_program(HARMONI_CLANGXX NAMES clang++ clang++-14)
if(HARMONI_CLANGXX AND NOT CMAKE_CROSSCOMPILING)
  set(_fuzz_src
    ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_log_reader.cpp
    ${PROJECT_SOURCE_DIR}/firmware/core/log_reader.cpp
    ${PROJECT_SOURCE_DIR}/firmware/core/log_format.cpp
    ${PROJECT_SOURCE_DIR}/firmware/core/params.cpp
    ${PROJECT_SOURCE_DIR}/firmware/core/crc32.cpp)
  add_custom_target(fuzz_log_reader
    COMMAND ${HARMONI_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
            -I${PROJECT_SOURCE_DIR} ${_fuzz_src} -o ${CMAKE_BINARY_DIR}/bin/fuzz_log_reader
    DEPENDS ${_fuzz_src}
    COMMENT "libFuzzer target bin/fuzz_log_reader"
    VERBATIM)
endif()

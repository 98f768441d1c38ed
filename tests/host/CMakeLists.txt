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
  # Pure parts of the CLI on their own: the report's SVG plotting kit, the parameter files,
  # ctl watch's lines.
  add_executable(harmoni_host_cli_tests svg_plot_test.cpp param_toml_test.cpp ctl_watch_test.cpp
    ${PROJECT_SOURCE_DIR}/host/cli/svg_plot.cpp ${PROJECT_SOURCE_DIR}/host/cli/param_toml.cpp
    ${PROJECT_SOURCE_DIR}/host/cli/ctl_watch.cpp)
  find_package(nlohmann_json CONFIG REQUIRED)
  target_link_libraries(harmoni_host_cli_tests PRIVATE harmoni_test_support
                                                       nlohmann_json::nlohmann_json)
  gtest_discover_tests(harmoni_host_cli_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

  add_executable(harmoni_host_e2e_tests host_e2e_test.cpp host_tools_test.cpp cli_args_test.cpp
                                        host_link_abuse_test.cpp bad_input_test.cpp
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
    set_source_files_properties(host_e2e_test.cpp host_tools_test.cpp host_link_abuse_test.cpp
                                bad_input_test.cpp
      PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
  endif()
  # The host-link load test counts overruns, so it runs alone: no other ctest job shares the two
  # cores with it.
  gtest_discover_tests(harmoni_host_e2e_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "-*TwoThousandStatusRequests*" PROPERTIES TIMEOUT 60)
  gtest_discover_tests(harmoni_host_e2e_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    TEST_FILTER "*TwoThousandStatusRequests*" PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)
endif()

# libFuzzer targets (clang only: Debian packages clang and libclang-rt-14-dev). The project
# builds with g++, so the fuzzer is compiled by clang++ directly from the pure sources it needs;
# without clang++ (or in the cross build) it is skipped. A short smoke run is a ctest; the full
# run is `build/<dir>/bin/fuzz_hunter_decode -runs=1000000`.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_program(HARMONI_CLANGXX NAMES clang++ clang++-14)
if(NOT HARMONI_CLANGXX)
  message(STATUS "fuzz: clang++ not found, fuzz targets skipped (apt install clang libclang-rt-14-dev)")
  return()
endif()

# libFuzzer's runtime is a separate package: probe once.
set(_probe ${CMAKE_CURRENT_BINARY_DIR}/probe_fuzzer.cpp)
file(WRITE ${_probe} "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
execute_process(COMMAND ${HARMONI_CLANGXX} -fsanitize=fuzzer ${_probe} -o ${CMAKE_CURRENT_BINARY_DIR}/probe_fuzzer
  RESULT_VARIABLE _probe_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _probe_rc EQUAL 0)
  message(STATUS "fuzz: ${HARMONI_CLANGXX} cannot link libFuzzer, fuzz targets skipped (apt install libclang-rt-14-dev)")
  return()
endif()

set(_src ${PROJECT_SOURCE_DIR})
set(_fuzz_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_hunter_decode.cpp
  ${_src}/firmware/base/hunter_codec.cpp
  ${_src}/firmware/base/hunter_frames.cpp
  ${_src}/firmware/base/ackermann.cpp
  ${_src}/firmware/base/base_supervisor.cpp
  ${_src}/firmware/core/params.cpp
  ${_src}/firmware/core/crc32.cpp
  ${_src}/firmware/core/panic.cpp)
file(GLOB _fuzz_headers ${_src}/firmware/base/*.hpp ${_src}/firmware/core/*.hpp
  ${_src}/firmware/core/param_list.inc)
set(_fuzz_bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/fuzz_hunter_decode)
add_custom_command(OUTPUT ${_fuzz_bin}
  COMMAND ${HARMONI_CLANGXX} -std=c++17 -O1 -g -fno-exceptions -fno-rtti -ffp-contract=off
          -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
          -I${_src} ${_fuzz_sources} -o ${_fuzz_bin}
  DEPENDS ${_fuzz_sources} ${_fuzz_headers}
  COMMENT "Building the libFuzzer target fuzz_hunter_decode with clang++"
  VERBATIM)
add_custom_target(fuzz_hunter_decode ALL DEPENDS ${_fuzz_bin})
add_test(NAME fuzz_hunter_decode_smoke COMMAND ${_fuzz_bin} -runs=100000 -seed=1 -max_len=600)

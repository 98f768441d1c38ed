# libFuzzer targets (clang only: Debian packages clang and libclang-rt-14-dev). The project
# builds with g++, so the fuzzer is compiled by clang++ directly from the pure sources it needs;
# without clang++ (or in the cross build) it is skipped. A short smoke run is a ctest; the full
# runs are in `toolchain/dev.sh test-extended` (FUZZ_SECONDS each).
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
file(GLOB _fuzz_headers ${_src}/firmware/base/*.hpp ${_src}/firmware/core/*.hpp
  ${_src}/firmware/core/param_list.inc)
# harmoni_fuzz_target(NAME SMOKE_ARGS SOURCES...): bin/NAME from tests/fuzz/NAME.cpp and the pure
# firmware sources it needs, with the core's flags, and a short smoke run as a ctest. The long
# runs are in `toolchain/dev.sh test-extended`.
function(harmoni_fuzz_target name smoke_args)
  set(_sources ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  foreach(s ${ARGN})
    list(APPEND _sources ${_src}/${s})
  endforeach()
  set(_bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name})
  add_custom_command(OUTPUT ${_bin}
    COMMAND ${HARMONI_CLANGXX} -std=c++17 -O1 -g -fno-exceptions -fno-rtti -ffp-contract=off
            -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
            -I${_src} ${_sources} -o ${_bin}
    DEPENDS ${_sources} ${_fuzz_headers}
    COMMENT "Building the libFuzzer target ${name} with clang++"
    VERBATIM)
  add_custom_target(${name} ALL DEPENDS ${_bin})
  separate_arguments(_smoke UNIX_COMMAND "${smoke_args}")
  add_test(NAME ${name}_smoke COMMAND ${_bin} ${_smoke})
endfunction()

harmoni_fuzz_target(fuzz_hunter_decode "-runs=100000 -seed=1 -max_len=600"
  firmware/base/hunter_codec.cpp firmware/base/hunter_frames.cpp firmware/base/ackermann.cpp
  firmware/base/base_supervisor.cpp firmware/core/params.cpp firmware/core/crc32.cpp
  firmware/core/panic.cpp)
harmoni_fuzz_target(fuzz_log_reader "-runs=20000 -seed=1 -max_len=4096"
  firmware/core/log_reader.cpp firmware/core/log_format.cpp firmware/core/params.cpp
  firmware/core/crc32.cpp firmware/core/panic.cpp)

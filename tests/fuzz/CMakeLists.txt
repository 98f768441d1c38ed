# libFuzzer targets (clang only: Debian packages clang and libclang-rt-14-dev). The project
# builds with g++, so the fuzzer is compiled by clang++ directly from the sources it needs;
# without clang++ (or in the cross build) it is skipped. A short smoke run is a ctest; the full
# runs are in `toolchain/dev.sh test-extended` (FUZZ_SECONDS each).
#
# Every target also gets a bounded mutation test in the default suite, built by the project's
# compiler without -fsanitize=fuzzer (so it runs in the release and ASan builds): the target's
# seed (fuzz_seeds.cpp, made by this build's own writers) mutated a few thousand times by a
# fixed-seed generator through the same LLVMFuzzerTestOneInput (mutation_main.cpp).
if(CMAKE_CROSSCOMPILING)
  return()
endif()

if(HARMONI_BUILD_HOST)
  add_library(harmoni_fuzz_seeds STATIC fuzz_seeds.cpp ${PROJECT_SOURCE_DIR}/host/cli/param_toml.cpp)
  target_link_libraries(harmoni_fuzz_seeds PUBLIC harmoni_hal)
  target_compile_definitions(harmoni_fuzz_seeds PUBLIC HARMONI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # harmoni-fuzz-seeds DIR: the libFuzzer corpora for toolchain/dev.sh test-extended.
  add_executable(harmoni-fuzz-seeds fuzz_seeds_main.cpp)
  target_link_libraries(harmoni-fuzz-seeds PRIVATE harmoni_fuzz_seeds)
  set(HARMONI_MUTATION_RUNS 4000 CACHE STRING "Mutations per fuzz target in the default suite")
  foreach(t fuzz_host_link fuzz_trace_reader fuzz_param_file fuzz_param_toml fuzz_scenario
            fuzz_map_loader fuzz_robot_file fuzz_ydlidar_parser)
    add_executable(mutate_${t} mutation_main.cpp ${t}.cpp)
    target_link_libraries(mutate_${t} PRIVATE harmoni_fuzz_seeds)
    target_compile_definitions(mutate_${t} PRIVATE HARMONI_FUZZ_TARGET="${t}")
    add_test(NAME ${t}_mutation COMMAND mutate_${t} ${HARMONI_MUTATION_RUNS} 1)
    set_tests_properties(${t}_mutation PROPERTIES TIMEOUT 300)
  endforeach()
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

# Decoders on the host side (hal/, host/): exceptions on (toml++ and the standard library use
# them), toml++ compiled in header-only mode so the fuzzer sees its parser too, libsodium for the
# host link's MAC.
function(harmoni_host_fuzz_target name smoke_args)
  set(_sources ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  set(_objects)
  set(_core_commands)
  set(_flags -std=c++17 -O1 -g -ffp-contract=off -fno-sanitize-recover=all -I${_src})
  foreach(s ${ARGN})
    if(s MATCHES "^firmware/")
      # The core's own rules (DESIGN §3): no exceptions, no RTTI; compiled apart, linked in.
      string(REPLACE "/" "_" _o ${name}_${s})
      set(_o ${CMAKE_CURRENT_BINARY_DIR}/${_o}.o)
      list(APPEND _objects ${_o})
      list(APPEND _core_commands COMMAND ${HARMONI_CLANGXX} ${_flags} -fno-exceptions -fno-rtti
           -fsanitize=fuzzer-no-link,address,undefined -c ${_src}/${s} -o ${_o})
    endif()
    list(APPEND _deps ${_src}/${s})
    if(NOT s MATCHES "^firmware/")
      list(APPEND _sources ${_src}/${s})
    endif()
  endforeach()
  set(_bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name})
  add_custom_command(OUTPUT ${_bin}
    ${_core_commands}
    COMMAND ${HARMONI_CLANGXX} ${_flags} -DTOML_HEADER_ONLY=1 -DTOML_EXCEPTIONS=1
            -fsanitize=fuzzer,address,undefined ${_sources} ${_objects} -lsodium -o ${_bin}
    DEPENDS ${_sources} ${_deps} ${_fuzz_headers}
    COMMENT "Building the libFuzzer target ${name} with clang++"
    VERBATIM)
  add_custom_target(${name} ALL DEPENDS ${_bin})
  if(smoke_args STREQUAL "")
    return()
  endif()
  separate_arguments(_smoke UNIX_COMMAND "${smoke_args}")
  add_test(NAME ${name}_smoke COMMAND ${_bin} ${_smoke})
endfunction()

# The three TOML readers go through hal/common/toml_fields.hpp toml_text_check, which refuses
# what toml++ 3.3.0 (Debian 12's) would meet with TOML_UNREACHABLE or a broken
# TOML_ASSERT_ASSUME (undefined behaviour in its release build; the fuzzer found them within
# seconds before the check walked the text as toml++ does). Their smoke runs are as bounded as
# the others'.
set(_core_min firmware/core/params.cpp firmware/core/crc32.cpp firmware/core/panic.cpp)
harmoni_host_fuzz_target(fuzz_host_link "-runs=20000 -seed=1 -max_len=1500"
  hal/posix/host_link_protocol.cpp hal/posix/host_link_key.cpp firmware/core/crc32.cpp)
harmoni_host_fuzz_target(fuzz_trace_reader "-runs=5000 -seed=1 -max_len=4096 -malloc_limit_mb=512"
  hal/loop/trace_file.cpp hal/common/atomic_file.cpp hal/common/read_file.cpp
  firmware/app/cycle_codec.cpp ${_core_min})
harmoni_host_fuzz_target(fuzz_param_file "-runs=5000 -seed=1 -max_len=40000"
  hal/posix/param_file.cpp hal/common/read_file.cpp ${_core_min})
harmoni_host_fuzz_target(fuzz_param_toml "-runs=20000 -seed=1 -max_len=4096"
  host/cli/param_toml.cpp hal/common/toml_fields.cpp hal/common/toml_text_check.cpp
  hal/common/read_file.cpp ${_core_min})
harmoni_host_fuzz_target(fuzz_scenario "-runs=20000 -seed=1 -max_len=4096"
  hal/sim/scenario.cpp hal/common/toml_fields.cpp hal/common/toml_text_check.cpp
  hal/common/read_file.cpp)
harmoni_host_fuzz_target(fuzz_ydlidar_parser "-runs=50000 -seed=1 -max_len=4096"
  hal/ydlidar/ydlidar_protocol.cpp hal/ydlidar/ydlidar_scan.cpp)
harmoni_host_fuzz_target(fuzz_map_loader "-runs=5000 -seed=1 -max_len=4096"
  hal/sim/map_loader.cpp firmware/nav/nav_types.cpp hal/common/read_file.cpp)
harmoni_host_fuzz_target(fuzz_robot_file "-runs=20000 -seed=1 -max_len=4096"
  hal/robot/robot_description.cpp hal/robot/robot_fields.cpp hal/common/toml_fields.cpp
  hal/common/toml_text_check.cpp
  hal/common/read_file.cpp
  ${_core_min})

cmake_minimum_required(VERSION 3.22)
project(harmoni VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Host tools need urdfdom, KDL, MuJoCo...; the cross build carries the firmware, the target
# binary and their tests only.
if(CMAKE_CROSSCOMPILING)
  set(_host_default OFF)
else()
  set(_host_default ON)
endif()
option(HARMONI_BUILD_HOST "Build host tools (codegen, harmoni CLI, simulator)" ${_host_default})
option(HARMONI_BUILD_TESTS "Build the test suites" ON)
option(HARMONI_BUILD_BENCH "Build Google Benchmark suites" ${_host_default})
option(HARMONI_SANITIZE "Build with ASan+UBSan" OFF)
# Vision (hal/vision: ArUco marker detection, the simulator's rendered camera, camera
# calibration) needs OpenCV 4 with the contrib aruco module (Debian: libopencv-dev and
# libopencv-contrib-dev, a large package set). On by default when it is found; host side only,
# the firmware never includes it.
if(HARMONI_BUILD_HOST)
  find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs calib3d aruco)
endif()
if(OpenCV_FOUND)
  set(_vision_default ON)
else()
  set(_vision_default OFF)
endif()
option(HARMONI_VISION "Build marker detection from camera images (OpenCV 4 + aruco)"
       ${_vision_default})
if(HARMONI_VISION AND NOT HARMONI_BUILD_HOST)
  message(FATAL_ERROR "HARMONI_VISION needs the host build (HARMONI_BUILD_HOST=ON)")
endif()
if(HARMONI_VISION AND NOT OpenCV_FOUND)
  message(FATAL_ERROR "HARMONI_VISION is ON but OpenCV 4 with the aruco module was not found: "
    "install libopencv-dev libopencv-contrib-dev (toolchain/dev.sh deps) or configure with "
    "-DHARMONI_VISION=OFF")
endif()

include(toolchain/flags.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(generated)
add_subdirectory(firmware)
add_subdirectory(hal)
if(HARMONI_BUILD_HOST)
  add_subdirectory(host)
endif()
if(HARMONI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

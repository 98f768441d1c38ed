# The world behind interfaces: one folder per backend (DESIGN §4). Backends that need only the
# C++ library and Linux headers form harmoni_hal (built natively and for aarch64); the MuJoCo
# plant, which needs host packages, lives in hal/sim/mujoco/ and is built with the host tools.
file(GLOB HARMONI_HAL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/loop/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/replay/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robot/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/posix/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/socketcan/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/target/bringup_*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ydlidar/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
list(FILTER HARMONI_HAL_SOURCES EXCLUDE REGEX ".*_main\\.cpp$")
add_library(harmoni_hal STATIC ${HARMONI_HAL_SOURCES})
target_include_directories(harmoni_hal PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(harmoni_hal PUBLIC harmoni_firmware harmoni_flags Threads::Threads)
# libsodium (libsodium-dev; libsodium-dev:arm64 for the cross build): crypto_auth for the host
# link's authenticated commands (posix/host_link_key.cpp).
find_library(SODIUM_LIBRARY NAMES sodium REQUIRED)
find_path(SODIUM_INCLUDE_DIR sodium.h REQUIRED)
target_include_directories(harmoni_hal PRIVATE ${SODIUM_INCLUDE_DIR})
target_link_libraries(harmoni_hal PUBLIC ${SODIUM_LIBRARY})
# toml++ (libtomlplusplus-dev; libtomlplusplus-dev:arm64 for the cross build): the robot file
# (robot/robot_description.cpp), scenario files (sim/scenario.cpp) and `harmoni ctl` parameter
# files, through common/toml_fields.hpp. Debian ships it as a shared library with a CMake config
# in /usr/lib/<arch>/cmake/tomlplusplus; the aarch64 toolchain file's CMAKE_LIBRARY_ARCHITECTURE
# picks the arm64 one.
find_package(tomlplusplus 3.3 REQUIRED CONFIG)
target_link_libraries(harmoni_hal PUBLIC tomlplusplus::tomlplusplus)

# Command-line parsing (posix/cli_args.hpp) for harmoni-fw and the harmoni CLI: CLI11
# (libcli11-dev), header-only and arch-independent, so the aarch64 build uses the same headers.
find_package(CLI11 CONFIG REQUIRED)
add_library(harmoni_cli_args INTERFACE)
target_link_libraries(harmoni_cli_args INTERFACE harmoni_hal CLI11::CLI11)

# The target binary: the firmware on the posix HAL.
add_executable(harmoni-fw posix/harmoni_fw_main.cpp)
target_link_libraries(harmoni-fw PRIVATE harmoni_hal harmoni_cli_args)
# Vision (hal/vision, HARMONI_VISION): the marker detector, the calibration file, the
# simulator's rendered camera. OpenCV stays behind this library's headers. Only core, imgproc,
# calib3d and aruco (about 25 shared libraries): the `harmoni` CLI links this, and it also runs
# hunter-emu and ctl on the target.
if(HARMONI_VISION)
  # V4L2 capture and the robot's camera marker source are here too: MJPG frames are decoded by
  # libjpeg (libjpeg62-turbo-dev, one small library), not imgcodecs, so harmoni-fw can link it.
  find_package(JPEG REQUIRED)
  add_library(harmoni_vision STATIC vision/marker_detector.cpp vision/camera_calibration.cpp
    vision/scene_render.cpp vision/sim_camera.cpp vision/jpeg_grey.cpp vision/v4l2_capture.cpp
    vision/marker_camera.cpp)
  target_include_directories(harmoni_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(harmoni_vision PUBLIC harmoni_hal
    PRIVATE opencv_core opencv_imgproc opencv_calib3d opencv_aruco JPEG::JPEG harmoni_flags)
  target_compile_definitions(harmoni_vision PUBLIC HARMONI_VISION=1)
  # Image files (imgcodecs): calibration from image files. imgcodecs pulls in GDAL, HDF5,
  # Poppler and ~130 more shared libraries, so it is kept out of `harmoni` and harmoni-fw and
  # linked only by harmoni-camera (host/camera): loading and locking those at start cost the
  # 1 kHz executive ~190 ms in the UML HIL run (hal/posix/rt_runner.cpp).
  add_library(harmoni_vision_io STATIC vision/calibrate.cpp)
  target_include_directories(harmoni_vision_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(harmoni_vision_io PUBLIC harmoni_vision
    PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d harmoni_flags)
endif()
if(HARMONI_BUILD_HOST)
  add_subdirectory(sim/mujoco)
  add_subdirectory(sim/runner)
endif()

# The arms and the Hand over FCI (hal/franka, DESIGN §4): libfranka 0.9.x, the last line for the
# Panda. Debian packages no libfranka: without one the adapter builds against the stand-in under
# tests/franka_standin (same API subset, a bench behind it), added here so that it exists with
# HARMONI_BUILD_TESTS=OFF as well. Not in the harmoni_hal glob: only what drives real arms links it.
find_package(Franka 0.9 QUIET)
if(Franka_FOUND AND Franka_VERSION VERSION_GREATER_EQUAL 0.10)
  message(FATAL_ERROR "libfranka ${Franka_VERSION} was found, but the Panda needs libfranka 0.9.x "
    "(0.10 and later are for the FR3). Install 0.9.2 or point Franka_DIR at it.")
endif()
if(NOT Franka_FOUND)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/franka_standin
                   ${CMAKE_BINARY_DIR}/franka_standin)
  set(HARMONI_FRANKA_STANDIN ON CACHE INTERNAL "hal/franka builds against the libfranka stand-in")
else()
  set(HARMONI_FRANKA_STANDIN OFF CACHE INTERNAL "hal/franka builds against the real libfranka")
endif()
add_library(harmoni_franka STATIC franka/franka_arm.cpp franka/franka_hand.cpp)
target_include_directories(harmoni_franka PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(harmoni_franka PUBLIC harmoni_firmware Franka::Franka Threads::Threads
  PRIVATE harmoni_flags)
if(HARMONI_FRANKA_STANDIN)
  # For the hardware-in-the-loop wiring only (it installs a bench); the adapter does not look.
  target_compile_definitions(harmoni_franka INTERFACE HARMONI_FRANKA_STANDIN=1)
endif()
# The MuJoCo bench behind the stand-in (the hardware-in-the-loop run): host build, stand-in only.
if(HARMONI_BUILD_HOST AND HARMONI_FRANKA_STANDIN)
  add_subdirectory(sim/bench)
endif()

# The robot backend (hal/target: TargetWorld and harmoni-fw --robot): the arms over hal/franka,
# the Hunter over SocketCAN. Built on the stand-in in a host build, it also takes the MuJoCo
# bench for the hardware-in-the-loop run.
add_library(harmoni_target STATIC target/target_world.cpp target/robot_run.cpp
  target/lidar_sensors.cpp)
target_link_libraries(harmoni_target PUBLIC harmoni_hal harmoni_franka PRIVATE harmoni_flags)
# The eye-in-hand camera's marker source (target/robot_camera.cpp over hal/vision/marker_camera)
# when vision is built; without it harmoni-fw --robot runs with no camera and says so. (The
# hardware-in-the-loop build, on the stand-in, takes its marker from the bench instead.)
add_library(harmoni_robot_camera STATIC target/robot_camera.cpp)
target_link_libraries(harmoni_robot_camera PUBLIC harmoni_hal PRIVATE harmoni_flags)
if(TARGET harmoni_vision)
  target_link_libraries(harmoni_robot_camera PRIVATE harmoni_vision)
endif()
target_link_libraries(harmoni_target PRIVATE harmoni_robot_camera)
if(TARGET harmoni_sim_bench)
  target_link_libraries(harmoni_target PRIVATE harmoni_sim_bench)
  target_compile_definitions(harmoni_target PRIVATE HARMONI_HIL_BENCH=1)
endif()
target_link_libraries(harmoni-fw PRIVATE harmoni_target)

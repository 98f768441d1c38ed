# Marker detection from images (hal/vision, issue 14): only with the vision build.
if(TARGET harmoni_vision)
  add_executable(harmoni_vision_tests marker_detector_test.cpp camera_calibration_test.cpp
    calibrate_test.cpp charuco_calibrate_test.cpp v4l2_capture_test.cpp marker_camera_test.cpp)
  target_link_libraries(harmoni_vision_tests PRIVATE harmoni_vision_io harmoni_target
    harmoni_robot_camera harmoni_test_support ${OpenCV_LIBS})
  target_include_directories(harmoni_vision_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(harmoni_vision_tests PRIVATE HARMONI_BIN="$<TARGET_FILE:harmoni>")
  add_dependencies(harmoni_vision_tests harmoni harmoni-camera)
  gtest_discover_tests(harmoni_vision_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
  # `harmoni` runs hunter-emu and ctl on the target: it must not load imgcodecs' ~140 libraries
  # (GDAL, HDF5, ...); only harmoni-camera does. Fails if a change links it back in.
  add_test(NAME harmoni_cli_links_no_imgcodecs
    COMMAND sh -c "l=$(ldd \"$1\") || exit 2; ! printf '%s' \"$l\" | grep -q imgcodecs"
      sh $<TARGET_FILE:harmoni>)
  # harmoni-fw (the robot's executive, with the camera marker source when it drives real arms)
  # neither: its MJPG frames go through libjpeg. The host build's harmoni-fw is the
  # hardware-in-the-loop one without the camera, so the camera's code is also checked on its own
  # (robot_camera_probe builds and opens the robot file's camera, as harmoni-fw --robot does).
  add_test(NAME harmoni_fw_links_no_imgcodecs
    COMMAND sh -c "l=$(ldd \"$1\") || exit 2; ! printf '%s' \"$l\" | grep -q imgcodecs"
      sh $<TARGET_FILE:harmoni-fw>)
  add_executable(robot_camera_probe robot_camera_probe.cpp)
  target_link_libraries(robot_camera_probe PRIVATE harmoni_robot_camera harmoni_flags)
  add_test(NAME robot_camera_links_no_imgcodecs
    COMMAND sh -c "l=$(ldd \"$1\") || exit 2; printf '%s' \"$l\" | grep -q libjpeg && \
      printf '%s' \"$l\" | grep -q opencv_aruco && ! printf '%s' \"$l\" | grep -q imgcodecs"
      sh $<TARGET_FILE:robot_camera_probe>)
  add_test(NAME robot_camera_probe_says_the_camera_is_missing
    COMMAND robot_camera_probe /dev/video-harmoni-none)
  set_tests_properties(robot_camera_probe_says_the_camera_is_missing PROPERTIES
    PASS_REGULAR_EXPRESSION
    "camera: /dev/video-harmoni-none: No such file or directory \\(is the camera plugged in\\?\\)")
  add_test(NAME harmoni_camera_links_imgcodecs
    COMMAND sh -c "l=$(ldd \"$1\") || exit 2; printf '%s' \"$l\" | grep -q imgcodecs"
      sh $<TARGET_FILE:harmoni-camera>)
endif()
if(TARGET harmoni_vision AND HARMONI_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_vision bench_vision.cpp)
  # imgcodecs only to make the MJPG frames and for imdecode's figure next to libjpeg's.
  target_link_libraries(bench_vision PRIVATE harmoni_vision benchmark::benchmark ${OpenCV_LIBS})
  target_include_directories(bench_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
if(TARGET harmoni_vision)
  add_executable(vision_accuracy vision_accuracy.cpp)
  target_link_libraries(vision_accuracy PRIVATE harmoni_vision)
endif()

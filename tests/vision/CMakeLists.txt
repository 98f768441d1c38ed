# Marker detection from images (hal/vision, issue 14): only with the vision build.
if(TARGET harmoni_vision)
  add_executable(harmoni_vision_tests marker_detector_test.cpp camera_calibration_test.cpp
    calibrate_test.cpp charuco_calibrate_test.cpp v4l2_capture_test.cpp)
  target_link_libraries(harmoni_vision_tests PRIVATE harmoni_vision_io harmoni_test_support
    ${OpenCV_LIBS})
  target_include_directories(harmoni_vision_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(harmoni_vision_tests PRIVATE HARMONI_BIN="$<TARGET_FILE:harmoni>")
  add_dependencies(harmoni_vision_tests harmoni harmoni-camera)
  gtest_discover_tests(harmoni_vision_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
  # `harmoni` runs hunter-emu and ctl on the target: it must not load imgcodecs' ~140 libraries
  # (GDAL, HDF5, ...); only harmoni-camera does. Fails if a change links it back in.
  add_test(NAME harmoni_cli_links_no_imgcodecs
    COMMAND sh -c "l=$(ldd \"$1\") || exit 2; ! printf '%s' \"$l\" | grep -q imgcodecs"
      sh $<TARGET_FILE:harmoni>)
  add_test(NAME harmoni_camera_links_imgcodecs
    COMMAND sh -c "l=$(ldd \"$1\") || exit 2; printf '%s' \"$l\" | grep -q imgcodecs"
      sh $<TARGET_FILE:harmoni-camera>)
endif()
if(TARGET harmoni_vision AND HARMONI_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_vision bench_vision.cpp)
  target_link_libraries(bench_vision PRIVATE harmoni_vision benchmark::benchmark)
endif()
if(TARGET harmoni_vision)
  add_executable(vision_accuracy vision_accuracy.cpp)
  target_link_libraries(vision_accuracy PRIVATE harmoni_vision)
endif()

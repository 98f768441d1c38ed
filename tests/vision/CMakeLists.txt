# Marker detection from images (hal/vision, issue 14): only with the vision build.
if(TARGET harmoni_vision)
  add_executable(harmoni_vision_tests marker_detector_test.cpp camera_calibration_test.cpp)
  target_link_libraries(harmoni_vision_tests PRIVATE harmoni_vision harmoni_test_support)
  gtest_discover_tests(harmoni_vision_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endif()

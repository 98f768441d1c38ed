# harmoni-camera: the vision build's image tools (`harmoni camera ...` runs it). Links OpenCV's
# imgcodecs through harmoni_vision_io, which `harmoni` itself must not (see hal/CMakeLists.txt).
add_executable(harmoni-camera main.cpp)
target_link_libraries(harmoni-camera PRIVATE harmoni_vision_io harmoni_cli_args harmoni_flags)
# `harmoni camera` finds it next to itself.
add_dependencies(harmoni harmoni-camera)

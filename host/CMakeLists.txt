# Host tools: the code generator, the `harmoni` CLI and harmoni-camera (the vision build's image
# tools, which `harmoni camera` runs). Not part of the cross build.
add_subdirectory(cli)
if(HARMONI_VISION)
  add_subdirectory(camera)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/codegen/CMakeLists.txt)
  add_subdirectory(codegen)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dbcgen/CMakeLists.txt)
  add_subdirectory(dbcgen)
endif()

# The controller core: pure C++17, fixed memory, no OS calls, no exceptions (DESIGN §3).
# One folder per module; every .cpp in them belongs to the core.
file(GLOB HARMONI_FIRMWARE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/arm/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/base/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/nav/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/modes/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/loc/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_library(harmoni_firmware STATIC ${HARMONI_FIRMWARE_SOURCES})
target_include_directories(harmoni_firmware PUBLIC ${PROJECT_SOURCE_DIR})
# libccd (Debian libccd-dev, and libccd-dev:arm64 for the cross build): convex collision of the
# base footprint in firmware/nav; only its allocation-free GJK/MPR calls are used.
find_package(ccd REQUIRED CONFIG)
# -fno-exceptions -fno-rtti apply to the core alone (PRIVATE); the host tools and tests that link
# it keep exceptions and get only the shared determinism flags.
target_link_libraries(harmoni_firmware PRIVATE harmoni_fw_flags
                      PUBLIC harmoni_flags harmoni_generated Eigen3::Eigen ccd)

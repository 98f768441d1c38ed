# The libfranka 0.9.2 stand-in (used when find_package(Franka 0.9) finds nothing, i.e. on every
# Debian host): the subset of the API hal/franka uses, implemented against a bench
# (include/franka_standin/bench.h). Pure C++17 and Threads, so it builds for aarch64 and under
# ASan. Added from hal/CMakeLists.txt, so it exists with HARMONI_BUILD_TESTS=OFF too.
find_package(Threads REQUIRED)

add_library(franka_standin STATIC
  src/errors.cpp
  src/bench_registry.cpp
  src/robot.cpp
  src/control_loop.cpp
  src/gripper.cpp
  # Always compiled: the static_asserts on the 0.9.2 signatures (it adds no code).
  signature_check.cpp)
target_include_directories(franka_standin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(franka_standin PUBLIC Threads::Threads PRIVATE harmoni_flags)
# The name a real libfranka's CMake package exports.
add_library(Franka::Franka ALIAS franka_standin)

# The unit tests' bench (per-joint damped integrators, a Hand with blocking calls).
add_library(franka_standin_simple_bench STATIC simple_bench.cpp)
target_include_directories(franka_standin_simple_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(franka_standin_simple_bench PUBLIC franka_standin PRIVATE harmoni_flags)

# The MuJoCo plant (hal/sim/mujoco): the MJCF against the URDF and the generated kinematics, FCI
# semantics, the gripper and the object, the base mount, load errors, collision counting.
if(NOT HARMONI_BUILD_HOST)
  return()
endif()

add_executable(harmoni_sim_tests mjcf_agreement_test.cpp arm_plant_test.cpp gripper_test.cpp)
target_link_libraries(harmoni_sim_tests PRIVATE harmoni_test_support harmoni_sim_mujoco)
gtest_discover_tests(harmoni_sim_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# The main job end to end (issue 7), and the CLI as a user runs it.
add_executable(harmoni_sim_job_tests sim_main_job_test.cpp scenario_checks_test.cpp)
target_link_libraries(harmoni_sim_job_tests PRIVATE harmoni_test_support harmoni_sim_runner)
gtest_discover_tests(harmoni_sim_job_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 600)
# One robot description: the firmware's geometry parameters and the simulator's world agree.
add_executable(harmoni_robot_agreement_tests robot_agreement_test.cpp)
target_link_libraries(harmoni_robot_agreement_tests PRIVATE harmoni_test_support harmoni_sim_runner)
gtest_discover_tests(harmoni_robot_agreement_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
# The shipped robot file with one bad value, made at test time so that it never drifts.
add_test(NAME sim_cli_rejects_bad_robot_file
         COMMAND sh -c "sed 's/^x_m = 0.25$/x_m = \"abc\"/' '${PROJECT_SOURCE_DIR}/hal/robot/hunter-panda.toml' > robot_bad_lidar.toml && '$<TARGET_FILE:harmoni>' sim --robot robot_bad_lidar.toml"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(sim_cli_rejects_bad_robot_file PROPERTIES PASS_REGULAR_EXPRESSION
  "robot_bad_lidar.toml:[0-9]+: lidar.x_m: expected a number in \\[-1.0, 1.5\\] m, got 'abc'")
add_test(NAME sim_cli_paper_completes COMMAND harmoni sim --quiet --json)
set_tests_properties(sim_cli_paper_completes PROPERTIES
  PASS_REGULAR_EXPRESSION "\"completed\":true.*\"worst_frame_us\"" TIMEOUT 600)
add_test(NAME sim_cli_rejects_bad_condition COMMAND harmoni sim --condition fast)
set_tests_properties(sim_cli_rejects_bad_condition PROPERTIES
  PASS_REGULAR_EXPRESSION "--condition is haptic, no-haptic or distraction, not 'fast'")
add_test(NAME sim_cli_rejects_bad_lidar COMMAND harmoni sim --lidar serial)
set_tests_properties(sim_cli_rejects_bad_lidar PROPERTIES
  PASS_REGULAR_EXPRESSION "--lidar is raycast or pty, not 'serial'")
# The paper run through the YDLidar X4 emulator on a pty and the real driver (hal/ydlidar),
# paced at real time: it completes without a collision.
add_test(NAME sim_cli_paper_completes_lidar_pty COMMAND harmoni sim --quiet --json --lidar pty)
set_tests_properties(sim_cli_paper_completes_lidar_pty PROPERTIES
  PASS_REGULAR_EXPRESSION "\"completed\":true.*\"collisions\":0," TIMEOUT 600)

if(HARMONI_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_sim bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE harmoni_sim_runner benchmark::benchmark)
endif()

# The MuJoCo bench behind the libfranka stand-in, its sensors and station (issue 13).
if(TARGET harmoni_sim_bench)
  add_executable(harmoni_sim_bench_tests sim_bench_test.cpp sim_bench_adapter_test.cpp)
  target_link_libraries(harmoni_sim_bench_tests PRIVATE harmoni_test_support harmoni_sim_bench
    harmoni_franka)
  gtest_discover_tests(harmoni_sim_bench_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300)
endif()
# The marker's source (issue 14): the geometric frustum model (the default) or the rendered
# camera through the detector (with vision); anything else is refused.
add_test(NAME sim_cli_rejects_bad_marker_source COMMAND harmoni sim --marker photo)
set_tests_properties(sim_cli_rejects_bad_marker_source PROPERTIES
  PASS_REGULAR_EXPRESSION "--marker is rendered or geometric, not 'photo'")
add_test(NAME sim_cli_paper_completes_geometric_marker
         COMMAND harmoni sim --quiet --json --marker geometric)
set_tests_properties(sim_cli_paper_completes_geometric_marker PROPERTIES
  PASS_REGULAR_EXPRESSION "\"completed\":true.*\"worst_frame_us\"" TIMEOUT 600)
if(HARMONI_VISION)
  add_test(NAME sim_cli_paper_completes_rendered_marker
           COMMAND harmoni sim --quiet --json --marker rendered)
  set_tests_properties(sim_cli_paper_completes_rendered_marker PROPERTIES
    PASS_REGULAR_EXPRESSION "\"completed\":true.*\"collisions\":0," TIMEOUT 900)
endif()

# Kinematics: the generated Panda code, the damped pseudo-inverse, the generator, the CLI.

# Reference values, finite differences, the pseudo-inverse against SVD: Eigen only, so these
# also run in the aarch64 cross build (under qemu, with fewer random samples).
add_executable(harmoni_kin_tests panda_reference_test.cpp damped_pinv_test.cpp)
target_link_libraries(harmoni_kin_tests PRIVATE harmoni_test_support)
gtest_discover_tests(harmoni_kin_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# The kinematics and the projector allocate nothing (the allocator replacement conflicts with the
# sanitizers, as in tests/CMakeLists.txt).
if(NOT HARMONI_SANITIZE)
  add_executable(harmoni_kin_alloc_tests ../support/alloc_guard.cpp kin_zero_alloc_test.cpp)
  target_link_libraries(harmoni_kin_alloc_tests PRIVATE harmoni_test_support)
  gtest_discover_tests(harmoni_kin_alloc_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endif()

if(NOT HARMONI_BUILD_HOST)
  return()
endif()

find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)

# urdfdom's headers throw, and the firmware's flags forbid exceptions, so the URDF->KDL oracle
# is its own library: only KDL types cross its header.
add_library(harmoni_kdl_oracle STATIC kdl_oracle.cpp)
target_include_directories(harmoni_kdl_oracle
  PUBLIC ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS}
  PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(harmoni_kdl_oracle PUBLIC harmoni_flags ${orocos_kdl_LIBRARIES}
                                         PRIVATE ${urdfdom_LIBRARIES})

# The generator on a second, made-up chain, into the build tree only.
set(TEST_CHAIN_URDF ${CMAKE_CURRENT_SOURCE_DIR}/data/test_chain.urdf)
set(TEST_CHAIN_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen/test_chain_kinematics)
add_custom_command(
  OUTPUT ${TEST_CHAIN_OUT}.hpp ${TEST_CHAIN_OUT}.cpp
  COMMAND harmoni-codegen --urdf ${TEST_CHAIN_URDF} --base base --tip wrist --tip tool
          --namespace harmoni::gen::test_chain --out ${TEST_CHAIN_OUT}
  DEPENDS harmoni-codegen ${TEST_CHAIN_URDF}
  COMMENT "Generating the test chain's kinematics"
  VERBATIM)
add_library(harmoni_test_chain_kinematics STATIC ${TEST_CHAIN_OUT}.cpp)
target_include_directories(harmoni_test_chain_kinematics PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(harmoni_test_chain_kinematics PRIVATE harmoni_fw_flags PUBLIC harmoni_flags Eigen3::Eigen)

add_executable(harmoni_kin_kdl_tests kdl_compare_test.cpp urdf_facts_test.cpp)
target_link_libraries(harmoni_kin_kdl_tests PRIVATE harmoni_test_support harmoni_kdl_oracle
                                                    harmoni_test_chain_kinematics)
gtest_discover_tests(harmoni_kin_kdl_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# generated/ must be exactly what the generator makes of the URDF today.
add_test(NAME kin_codegen_drift
  COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:harmoni-codegen>
          -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/drift
          -DCOMMITTED_DIR=${PROJECT_SOURCE_DIR}/generated
          "-DARGS=${HARMONI_PANDA_CODEGEN_ARGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/codegen_drift_check.cmake)

# `harmoni kin`: output and the exit status of each kind of mistake.
function(kin_cli_test name rc)
  cmake_parse_arguments(K "" "OUT;ERR" "ARGS" ${ARGN})
  set(extra "")
  if(K_OUT)
    list(APPEND extra "-DEXPECT_OUT=${K_OUT}")
  endif()
  if(K_ERR)
    list(APPEND extra "-DEXPECT_ERR=${K_ERR}")
  endif()
  add_test(NAME kin_cli_${name}
    COMMAND ${CMAKE_COMMAND} -DHARMONI=$<TARGET_FILE:harmoni> "-DARGS=${K_ARGS}"
            -DEXPECT_RC=${rc} ${extra} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.cmake)
endfunction()
set(Q_READY "0,-0.7853981633974483,0,-2.356194490192345,0,1.5707963267948966,0.7853981633974483")
kin_cli_test(fk_ready_flange 0 ARGS kin fk --q ${Q_READY}
             OUT "position_m: +0\\.306891 +0\\.000000 +0\\.590282")
kin_cli_test(fk_ready_tcp_json 0 ARGS kin fk --q ${Q_READY} --frame tcp --json
             OUT "\"frame\":\"panda_hand_tcp\".*\"position_m\":\\[0\\.30689")
kin_cli_test(fk_link4 0 ARGS kin fk --q ${Q_READY} --frame link4 OUT "frame: panda_link4")
kin_cli_test(jac_ready 0 ARGS kin jac --q ${Q_READY} OUT "vx +0\\.000000 +0\\.257282")
kin_cli_test(jac_json 0 ARGS kin jac --q ${Q_READY} --frame tcp --json OUT "\"jacobian\":\\[\\[")
kin_cli_test(wrong_count 2 ARGS kin fk --q 0,0,0 ERR "7 joint values.*got 3")
kin_cli_test(not_a_number 2 ARGS kin fk --q 0,0,0,abc,0,0,0 ERR "'abc'.*not a number")
kin_cli_test(bad_frame 2 ARGS kin jac --q ${Q_READY} --frame link3 ERR "flange or tcp")
kin_cli_test(outside_limits_warns 0 ARGS kin fk --q 0,0,0,0,0,0,0
             OUT "position_m: +0\\.088000 +0\\.000000 +0\\.926000" ERR "warning: .*panda_joint4")

# bench_kinematics: generated vs KDL FK+J, Cholesky vs JacobiSVD projector, ratios printed.
if(HARMONI_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_kinematics bench_kinematics.cpp)
  target_compile_definitions(bench_kinematics PRIVATE HARMONI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_kinematics PRIVATE harmoni_firmware harmoni_kdl_oracle
                                                 benchmark::benchmark)
endif()

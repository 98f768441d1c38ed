# Output of host/codegen: committed, never edited by hand, regenerated and diffed in the tests
# (tests/kin, test kin_codegen_drift). It depends on Eigen and the C++ library only, so it builds
# in the aarch64 cross build too, with the firmware's flags (no exceptions, no FMA contraction,
# Eigen unvectorised).
add_library(harmoni_generated STATIC panda_kinematics.cpp)
target_include_directories(harmoni_generated PUBLIC ${PROJECT_SOURCE_DIR})
# The firmware flags (no exceptions, no RTTI) stay on these sources; users get only the shared
# determinism flags.
target_link_libraries(harmoni_generated PRIVATE harmoni_fw_flags PUBLIC harmoni_flags Eigen3::Eigen)

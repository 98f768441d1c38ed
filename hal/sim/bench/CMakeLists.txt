# The MuJoCo bench behind the libfranka stand-in, with the simulated sensors and operator station
# of the hardware-in-the-loop run (issue 13). Host only: it links MuJoCo. The stand-in's headers
# (tests/franka_standin/include) give the bench interface and franka's state types.
add_library(harmoni_sim_bench STATIC sim_bench.cpp sim_bench_set.cpp)
target_include_directories(harmoni_sim_bench PUBLIC ${PROJECT_SOURCE_DIR}/tests/franka_standin/include)
target_link_libraries(harmoni_sim_bench PUBLIC harmoni_sim_runner)

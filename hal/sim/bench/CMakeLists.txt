# The MuJoCo bench behind the libfranka stand-in, with the simulated sensors and operator station
# of the hardware-in-the-loop run (issue 13). Host only: it links MuJoCo. Added only when hal/franka
# builds against the stand-in (tests/franka_standin: the bench interface it implements).
add_library(harmoni_sim_bench STATIC sim_bench.cpp sim_bench_set.cpp)
target_link_libraries(harmoni_sim_bench PUBLIC harmoni_sim_runner franka_standin)

#The simulator's main job (harmoni sim): the MuJoCo plant, the Hunter emulator, sensors and the
#operator model around the same Controller.Host only.
add_library(harmoni_sim_runner STATIC sim_runner.cpp sim_world.cpp operator_view.cpp)
    target_link_libraries(harmoni_sim_runner PUBLIC harmoni_sim_mujoco harmoni_hal)
if(TARGET harmoni_vision)
  target_link_libraries(harmoni_sim_runner PUBLIC harmoni_vision)
endif()

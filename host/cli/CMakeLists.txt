# The harmoni CLI: main.cpp plus one self-registering cmd_*.cpp per subcommand.
file(GLOB HARMONI_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(harmoni ${HARMONI_CLI_SOURCES})
# nlohmann-json (nlohmann-json3-dev) writes every --json output; CLI11 parses the arguments.
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(harmoni PRIVATE harmoni_hal harmoni_sim_runner harmoni_cli_args
                                      nlohmann_json::nlohmann_json)
# Extra libraries a subcommand needs (urdfdom, sodium, mujoco, ...) are added here.

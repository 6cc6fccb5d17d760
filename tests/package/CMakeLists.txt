# A project of its own that finds the installed airsusp package and links its control layer
# alone: the backstepping law and the LQR, as an embedded target would take them, with
# nothing of SUNDIALS, yaml-cpp or fmt on its link line.
cmake_minimum_required(VERSION 3.25)
project(airsusp_consumer LANGUAGES CXX)
# Only Eigen is looked for: run.sh configures this with SUNDIALS, fmt, yaml-cpp and
# nlohmann_json disabled.
find_package(airsusp 0.1 REQUIRED COMPONENTS control)
add_executable(control_alone control_alone.cpp)
target_link_libraries(control_alone PRIVATE airsusp::control)

add_executable(airsusp airsusp_main.cpp)
target_link_libraries(airsusp PRIVATE airsusp::core CLI11::CLI11 airsusp_warnings)

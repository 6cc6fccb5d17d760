# Tests of include/airsusp/io
airsusp_add_test(io_scenario_file_test scenario_file_test.cpp)
include(${CMAKE_CURRENT_LIST_DIR}/report.cmake OPTIONAL)

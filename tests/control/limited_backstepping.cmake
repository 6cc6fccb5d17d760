# Tests of the command-limited backstepping law (include/airsusp/control/limited_backstepping.hpp)
airsusp_add_test(control_limited_backstepping_test ${CMAKE_CURRENT_LIST_DIR}/limited_backstepping_test.cpp)

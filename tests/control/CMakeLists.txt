# Tests of include/airsusp/control
airsusp_add_test(control_backstepping_test backstepping_test.cpp)
airsusp_add_test(control_road_adaptation_test road_adaptation_test.cpp)
include(${CMAKE_CURRENT_LIST_DIR}/controllers.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/limited_backstepping.cmake OPTIONAL)
airsusp_add_test(control_step_allocation_test step_allocation_test.cpp)

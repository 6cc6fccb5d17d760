# Tests of include/airsusp/control
airsusp_add_test(control_backstepping_test backstepping_test.cpp)

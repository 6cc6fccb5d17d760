# Tests of include/airsusp/analysis
airsusp_add_test(analysis_margins_test margins_test.cpp)
airsusp_add_test(analysis_car_description_test car_description_test.cpp)

# Tests of include/airsusp/analysis
airsusp_add_test(analysis_margins_test margins_test.cpp)
airsusp_add_test(analysis_frequency_test frequency_test.cpp)

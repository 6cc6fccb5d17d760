# Tests of include/airsusp/experiments: the thesis' tests end to end.
airsusp_add_test(experiments_reference_traces_test reference_traces_test.cpp)
airsusp_add_test(experiments_thesis_tests_test thesis_tests_test.cpp)
airsusp_add_test(experiments_reproduce_test reproduce_test.cpp)
airsusp_add_test(experiments_realistic_test realistic_test.cpp)
airsusp_add_test(experiments_sweep_test sweep_test.cpp)

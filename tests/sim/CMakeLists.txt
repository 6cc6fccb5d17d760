# Tests of include/airsusp/sim
airsusp_add_test(sim_simulation_test simulation_test.cpp)
airsusp_add_test(sim_reservoir_run_test reservoir_run_test.cpp)

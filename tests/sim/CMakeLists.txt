# Tests of include/airsusp/sim
airsusp_add_test(sim_simulation_test simulation_test.cpp)

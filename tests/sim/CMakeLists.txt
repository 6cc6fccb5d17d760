# Tests of include/airsusp/sim
airsusp_add_test(sim_simulation_test simulation_test.cpp)
airsusp_add_test(sim_reservoir_run_test reservoir_run_test.cpp)
airsusp_add_test(sim_fast_nvector_test fast_nvector_test.cpp)
# It checks our kernels against SUNDIALS' own, which it calls.
target_link_libraries(sim_fast_nvector_test PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
                      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
airsusp_add_test(sim_jacobian_test jacobian_test.cpp)
airsusp_add_test(sim_ecu_restart_test ecu_restart_test.cpp)
airsusp_add_test(sim_integrator_output_test integrator_output_test.cpp)
airsusp_add_test(sim_tyre_contact_test tyre_contact_test.cpp)
airsusp_add_test(sim_reason_text_test reason_text_test.cpp)
airsusp_add_test(sim_closed_loop_test closed_loop_test.cpp)
airsusp_add_test(sim_integrator_contract_test integrator_contract_test.cpp)
# The CVODE kernels are private to the library (src/sim); their own test reads them there.
target_include_directories(sim_fast_nvector_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
airsusp_add_test(sim_stiff_integrator_test stiff_integrator_test.cpp)

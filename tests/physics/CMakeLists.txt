# Tests of include/airsusp/physics
airsusp_add_test(physics_valve_test valve_test.cpp)
airsusp_add_test(physics_quarter_car_test quarter_car_test.cpp)
target_link_libraries(physics_quarter_car_test PRIVATE Eigen3::Eigen)
airsusp_add_test(physics_jacobian_test jacobian_test.cpp)

# Roads, random roads and body forces
airsusp_add_test(physics_road_profiles_test road_profiles_test.cpp)
airsusp_add_test(physics_iso8608_test iso8608_test.cpp)
target_link_libraries(physics_iso8608_test PRIVATE Eigen3::Eigen)
airsusp_add_test(physics_body_force_test body_force_test.cpp)

# The physics of a real actuator (SPEC §6, §7): ISO 6358 valve flow, spool lag, tabulated air
# spring, bump stops and the supply reservoir.
airsusp_add_test(physics_actuator_test iso6358_test.cpp spool_test.cpp air_spring_table_test.cpp
                 bump_stop_test.cpp reservoir_test.cpp)

# Tests of include/airsusp/physics
airsusp_add_test(physics_valve_test valve_test.cpp)
airsusp_add_test(physics_quarter_car_test quarter_car_test.cpp)
target_link_libraries(physics_quarter_car_test PRIVATE Eigen3::Eigen)

# Roads and body forces
include(${CMAKE_CURRENT_LIST_DIR}/roads.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/actuator.cmake OPTIONAL)
airsusp_add_test(physics_jacobian_test jacobian_test.cpp)

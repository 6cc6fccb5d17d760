# Roads, random roads, body forces and the profile CSV reader (included by
# tests/physics/CMakeLists.txt).
airsusp_add_test(physics_road_profiles_test ${CMAKE_CURRENT_LIST_DIR}/road_profiles_test.cpp)
airsusp_add_test(physics_iso8608_test ${CMAKE_CURRENT_LIST_DIR}/iso8608_test.cpp)
target_link_libraries(physics_iso8608_test PRIVATE Eigen3::Eigen)
airsusp_add_test(physics_body_force_test ${CMAKE_CURRENT_LIST_DIR}/body_force_test.cpp)
airsusp_add_test(io_profile_csv_test ${CMAKE_CURRENT_LIST_DIR}/../io/profile_csv_test.cpp)

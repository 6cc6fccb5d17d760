# Tests of the skyhook and LQR laws (include/airsusp/control/skyhook.hpp, lqr.hpp)
airsusp_add_test(control_skyhook_test ${CMAKE_CURRENT_LIST_DIR}/skyhook_test.cpp)
airsusp_add_test(control_lqr_test ${CMAKE_CURRENT_LIST_DIR}/lqr_test.cpp)
target_link_libraries(control_lqr_test PRIVATE Eigen3::Eigen)

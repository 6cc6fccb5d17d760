# The physics of a real actuator (SPEC §6, §7): ISO 6358 valve flow, spool lag, tabulated air
# spring, bump stops and the supply reservoir (included by tests/physics/CMakeLists.txt).
airsusp_add_test(physics_actuator_test
  ${CMAKE_CURRENT_LIST_DIR}/iso6358_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/spool_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/air_spring_table_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bump_stop_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reservoir_test.cpp)

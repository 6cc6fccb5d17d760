find_package(GTest REQUIRED)
include(GoogleTest)

# airsusp_add_test(<name> <source>...): one GoogleTest program, its tests registered in CTest.
function(airsusp_add_test name)
  add_executable(${name} ${ARGN})
  foreach(source IN LISTS ARGN)
    get_filename_component(source "${source}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    set_property(GLOBAL APPEND PROPERTY AIRSUSP_TEST_SOURCES "${source}")
  endforeach()
  target_link_libraries(${name} PRIVATE airsusp::core GTest::gtest GTest::gtest_main airsusp_warnings)
  target_compile_definitions(${name} PRIVATE
    AIRSUSP_SHARED_DIR="${AIRSUSP_SHARED_DIR}"
    AIRSUSP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(AIRSUSP_SANITIZE)
    # The test programs' own code unoptimised in the sanitizer build (the library they test
    # keeps the build's level): it halves their share of make test's compile time.
    target_compile_options(${name} PRIVATE -O0)
  endif()
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${AIRSUSP_TEST_TIMEOUT_LONG})
endfunction()

add_subdirectory(physics)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(metrics)
add_subdirectory(io)
add_subdirectory(experiments)
add_subdirectory(apps)

# Every test source is in a test program: a file renamed or added without its line in its
# folder's CMakeLists.txt stops the configuration instead of dropping its tests silently.
file(GLOB_RECURSE airsusp_test_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
get_property(airsusp_registered GLOBAL PROPERTY AIRSUSP_TEST_SOURCES)
foreach(file IN LISTS airsusp_test_files)
  if(NOT file IN_LIST airsusp_registered)
    file(RELATIVE_PATH relative "${PROJECT_SOURCE_DIR}" "${file}")
    message(FATAL_ERROR "${relative} is in no test program: add it to an airsusp_add_test line "
                        "of its folder's CMakeLists.txt")
  endif()
endforeach()

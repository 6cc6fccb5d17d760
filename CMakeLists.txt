cmake_minimum_required(VERSION 3.25)
project(airsusp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Simulation and control of active pneumatic vehicle suspensions")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The Python module links the core library into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(AIRSUSP_BUILD_TESTS "Build the unit and integration tests" ON)
option(AIRSUSP_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(AIRSUSP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(AIRSUSP_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(AIRSUSP_FUZZ "Build the libFuzzer target (Clang only)" OFF)
option(AIRSUSP_BUILD_PYTHON "Build the Python module (pybind11)" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode arkode nvecserial sunlinsoldense sunmatrixdense)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

add_library(airsusp_warnings INTERFACE)
target_compile_options(airsusp_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${AIRSUSP_WARNINGS_AS_ERRORS}>:-Werror>)
# Sanitizers on every target (the library, the program, the tests, the benchmarks, the
# Python module, the fuzz drivers). Any report ends the process with a failure: ASan always
# does, UBSan only with -fno-sanitize-recover (otherwise it prints and goes on, and the test
# passes). _GLIBCXX_ASSERTIONS adds libstdc++'s bounds and precondition checks.
set(AIRSUSP_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
if(AIRSUSP_FUZZ)
  # Coverage instrumentation and sanitizers on everything the fuzz targets reach.
  add_compile_options(-fsanitize=fuzzer-no-link ${AIRSUSP_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
elseif(AIRSUSP_SANITIZE)
  add_compile_options(${AIRSUSP_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
endif()

# Time limits of the tests [s], scaled up in the sanitizer build (which runs several times
# slower): one for ordinary tests, one for those that run many inputs or long examples.
if(AIRSUSP_SANITIZE)
  set(AIRSUSP_TEST_TIMEOUT_SCALE 4)
else()
  set(AIRSUSP_TEST_TIMEOUT_SCALE 1)
endif()
math(EXPR AIRSUSP_TEST_TIMEOUT "300 * ${AIRSUSP_TEST_TIMEOUT_SCALE}")
math(EXPR AIRSUSP_TEST_TIMEOUT_LONG "900 * ${AIRSUSP_TEST_TIMEOUT_SCALE}")

# Where the reproduction looks for the independent reference traces (tests only).
set(AIRSUSP_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding the reference traces (reference/) of the specification")

add_subdirectory(src)
add_subdirectory(apps)

if(AIRSUSP_BUILD_TESTS OR AIRSUSP_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(AIRSUSP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(AIRSUSP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AIRSUSP_BUILD_PYTHON AND NOT AIRSUSP_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

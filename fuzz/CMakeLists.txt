# The scenario loader under fuzzing. With Clang and AIRSUSP_FUZZ=ON: a libFuzzer binary,
# run by CTest for a bounded number of inputs. With any compiler: a replay driver that runs
# the corpus and deterministic mutations of it.
file(GLOB AIRSUSP_FUZZ_CORPUS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml
     ${PROJECT_SOURCE_DIR}/fuzz/corpus/*)

add_executable(airsusp_fuzz_replay scenario_loader_fuzz.cpp replay_main.cpp)
target_link_libraries(airsusp_fuzz_replay PRIVATE airsusp::core)
add_test(NAME fuzz.scenario_loader_replay
         COMMAND airsusp_fuzz_replay -mutations=300 ${AIRSUSP_FUZZ_CORPUS})

if(AIRSUSP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AIRSUSP_FUZZ needs Clang (configure with the 'fuzz' preset)")
  endif()
  add_executable(airsusp_fuzz_scenario scenario_loader_fuzz.cpp)
  target_link_libraries(airsusp_fuzz_scenario PRIVATE airsusp::core)
  target_link_options(airsusp_fuzz_scenario PRIVATE -fsanitize=fuzzer)
  set(corpus_copy ${CMAKE_CURRENT_BINARY_DIR}/corpus)
  add_test(NAME fuzz.scenario_loader_libfuzzer
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   $<TARGET_FILE:airsusp_fuzz_scenario> -runs=20000 -seed=1 -max_len=4096
                   -timeout=10 -rss_limit_mb=2048 ${corpus_copy} ${PROJECT_SOURCE_DIR}/scenarios
                   ${PROJECT_SOURCE_DIR}/fuzz/corpus)
  set_tests_properties(fuzz.scenario_loader_libfuzzer PROPERTIES TIMEOUT 600)
  file(MAKE_DIRECTORY ${corpus_copy})
endif()

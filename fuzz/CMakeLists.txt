# Fuzz targets of the input readers, each a function LLVMFuzzerTestOneInput in <name>_fuzz.cpp:
#   scenario_loader  scenario YAML (io::load_scenario_text)
#   set_override     `--set key.path=value` texts applied to a scenario (io::parse_override,
#                    io::load_scenario_text), the resolved scenario loaded again
#   profile_csv      CSV tables: road profiles, force tables, air spring tables
#   sweep_table      sweep tables, the input of sweep-merge (experiments::read_sweep_csv,
#                    merge_sweep_tables, merge_sweep_csv, write_sweep_report)
# With any compiler: a replay driver airsusp_fuzz_<name>_replay that runs the seed corpus
# fuzz/corpus/<name>/ and deterministic mutations of it (test fuzz.<name>_replay). With Clang
# and AIRSUSP_FUZZ=ON: a libFuzzer binary airsusp_fuzz_<name>, run by CTest for a bounded
# number of inputs (test fuzz.<name>_libfuzzer).

# airsusp_add_fuzz_target(<name> RUNS <libFuzzer inputs> MUTATIONS <replay mutations per seed>
#                         [SEEDS <more files or folders>...])
function(airsusp_add_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "RUNS;MUTATIONS" "SEEDS")
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${arg_SEEDS})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp)
  if(AIRSUSP_BUILD_TESTS)
    add_executable(airsusp_fuzz_${name}_replay ${source} replay_main.cpp)
    target_link_libraries(airsusp_fuzz_${name}_replay PRIVATE airsusp::core airsusp_warnings)
    target_compile_definitions(airsusp_fuzz_${name}_replay PRIVATE AIRSUSP_FUZZ_TARGET="${name}")
    add_test(NAME fuzz.${name}_replay
             COMMAND airsusp_fuzz_${name}_replay -mutations=${arg_MUTATIONS} ${corpus})
    set_tests_properties(fuzz.${name}_replay PROPERTIES TIMEOUT ${AIRSUSP_TEST_TIMEOUT_LONG})
  endif()
  if(AIRSUSP_FUZZ)
    add_executable(airsusp_fuzz_${name} ${source})
    target_link_libraries(airsusp_fuzz_${name} PRIVATE airsusp::core airsusp_warnings)
    target_link_options(airsusp_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    # libFuzzer adds what it finds to the first folder: a copy in the build tree, not the
    # sources. -timeout: an input that takes longer is a hang, a failure.
    set(found ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    file(MAKE_DIRECTORY ${found})
    add_test(NAME fuzz.${name}_libfuzzer
             COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                     UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
                     $<TARGET_FILE:airsusp_fuzz_${name}> -runs=${arg_RUNS} -seed=1
                     -max_len=4096 -timeout=10 -rss_limit_mb=2048 ${found} ${corpus})
    set_tests_properties(fuzz.${name}_libfuzzer PROPERTIES TIMEOUT 600)
  endif()
endfunction()

airsusp_add_fuzz_target(scenario_loader RUNS 20000 MUTATIONS 300
                        SEEDS ${PROJECT_SOURCE_DIR}/scenarios)
airsusp_add_fuzz_target(set_override RUNS 10000 MUTATIONS 300)
airsusp_add_fuzz_target(profile_csv RUNS 10000 MUTATIONS 300
                        SEEDS ${PROJECT_SOURCE_DIR}/scenarios/profiles)
airsusp_add_fuzz_target(sweep_table RUNS 10000 MUTATIONS 300)

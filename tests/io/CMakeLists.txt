# Tests of include/airsusp/io
airsusp_add_test(io_scenario_file_test scenario_file_test.cpp design_section_test.cpp
                 scenario_consistency_test.cpp)
if(AIRSUSP_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 under -fsanitize sees an uninitialised read inside std::regex's compiler that is
  # not one (its manual warns of false -Wmaybe-uninitialized with sanitizers).
  target_compile_options(io_scenario_file_test PRIVATE -Wno-maybe-uninitialized)
endif()
airsusp_add_test(io_csv_writer_test csv_writer_test.cpp)
# The report of a scenario: its figures (run_figures) and its HTML page (report_html).
airsusp_add_test(io_report_test report_test.cpp)
airsusp_add_test(io_summary_test summary_test.cpp)
airsusp_add_test(io_profile_csv_test profile_csv_test.cpp)
airsusp_add_test(io_output_folder_test output_folder_test.cpp atomic_file_test.cpp)
airsusp_add_test(io_provenance_test provenance_test.cpp)

# Tests of include/airsusp/io
airsusp_add_test(io_scenario_file_test scenario_file_test.cpp design_section_test.cpp
                 scenario_consistency_test.cpp)
airsusp_add_test(io_csv_writer_test csv_writer_test.cpp)
include(${CMAKE_CURRENT_LIST_DIR}/report.cmake OPTIONAL)
airsusp_add_test(io_output_folder_test output_folder_test.cpp atomic_file_test.cpp)
airsusp_add_test(io_provenance_test provenance_test.cpp)

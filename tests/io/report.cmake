# The report of a scenario: its figures (run_figures) and its HTML page (report_html).
airsusp_add_test(io_report_test ${CMAKE_CURRENT_LIST_DIR}/report_test.cpp)
airsusp_add_test(io_summary_test ${CMAKE_CURRENT_LIST_DIR}/summary_test.cpp)

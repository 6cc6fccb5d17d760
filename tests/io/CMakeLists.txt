# Tests of include/airsusp/io
include(${CMAKE_CURRENT_LIST_DIR}/report.cmake OPTIONAL)

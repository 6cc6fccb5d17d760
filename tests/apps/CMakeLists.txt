# Tests of the airsusp command line, run as a user runs it.
airsusp_add_test(apps_cli_test cli_test.cpp sweep_cli_test.cpp)
target_compile_definitions(apps_cli_test PRIVATE AIRSUSP_CLI="$<TARGET_FILE:airsusp>")
target_link_libraries(apps_cli_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(apps_cli_test airsusp)
airsusp_add_test(apps_provenance_test provenance_cli_test.cpp)
target_compile_definitions(apps_provenance_test PRIVATE AIRSUSP_CLI="$<TARGET_FILE:airsusp>")
target_link_libraries(apps_provenance_test PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(apps_provenance_test airsusp)

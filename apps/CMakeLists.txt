add_executable(airsusp airsusp_main.cpp)
target_link_libraries(airsusp PRIVATE airsusp::core CLI11::CLI11 fmt::fmt airsusp_warnings)
target_compile_definitions(airsusp PRIVATE AIRSUSP_VERSION="${PROJECT_VERSION}")

include(GNUInstallDirs)
install(TARGETS airsusp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT program)

# The thesis' scenarios, in the order `reproduce` runs them.
set(AIRSUSP_THESIS_SCENARIOS
  ${PROJECT_SOURCE_DIR}/scenarios/test1_roll.yaml
  ${PROJECT_SOURCE_DIR}/scenarios/test2_bump_5cm.yaml
  ${PROJECT_SOURCE_DIR}/scenarios/test3a_bump_10cm.yaml
  ${PROJECT_SOURCE_DIR}/scenarios/test3a_bump_10cm_area_0.021.yaml
  ${PROJECT_SOURCE_DIR}/scenarios/test3a_bump_10cm_area_0.021_v0_scaled.yaml
  ${PROJECT_SOURCE_DIR}/scenarios/test3b_rough_road.yaml)
set(AIRSUSP_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/generated/thesis_scenarios.cpp)
add_custom_command(
  OUTPUT ${AIRSUSP_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${AIRSUSP_EMBEDDED} "-DFILES=${AIRSUSP_THESIS_SCENARIOS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  DEPENDS ${AIRSUSP_THESIS_SCENARIOS} ${PROJECT_SOURCE_DIR}/cmake/embed_scenarios.cmake
  COMMENT "Embedding the thesis scenarios"
  VERBATIM)

add_library(airsusp_core
  physics/gas.cpp
  physics/valve.cpp
  physics/quarter_car.cpp
  physics/road.cpp
  physics/body_force.cpp
  physics/road_profiles.cpp
  physics/iso8608.cpp
  physics/iso6358.cpp
  physics/spool.cpp
  physics/air_spring_table.cpp
  physics/bump_stop.cpp
  physics/reservoir.cpp
  control/valve_inversion.cpp
  control/backstepping.cpp
  control/limited_backstepping.cpp
  control/skyhook.cpp
  control/lqr.cpp
  control/road_adaptation.cpp
  control/controller_choice.cpp
  sim/cvode_integrator.cpp
  sim/simulation.cpp
  analysis/linear_loop.cpp
  analysis/margins.cpp
  analysis/frequency_response.cpp
  metrics/spectrum.cpp
  analysis/car_description.cpp
  metrics/run_metrics.cpp
  metrics/iso2631.cpp
  metrics/high_pass.cpp
  metrics/command_activity.cpp
  experiments/thesis_tests.cpp
  io/atomic_file.cpp
  io/provenance.cpp
  io/output_folder.cpp
  io/csv_writer.cpp
  io/summary.cpp
  io/figures.cpp
  io/profile_csv.cpp
  io/run_figures.cpp
  io/spectrum_figures.cpp
  io/compare_figures.cpp
  io/report_html.cpp
  io/number_text.cpp
  io/csv_columns.cpp
  io/scenario.cpp
  io/scenario_file.cpp
  io/scenario/body_force.cpp
  io/scenario/consistency.cpp
  io/scenario/design.cpp
  io/scenario/overrides.cpp
  io/scenario/preset.cpp
  io/scenario/reader.cpp
  io/scenario/road.cpp
  io/scenario/schema.cpp
  io/scenario/suggestions.cpp
  io/scenario/text_checks.cpp
  io/scenario/tree_reader.cpp
  io/scenario/writer.cpp
  io/margins_report.cpp
  io/car_report.cpp
  experiments/run_scenarios.cpp
  experiments/reproduce.cpp
  experiments/compare.cpp
  experiments/sweep/arguments.cpp
  experiments/sweep/csv.cpp
  experiments/sweep/merge.cpp
  experiments/sweep/plan.cpp
  experiments/sweep/report.cpp
  experiments/sweep/rows.cpp
  experiments/sweep/runner.cpp
  experiments/sweep/sampling.cpp
  experiments/sweep/text.cpp
  experiments/robustness.cpp
  experiments/frequency.cpp
  ${AIRSUSP_EMBEDDED}
)
add_library(airsusp::core ALIAS airsusp_core)
target_include_directories(airsusp_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_compile_features(airsusp_core PUBLIC cxx_std_20)
target_link_libraries(airsusp_core
  PUBLIC SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
         SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
         fmt::fmt nlohmann_json::nlohmann_json yaml-cpp Eigen3::Eigen
  PRIVATE airsusp_warnings)
set_target_properties(airsusp_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The version the outputs record (io::library_version); on its one source, so that a new
# version rebuilds one file.
set_source_files_properties(io/provenance.cpp PROPERTIES
  COMPILE_DEFINITIONS AIRSUSP_VERSION="${PROJECT_VERSION}")

find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
include(GoogleTest)

# tests/data holds copies of the reference results and the paper's Table 1.
set(DEBURR_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared")

add_executable(deburr_tests
  api/held_out_summary_test.cpp
  api/http_api_test.cpp
  api/rule_engine_test.cpp
  core/burr_case_test.cpp
  core/contact_test.cpp
  core/determinism_test.cpp
  core/failure_test.cpp
  core/golden_test.cpp
  core/lanes_test.cpp
  core/numbers_test.cpp
  core/physics_step_test.cpp
  core/rule_base_test.cpp
  core/score_test.cpp
  core/settings_test.cpp
  core/table1_test.cpp
  core/text_file_test.cpp
  cli/bad_input_test.cpp
  cli/batch_test.cpp
  cli/cli_test.cpp
  cli/damaged_rows_test.cpp
  cli/mpi_test.cpp
  cli/old_database_test.cpp
  cli/output_test.cpp
  cli/refine_test.cpp
  cli/results_files_test.cpp
  cli/rules_test.cpp
  cli/serve_test.cpp
  cli/train_test.cpp
  cli/workpieces_test.cpp
  optimizer/case_spec_test.cpp
  optimizer/cma_es_test.cpp
  optimizer/cma_es_update_test.cpp
  optimizer/constraints_test.cpp
  optimizer/es_golden_test.cpp
  optimizer/es_operators_test.cpp
  optimizer/fitness_test.cpp
  optimizer/job_test.cpp
  optimizer/key_tables_test.cpp
  optimizer/nlopt_refiner_test.cpp
  optimizer/task_queue_test.cpp
  optimizer/training_test.cpp
  optimizer/workpiece_generator_test.cpp
  optimizer/workpiece_set_test.cpp
  service/batch_queue_test.cpp
  service/batch_worker_test.cpp
  service/mpi_parts_test.cpp
  service/stored_generations_test.cpp
  service/training_service_test.cpp
  storage/database_test.cpp
  storage/job_queue_test.cpp
  storage/run_recorder_test.cpp
  storage/run_store_test.cpp
  support/generations.cpp
  support/test_data.cpp
  support/run_command.cpp
  support/sql.cpp
  support/test_clock.cpp
)
# Where ../shared sits beside the checkout, a test checks that the copies in
# tests/data equal it; elsewhere there is nothing to compare it with, and the
# test is not built (rather than built and skipped).
if(EXISTS "${DEBURR_SHARED_DIR}/golden/reference-results.json")
  target_sources(deburr_tests PRIVATE core/test_data_test.cpp)
endif()
target_include_directories(deburr_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(deburr_tests PRIVATE deburr_api deburr_service GTest::gtest_main PkgConfig::HTTPLIB nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_options(deburr_tests PRIVATE ${DEBURR_WARNINGS})
target_compile_definitions(deburr_tests PRIVATE
  DEBURR_SHARED_DIR="${DEBURR_SHARED_DIR}"
  DEBURR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  DEBURR_BINARY="$<TARGET_FILE:deburr>"
  DEBURR_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(deburr_tests deburr)
# The catalogue's fixture folder holds a results file with one finished run,
# trained once here whenever deburr changes rather than by each case: CTest
# runs every case in a process of its own, and a sanitized training took a
# second of each case's 1.1 s.
set(DEBURR_GOOD_DB "${CMAKE_CURRENT_BINARY_DIR}/bad-inputs-good.db")
add_custom_command(OUTPUT "${DEBURR_GOOD_DB}"
  COMMAND ${CMAKE_COMMAND} -E rm -f "${DEBURR_GOOD_DB}" "${DEBURR_GOOD_DB}-wal" "${DEBURR_GOOD_DB}-shm"
  COMMAND deburr train --db "${DEBURR_GOOD_DB}" --name good --generations 1 --quiet
  DEPENDS deburr
  COMMENT "Training the bad-input catalogue's results file")
# The same for the HTTP API's tests of two trained runs (ApiOfTwoRuns), which
# copy it: a sanitized training of the two took 2.3 s of each test's 2.6 s.
set(DEBURR_TWO_RUNS_DB "${CMAKE_CURRENT_BINARY_DIR}/api-two-runs.db")
add_custom_command(OUTPUT "${DEBURR_TWO_RUNS_DB}"
  COMMAND ${CMAKE_COMMAND} -E rm -f "${DEBURR_TWO_RUNS_DB}" "${DEBURR_TWO_RUNS_DB}-wal" "${DEBURR_TWO_RUNS_DB}-shm"
  COMMAND deburr train --db "${DEBURR_TWO_RUNS_DB}" --generations 6 --quiet
  COMMAND deburr train --db "${DEBURR_TWO_RUNS_DB}" --generations 4 --seed 2 --name second --quiet
  DEPENDS deburr
  COMMENT "Training the HTTP API tests' results file")
add_custom_target(trained_results_files DEPENDS "${DEBURR_GOOD_DB}" "${DEBURR_TWO_RUNS_DB}")
add_dependencies(deburr_tests trained_results_files)
target_compile_definitions(deburr_tests PRIVATE DEBURR_GOOD_DB="${DEBURR_GOOD_DB}"
                                                DEBURR_TWO_RUNS_DB="${DEBURR_TWO_RUNS_DB}")
# The catalogue's cases are test names, found when the tests are listed after
# linking: a changed catalogue relinks, so that its cases are listed again.
set_property(TARGET deburr_tests APPEND PROPERTY
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_inputs/cases.txt)
gtest_discover_tests(deburr_tests DISCOVERY_TIMEOUT 60)

add_test(NAME Scripts.PlotsDrawFromRealOutput
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plots_test.sh $<TARGET_FILE:deburr> ${PROJECT_SOURCE_DIR})
add_test(NAME Readme.CommandsWorkInTheOrderShown
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/readme_test.py ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME Scripts.RobustStatsWilcoxonExactAndBootstrap
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/robust_stats_test.py ${PROJECT_SOURCE_DIR})
add_test(NAME Layers.PointOneWayAndCliHoldsNoRunLifecycle
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/layers_test.py ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# The dashboard in headless Chromium against a live server (tests/scripts/dashboard_test.py).
add_test(NAME Dashboard.InHeadlessChromiumShowsWhatTheCommandsSay
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/dashboard_test.py ${PROJECT_BINARY_DIR})
set_tests_properties(Dashboard.InHeadlessChromiumShowsWhatTheCommandsSay PROPERTIES TIMEOUT 180)

# The deburr command-line program: parsing and printing only.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

add_executable(deburr
  evaluate_command.cpp
  explain_command.cpp
  main.cpp
  output.cpp
  progress.cpp
  query_commands.cpp
  refine_command.cpp
  rules_view.cpp
  run_lookup.cpp
  settings_command.cpp
  settings_options.cpp
  simulate_command.cpp
  stop_signals.cpp
  table1_option.cpp
  train_command.cpp
  training_session.cpp
)
target_link_libraries(deburr PRIVATE deburr_core deburr_optimizer deburr_storage spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(deburr PRIVATE DEBURR_VERSION="${PROJECT_VERSION}")
target_compile_options(deburr PRIVATE ${DEBURR_WARNINGS})

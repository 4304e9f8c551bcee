# The deburr command-line program: parsing and printing only; the run
# lifecycle is deburr_service's.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

add_executable(deburr
  batch_commands.cpp
  evaluate_command.cpp
  explain_command.cpp
  help_format.cpp
  logging.cpp
  main.cpp
  output.cpp
  progress.cpp
  query_commands.cpp
  refine_command.cpp
  rules_command.cpp
  serve_command.cpp
  settings_command.cpp
  settings_options.cpp
  simulate_command.cpp
  table1_option.cpp
  train_command.cpp
  workpieces_command.cpp
)
target_link_libraries(deburr PRIVATE deburr_api deburr_service spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(deburr PRIVATE DEBURR_VERSION="${PROJECT_VERSION}")
deburr_include_root(deburr cli)
target_compile_options(deburr PRIVATE ${DEBURR_WARNINGS})

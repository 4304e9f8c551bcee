# deburr_api: what deburr answers about stored results (the views shared by
# the query commands, the HTTP API and the Python module), the HTTP API
# itself and the dashboard it serves, and rule bases in fuzzylite's formats.
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)

# The dashboard's files, built in: edited in api/dashboard/, embedded anew
# whenever one changes.
set(DASHBOARD_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/app.js
  ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/style.css)
set(DASHBOARD_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp)
add_custom_command(
  OUTPUT ${DASHBOARD_SOURCE}
  COMMAND ${CMAKE_COMMAND} "-DINPUTS=${DASHBOARD_FILES}" -DOUTPUT=${DASHBOARD_SOURCE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${DASHBOARD_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the dashboard"
  VERBATIM)

add_library(deburr_api
  access_token.cpp
  comparison.cpp
  guarded_server.cpp
  held_out_summary.cpp
  http_api.cpp
  result_views.cpp
  rule_engine.cpp
  rule_files.cpp
  rule_statements.cpp
  rule_tables.cpp
  run_views.cpp
  ${DASHBOARD_SOURCE}
)
deburr_include_root(deburr_api api)
target_link_libraries(deburr_api
  PUBLIC deburr_service nlohmann_json::nlohmann_json PkgConfig::FUZZYLITE
  PRIVATE fmt::fmt spdlog::spdlog PkgConfig::HTTPLIB)
target_compile_options(deburr_api PRIVATE ${DEBURR_WARNINGS})

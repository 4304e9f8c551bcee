# deburr_storage: the SQLite results database. Depends on core alone (with
# SQLite, nlohmann_json and fmt): it stores records of its own and of core,
# which service converts the optimizer's to.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(deburr_storage
  batch_insert.cpp
  clock.cpp
  refinement_recorder.cpp
  database.cpp
  lease.cpp
  job_queue.cpp
  run_recorder.cpp
  run_store.cpp
)
target_link_libraries(deburr_storage
  PUBLIC deburr_core nlohmann_json::nlohmann_json PkgConfig::SQLITE3
  PRIVATE fmt::fmt)
deburr_include_root(deburr_storage storage)
target_compile_options(deburr_storage PRIVATE ${DEBURR_WARNINGS})

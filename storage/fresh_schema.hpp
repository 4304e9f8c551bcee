// The schema of a new results file at version kSchemaVersion, in one step:
// the statements that replaying every migration (storage/schema.hpp) leaves,
// taken from them by the build (storage/fresh_schema_generator.cpp). A new
// file is made with them because replaying the migrations costs SQLite five
// times as much (table rebuilds and ALTERs each reparse the schema): about
// 2 ms of every stored run's start.
#pragma once

#include <string_view>

namespace deburr {

extern const std::string_view kFreshSchema;

}  // namespace deburr

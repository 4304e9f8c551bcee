// The schema of a new results file at version kSchemaVersion, in one step:
// the statements that replaying every migration (storage/schema.hpp) leaves,
// taken from them by the build (storage/fresh_schema_generator.cpp). A new
// file is made with them because replaying the migrations costs SQLite
// several times as much (the table rebuild and the ALTERs each reparse the
// schema): about 2 ms of CPU in every new file.
#pragma once

#include <string_view>

namespace deburr {

extern const std::string_view kFreshSchema;

}  // namespace deburr

// JSON values as Python objects: the views of api/result_views.hpp as dicts
// and lists, equal to what json.loads makes of the CLI's --json output.
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace deburr::python {

// null -> None, booleans, integers, numbers (NaN and infinities -> None, as
// the JSON text prints them null), strings (an invalid UTF-8 byte as U+FFFD,
// as json_text() writes it), arrays -> list, objects -> dict
// (keys in the JSON's order).
pybind11::object to_python(const nlohmann::json& value);

}  // namespace deburr::python

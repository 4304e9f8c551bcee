// The message of an error a test expects a call to throw.
#pragma once

#include <string>

namespace deburr::test {

// The message of the E that `f` throws, or "" if it throws none (any other
// exception passes through).
template <class E, class F>
std::string message_of(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

}  // namespace deburr::test

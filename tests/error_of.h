#pragma once
// The message of the std::runtime_error that f throws, or "" when it throws none.
#include <functional>
#include <stdexcept>
#include <string>

namespace dip_test {

inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace dip_test

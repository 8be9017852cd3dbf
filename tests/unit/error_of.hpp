#pragma once
// Runs f and returns the message of the nefsim::Error it throws; fails the test when it throws
// none.

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "nefsim/core/errors.hpp"

namespace nefsim::test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no nefsim::Error thrown";
  return {};
}

}  // namespace nefsim::test

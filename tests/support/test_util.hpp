#pragma once
// Shared test helpers.

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <string_view>

#include "groundstar/common/error.hpp"

namespace groundstar::testing {

/// Passes when `f` throws InputError with a one-line message containing every piece.
template <typename F>
::testing::AssertionResult FailsWith(F&& f, std::initializer_list<std::string_view> pieces) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.find('\n') != std::string::npos) {
      return ::testing::AssertionFailure() << "message spans lines: " << msg;
    }
    for (std::string_view p : pieces) {
      if (msg.find(p) == std::string::npos) {
        return ::testing::AssertionFailure() << "message \"" << msg << "\" lacks \"" << p << "\"";
      }
    }
    return ::testing::AssertionSuccess() << msg;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw a non-InputError: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

}  // namespace groundstar::testing

#pragma once
/// @file The message of the exception a call throws, for tests that check what an error says.

#include <exception>
#include <string>

namespace listereo::test {

/// e.what() of the std::exception `f()` throws; "" when it throws nothing.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace listereo::test

#pragma once
// Runtime flags to compile-time ones: f(std::bool_constant<a>{}[, std::bool_constant<b>{}]), so
// that a kernel is compiled once per pair of flags and tests neither inside its loop.
#include <type_traits>

namespace millfire {

template <class F>
decltype(auto) with_flag(bool a, F&& f) {
  return a ? f(std::true_type{}) : f(std::false_type{});
}

template <class F>
decltype(auto) with_flags(bool a, bool b, F&& f) {
  if (a) return b ? f(std::true_type{}, std::true_type{}) : f(std::true_type{}, std::false_type{});
  return b ? f(std::false_type{}, std::true_type{}) : f(std::false_type{}, std::false_type{});
}

}  // namespace millfire

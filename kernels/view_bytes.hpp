#pragma once
// Device memory held by Views, for the benchmark's bytes-per-grain figure.
#include <cstddef>
#include <type_traits>

namespace millfire {

template <class... Views>
std::size_t view_bytes(const Views&... views) {
  return ((views.span() * sizeof(typename std::decay_t<Views>::value_type)) + ... + std::size_t{0});
}

}  // namespace millfire

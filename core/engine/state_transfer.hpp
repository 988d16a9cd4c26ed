#pragma once
// The visitors of the engine's state (engine/engine_state.hpp): its fields to a checkpoint
// and back, to the host in the grains' own numbering, gathered into a new grain order, and
// counted in bytes. Each treats every field alike; none names one.
#include <Kokkos_Core.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/engine_checkpoint.hpp"
#include "engine/engine_state.hpp"
#include "kernels/view_bytes.hpp"

namespace millfire {

// A View's elements on the host, a table row by row whatever the backend's layout.
template <class View, class T>
void copy_to_host(const View& v, std::vector<T>& out) {
  const auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  out.clear();
  out.reserve(host.span());
  if constexpr (View::rank == 1) {
    for (size_t i = 0; i < host.extent(0); ++i) out.push_back(host(i));
  } else {
    for (size_t i = 0; i < host.extent(0); ++i)
      for (size_t j = 0; j < host.extent(1); ++j) out.push_back(host(i, j));
  }
}

// The inverse of copy_to_host; values of another size than the View's are refused with
// `refusal` and the field's name.
template <class View, class T>
void copy_from_host(const std::vector<T>& in, const View& v, const std::string& name, const std::string& refusal) {
  const size_t size = View::rank == 1 ? v.extent(0) : v.extent(0) * v.extent(1);
  if (in.size() != size)
    throw std::invalid_argument(refusal + " (" + name + ": " + std::to_string(in.size()) + " values, this engine's " +
                                std::to_string(size) + ")");
  auto host = Kokkos::create_mirror_view(v);
  size_t k = 0;
  if constexpr (View::rank == 1) {
    for (size_t i = 0; i < host.extent(0); ++i) host(i) = in[k++];
  } else {
    for (size_t i = 0; i < host.extent(0); ++i)
      for (size_t j = 0; j < host.extent(1); ++j) host(i, j) = in[k++];
  }
  Kokkos::deep_copy(v, host);
}

namespace detail {
template <class View>
using field_value = std::remove_const_t<typename View::value_type>;
// A checkpoint holds fields of doubles and of ints (the rebuilt ones may be of other types).
template <class View>
constexpr bool savable = std::is_same_v<field_value<View>, double> || std::is_same_v<field_value<View>, int>;

template <class View>
auto& saved_table(EngineCheckpoint& c) {
  if constexpr (std::is_same_v<field_value<View>, double>)
    return c.reals;
  else
    return c.integers;
}
template <class View>
const auto& saved_table(const EngineCheckpoint& c) {
  return saved_table<View>(const_cast<EngineCheckpoint&>(c));
}
template <class View>
bool saved(const std::string& name, FieldRole role) {
  if (role.checkpoint != InCheckpoint::saved) return false;
  if (!savable<View>) throw std::logic_error("the engine's field " + name + " is neither doubles nor ints");
  return true;
}
}  // namespace detail

// Every saved field into a checkpoint.
struct FieldsToCheckpoint {
  EngineCheckpoint& c;
  template <class View>
  void operator()(const std::string& name, const View& v, FieldRole role) const {
    if constexpr (detail::savable<View>) {
      if (detail::saved<View>(name, role)) copy_to_host(v, detail::saved_table<View>(c)[name]);
    } else {
      detail::saved<View>(name, role);
    }
  }
};

// Every saved field from a checkpoint: one missing, of another size, or one the engine
// does not have is refused.
struct FieldsFromCheckpoint {
  const EngineCheckpoint& c;
  std::set<std::string> visited;
  template <class View>
  void operator()(const std::string& name, const View& v, FieldRole role) {
    if constexpr (detail::savable<View>) {
      if (!detail::saved<View>(name, role)) return;
      const auto& table = detail::saved_table<View>(c);
      const auto at = table.find(name);
      if (at == table.end()) throw std::invalid_argument("resume: the checkpoint has no " + name);
      copy_from_host(at->second, v, name, "resume: the checkpoint is of another config");
      visited.insert(name);
    } else {
      detail::saved<View>(name, role);
    }
  }
  // After the visit: the fields of the checkpoint that no View took (`also`: the ones
  // taken apart from the visit).
  void refuse_the_rest(const std::set<std::string>& also) const {
    auto refuse_unvisited = [&](const auto& table) {
      for (const auto& entry : table)
        if (!visited.count(entry.first) && !also.count(entry.first))
          throw std::invalid_argument("resume: the checkpoint has a field " + entry.first +
                                      " that this engine has not");
    };
    refuse_unvisited(c.reals);
    refuse_unvisited(c.integers);
  }
};

// The per-grain fields that follow their grains into the order of `ordering` (kernels/spatial_order.hpp).
template <class ExecSpace, class Ordering>
struct FieldsFollowRenumbering {
  const ExecSpace& exec;
  Ordering& ordering;
  template <class View>
  void operator()(const std::string&, const View& v, FieldRole role) const {
    if (role.renumbering == OnRenumbering::follows_grain) ordering.gather(exec, v);
  }
};

// The device memory the fields hold.
struct FieldBytes {
  std::size_t bytes = 0;
  template <class View>
  void operator()(const std::string&, const View& v, FieldRole) {
    bytes += view_bytes(v);
  }
};

// Named fields to host arrays in the grains' own numbering (`id`: each current index's own
// number); the ones not asked for are left.
template <class Ids>
struct FieldsToHost {
  struct Wanted {
    const char* name;
    std::vector<double>* out;
  };
  std::vector<Wanted> wanted;
  const Ids& id;
  template <class View>
  void operator()(const std::string& name, const View& v, FieldRole role) const {
    for (const Wanted& w : wanted) {
      if (name != w.name) continue;
      copy_to_host(v, *w.out);
      if (role.renumbering != OnRenumbering::not_per_grain && !w.out->empty()) in_own_order(*w.out, v.extent(0));
    }
  }

 private:
  void in_own_order(std::vector<double>& values, size_t rows) const {
    const size_t width = values.size() / rows;
    std::vector<double> own(values.size());
    for (size_t k = 0; k < rows; ++k)
      for (size_t c = 0; c < width; ++c) own[static_cast<size_t>(id(k)) * width + c] = values[k * width + c];
    values.swap(own);
  }
};

}  // namespace millfire

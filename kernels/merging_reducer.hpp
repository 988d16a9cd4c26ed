#pragma once
// A Kokkos reducer over a struct, with the result on the host: `Merge` says how a partial
// value starts (Merge::init) and how two merge (Merge::join, written for plain and volatile
// operands: Kokkos < 3.7 joins through volatile references). The reductions that are more
// than a sum (the displacement bound, the first maximum, the state's health) share it.
#include <Kokkos_Core.hpp>

namespace millfire {

template <class Value, class Merge>
struct MergingReducer {
  using reducer = MergingReducer;
  using value_type = Value;
  using result_view_type = Kokkos::View<value_type, Kokkos::HostSpace, Kokkos::MemoryUnmanaged>;

  KOKKOS_INLINE_FUNCTION explicit MergingReducer(value_type& result) : result_(&result) {}

  KOKKOS_INLINE_FUNCTION void join(value_type& into, const value_type& from) const { Merge::join(into, from); }
#if KOKKOS_VERSION < 30700
  KOKKOS_INLINE_FUNCTION void join(volatile value_type& into, const volatile value_type& from) const {
    Merge::join(into, from);
  }
#endif
  KOKKOS_INLINE_FUNCTION void init(value_type& v) const { Merge::init(v); }
  KOKKOS_INLINE_FUNCTION value_type& reference() const { return *result_.data(); }
  KOKKOS_INLINE_FUNCTION result_view_type view() const { return result_; }
  KOKKOS_INLINE_FUNCTION bool references_scalar() const { return true; }

 private:
  result_view_type result_;
};

}  // namespace millfire

#pragma once
// `millfire_step_benchmark --count-launches`: how many kernels a step launches and how often
// it waits for the device, counted through Kokkos' tool callbacks (no tool library needed)
// over single steps of the stirred gas, apart for the steps that rebuilt the neighbour list.
// On a GPU each launch costs a few microseconds of queueing, each reduction into a host
// value and each copy to the host a synchronisation: at N = 5e3 these, not the arithmetic,
// set the step's time.
#include <fmt/format.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "engine/stirred_gas.hpp"

namespace launch_count {

struct Counts {
  long kernels = 0;     // parallel_for, parallel_reduce, parallel_scan
  long reductions = 0;  // parallel_reduce (their result comes back to the host)
  long to_host = 0;     // deep copies into host memory from another space
  long copies = 0;      // every deep copy
};
inline Counts counted;

inline void on_kernel(const char*, std::uint32_t, std::uint64_t*) { ++counted.kernels; }
inline void on_reduce(const char*, std::uint32_t, std::uint64_t*) {
  ++counted.kernels;
  ++counted.reductions;
}
inline void on_copy(Kokkos::Tools::SpaceHandle dst, const char*, const void*, Kokkos::Tools::SpaceHandle src,
                    const char*, const void*, std::uint64_t) {
  ++counted.copies;
  if (std::strcmp(dst.name, "Host") == 0 && std::strcmp(src.name, "Host") != 0) ++counted.to_host;
}

struct Row {
  std::string backend, kind;
  long steps = 0;
  double kernels = 0, reductions = 0, to_host = 0, copies = 0;  // per step, median
};

// `steps` single steps of the stirred gas on `backend` after 50 of warm-up.
inline std::vector<Row> count(const millfire::RunConfig& c, const std::string& backend, long steps) {
  namespace tools = Kokkos::Tools::Experimental;
  auto sim = millfire::make_stirred_gas(c, backend, 1.0);
  sim->steps(50);
  std::vector<Counts> plain, rebuild;
  tools::set_begin_parallel_for_callback(on_kernel);
  tools::set_begin_parallel_scan_callback(on_kernel);
  tools::set_begin_parallel_reduce_callback(on_reduce);
  tools::set_begin_deep_copy_callback(on_copy);
  for (long k = 0; k < steps; ++k) {
    const long builds = sim->stage_times().neighbor_builds;
    counted = Counts{};
    sim->step();
    (sim->stage_times().neighbor_builds > builds ? rebuild : plain).push_back(counted);
  }
  tools::set_begin_parallel_for_callback(nullptr);
  tools::set_begin_parallel_scan_callback(nullptr);
  tools::set_begin_parallel_reduce_callback(nullptr);
  tools::set_begin_deep_copy_callback(nullptr);
  auto median = [](std::vector<Counts> v, long Counts::*field) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end(), [&](const Counts& a, const Counts& b) { return a.*field < b.*field; });
    return static_cast<double>(v[v.size() / 2].*field);
  };
  std::vector<Row> rows;
  for (auto* kind : {&plain, &rebuild}) {
    Row r;
    r.backend = backend;
    r.kind = kind == &plain ? "plain step" : "rebuild step";
    r.steps = static_cast<long>(kind->size());
    r.kernels = median(*kind, &Counts::kernels);
    r.reductions = median(*kind, &Counts::reductions);
    r.to_host = median(*kind, &Counts::to_host);
    r.copies = median(*kind, &Counts::copies);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace launch_count

// The members of the kernel tests' small system (tests/test_support.hpp), compiled once per
// backend: every test that steps one links to these.
#include "kernels/spring_energy.hpp"
#include "test_support.hpp"

namespace millfire::test {

template <class ExecSpace>
KernelSystem<ExecSpace>::KernelSystem(const std::vector<BodySpec>& powder, const std::vector<BodySpec>& balls,
                                      const VialGeometry& vial, const ContactLaws& laws, double time_step,
                                      double interaction_radius, double skin) {
  model.vial = vial;
  model.laws = laws;
  dt = time_step;
  state.powder = upload("test::powder", powder);
  state.balls = upload("test::balls", balls);
  state.reaction = ReactionViews<memory_space>(static_cast<int>(powder.size()), 298);
  neighbors = NeighborList<memory_space>(
      make_grid_shape({vial.half_length, vial.radius, vial.radius}, interaction_radius + skin), interaction_radius,
      skin);
  ball_buffer = BallReductionBuffer<memory_space>(static_cast<int>(powder.size()), static_cast<int>(balls.size()));
  neighbors.build(exec, state.powder.position);
  prepare_rotation(exec, *this, dt);
  compute_forces();
}

template <class ExecSpace>
auto KernelSystem<ExecSpace>::upload(const std::string& name, const std::vector<BodySpec>& bodies)
    -> BodyViews<memory_space> {
  BodyViews<memory_space> b(name, static_cast<int>(bodies.size()));
  auto pos = Kokkos::create_mirror_view(b.position);
  auto vel = Kokkos::create_mirror_view(b.velocity);
  auto rad = Kokkos::create_mirror_view(b.radius);
  auto mass = Kokkos::create_mirror_view(b.mass);
  for (size_t i = 0; i < bodies.size(); ++i) {
    for (int d = 0; d < 3; ++d) {
      pos(i, d) = bodies[i].position[d];
      vel(i, d) = bodies[i].velocity[d];
    }
    rad(i) = bodies[i].radius;
    mass(i) = bodies[i].mass;
  }
  Kokkos::deep_copy(b.position, pos);
  Kokkos::deep_copy(b.velocity, vel);
  Kokkos::deep_copy(b.radius, rad);
  Kokkos::deep_copy(b.mass, mass);
  return b;
}

template <class ExecSpace>
void KernelSystem<ExecSpace>::compute_forces() {
  millfire::compute_forces(exec, *this);
}

template <class ExecSpace>
void KernelSystem<ExecSpace>::step(const FrameTerms& now, const FrameTerms& next) {
  EndOfStep end;
  end.time = state.time + dt;
  end.impacts = false;
  end.heat = this->thermal.on();  // no reaction: the map stays at T0
  end.model.initial_temperature = end.model.maximum_temperature = 298;
  verlet_step(exec, *this, now, next, dt, end);
  state.time += dt;
}

template <class ExecSpace>
EnergyTally KernelSystem<ExecSpace>::energy_now(Vec3 gravity) {
  return energy(exec, state, neighbors, model, gravity);
}

template <class ExecSpace>
void KernelSystem<ExecSpace>::account_dissipation() {
  this->dissipation = DissipationTally<memory_space>(state.powder.size(), state.balls.size(), dt);
  if (this->history.on) {  // the partners' halves laid out with the springs
    this->history.account_dissipation(state.powder.size(), state.balls.size());
    this->history.follow_rebuild(exec, neighbors.rows());
  }
}

template <class ExecSpace>
DissipationTotals KernelSystem<ExecSpace>::dissipated() const {
  return dissipation_totals(exec, this->dissipation);
}

template <class ExecSpace>
void KernelSystem<ExecSpace>::account_frame_work(const FrameTerms& now) {
  this->frame_work = FrameWork<memory_space>(state.powder.size(), state.balls.size());
  start_frame_work(exec, this->state, this->frame_work, kick_drift_terms(now, dt));
}

template <class ExecSpace>
double KernelSystem<ExecSpace>::frame_work_so_far(const FrameTerms& now) const {
  return frame_work_total(exec, this->state, this->frame_work, kick_drift_terms(now, dt));
}

template <class ExecSpace>
double KernelSystem<ExecSpace>::tangential_spring_energy_now() const {
  return tangential_spring_energy(exec, state, neighbors, model, this->history);
}

#ifdef KOKKOS_ENABLE_CUDA
template struct KernelSystem<Kokkos::Cuda>;
#endif
#ifdef KOKKOS_ENABLE_OPENMP
template struct KernelSystem<Kokkos::OpenMP>;
#endif
template struct KernelSystem<Kokkos::Serial>;

}  // namespace millfire::test

#pragma once
// A run's recorded trajectory: what `biped simulate` stores under /runs/<i>/ in HDF5.
// Sized once before the run (reserve), filled sample by sample.
#include <array>
#include <string>
#include <vector>

#include "model/dynamics.hpp"
#include "plant/state.hpp"

namespace biped::plant {

struct Trajectory {
  // one entry per recorded sample
  std::vector<double> time_s;
  std::vector<std::array<double, model::kNq>> q;            // m, rad (types.hpp)
  std::vector<std::array<double, model::kNq>> qd;           // m/s, rad/s
  std::vector<std::array<double, model::kNumJoints>> u_Nm;  // active torque (zero for passive joints)
  std::vector<std::array<double, model::kNumJoints>> passive_moment_Nm;
  std::vector<std::array<double, model::kNumJoints>> joint_moment_Nm;  // active + passive (net)
  std::vector<std::array<double, model::kNumJoints>> joint_angle_rad;
  std::vector<std::array<double, 2 * model::kNumContacts>> grf_N;  // (fx, fy) per point, world
  std::vector<std::array<std::uint8_t, model::kNumContacts>> contact_mode;
  std::vector<std::array<double, 2>> com_m;    // whole-body CoM
  std::vector<std::array<double, 2>> com_vel_m_per_s;
  // mode switches
  std::vector<ContactEvent> events;

  void reserve(std::size_t n);
  // Appends the sample at state s with input in.
  void record(const model::Model& m, const PlantState& s, const model::PlantInput& in);
  void add_events(const EventBuffer& b);
  std::size_t size() const { return time_s.size(); }
};

}  // namespace biped::plant

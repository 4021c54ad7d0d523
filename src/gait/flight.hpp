#pragma once
// Flight phases: intervals in which no contact point touches the ground.
//
// Walking has at least one foot on the ground at every instant (Sect. 2.1's phases are double
// support and single support; there is no third). A push-off that launches the body leaves
// every heel and ball in the air, and the "swing" that follows is then a ballistic flight, not
// the inverted pendulum of App. B: the CoM's vertical velocity falls at g, the hip drops
// quickly, and the step lands early. This header finds such intervals in a recorded walk so
// that a run, a sweep point or a reproduction row can say "flight" instead of "swing".
//
//   a flight   [t_start, t_end) with every point of model::ContactPoint in ContactMode::kAir
//   t_start    the contact event at which the last point leaves the ground (or the record's
//              first sample if it starts in the air)
//   t_end      the next event at which any point touches down (or the record's last sample:
//              `landed` false)
// The times are those of the plant's contact events (CVODE root finding, not the 1 kHz
// record), so a drop from rest at height h lasts sqrt(2 h / g) to the event tolerance.
#include <vector>

#include "plant/recorder.hpp"

namespace biped::gait {

struct FlightPhase {
  double t_start_s = 0.0;
  double duration_s = 0.0;
  double takeoff_com_vy_m_per_s = 0.0;  // the CoM's vertical velocity at the sample nearest t_start
  bool landed = true;                   // false: the record ends in the air
};

struct FlightSummary {
  std::vector<FlightPhase> phases;
  double total_s = 0.0;
  double longest_s = 0.0;
  int count() const { return static_cast<int>(phases.size()); }
};

// The flight phases of a recorded trajectory, in time order. Every one is listed, however
// short (a foot bouncing off the ground for a millisecond while the other leaves it): the
// caller decides what is negligible.
FlightSummary find_flights(const plant::Trajectory& tr);

}  // namespace biped::gait

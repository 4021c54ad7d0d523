#include "gait/flight.hpp"

#include <algorithm>
#include <array>

namespace biped::gait {

namespace {

double com_vy_near(const plant::Trajectory& tr, double t) {
  const auto& ts = tr.time_s;
  auto it = std::lower_bound(ts.begin(), ts.end(), t);
  std::size_t i = static_cast<std::size_t>(it - ts.begin());
  if (i >= ts.size()) i = ts.size() - 1;
  if (i > 0 && t - ts[i - 1] < ts[i] - t) --i;
  return tr.com_vel_m_per_s[i][1];
}

}  // namespace

FlightSummary find_flights(const plant::Trajectory& tr) {
  FlightSummary out;
  if (tr.size() == 0) return out;
  // modes at the first sample, then every event in time order
  std::array<model::ContactMode, model::kNumContacts> mode{};
  for (int c = 0; c < model::kNumContacts; ++c) mode[c] = static_cast<model::ContactMode>(tr.contact_mode.front()[c]);
  auto airborne = [&] {
    return std::all_of(mode.begin(), mode.end(), [](model::ContactMode m) { return m == model::ContactMode::kAir; });
  };
  const double t0 = tr.time_s.front(), t_last = tr.time_s.back();
  bool in_flight = airborne();
  double start = t0;
  auto close = [&](double t_end, bool landed) {
    // events of one instant in an unlucky order (the last point leaves as another lands) are
    // not a flight
    if (!(t_end > start)) return;
    FlightPhase f;
    f.t_start_s = start;
    f.duration_s = t_end - start;
    f.takeoff_com_vy_m_per_s = com_vy_near(tr, start);
    f.landed = landed;
    out.total_s += f.duration_s;
    out.longest_s = std::max(out.longest_s, f.duration_s);
    out.phases.push_back(f);
  };
  for (const auto& e : tr.events) {
    if (e.t_s < t0 || e.point < 0 || e.point >= model::kNumContacts) continue;
    mode[e.point] = e.to;
    const bool now = airborne();
    if (now && !in_flight) start = e.t_s;
    if (!now && in_flight) close(e.t_s, true);
    in_flight = now;
  }
  if (in_flight) close(t_last, false);
  return out;
}

}  // namespace biped::gait

// The passive run: see passive_run.hpp.
#include "plant/passive_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ctime>
#include <exception>
#include <stdexcept>

namespace biped::plant {

namespace {

// CPU time of the calling thread (one run per thread in a sweep, so this is the run's own).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kFailed: return "failed";
  }
  return "unknown";
}

PassiveRunResult run_passive(const model::Model& model, const IntegratorSettings& integrator,
                             const PlantState& initial, const PassiveRunSettings& settings) {
  if (!(std::isfinite(settings.duration_s) && settings.duration_s > 0.0))
    throw std::invalid_argument(
        fmt::format("run_passive: duration_s = {}; expected a finite number > 0", settings.duration_s));
  if (!(std::isfinite(settings.record_rate_Hz) && settings.record_rate_Hz > 0.0))
    throw std::invalid_argument(fmt::format(
        "run_passive: record_rate_Hz = {}; expected a finite number > 0", settings.record_rate_Hz));

  const double t_start = thread_cpu_seconds();
  PassiveRunResult r;
  const model::PlantInput zero;  // u = 0, no stance variants
  PlantState s = initial;
  const double t0 = initial.t_s;

  // 1. the recording grid: t₀ + k / rate, k = 0 … n, the last one clipped to the duration
  const double dt = 1.0 / settings.record_rate_Hz;
  const long n = static_cast<long>(std::ceil(settings.duration_s * settings.record_rate_Hz - 1e-9));
  r.trajectory.reserve(static_cast<std::size_t>(n) + 1);
  r.trajectory.record(model, s, zero);

  // 2. advance one interval at a time, recording after each
  try {
    Plant plant(model, integrator);
    EventBuffer events;
    for (long k = 1; k <= n; ++k) {
      const double t_next = (k == n) ? t0 + settings.duration_s : t0 + static_cast<double>(k) * dt;
      events.clear();
      const AdvanceResult a = plant.advance(s, zero, t_next - s.t_s, &events);
      r.trajectory.add_events(events);
      r.events_dropped += events.dropped;
      r.trajectory.record(model, s, zero);
      if (a.status != AdvanceStatus::kOk) {
        r.status = RunStatus::kFailed;
        r.message = fmt::format("integration failed at t = {:.6g} s: {}", s.t_s, plant.last_error());
        break;
      }
    }
    r.stats = plant.stats();
  } catch (const std::exception& e) {
    // a SUNDIALS call outside the integration itself failed (creation, root information)
    r.status = RunStatus::kFailed;
    r.message = fmt::format("plant error at t = {:.6g} s: {}", s.t_s, e.what());
  }

  // 3. the end
  r.final_state = s;
  r.cpu_seconds = thread_cpu_seconds() - t_start;
  return r;
}

}  // namespace biped::plant

// biped bench [CONFIG] [--set key=value ...] [--json] [--repeat N] [--against key=value ...]:
// what one walk costs.
//
// Runs the walk of CONFIG (default configs/basic_gait.yaml; controller.type must be qdmc)
// N times in this process, writing no file, and reports for the fastest run (the smallest
// CPU time, as the Google Benchmark figures of README "Performance"):
//   - CPU seconds per simulated second, the real-time factor (simulated s per CPU s), CPU
//     per landed step and per gait cycle (two steps) — the walk may fall, so the steps and
//     cycles it completed are reported with the figures, and the per-step figure is the
//     whole run's CPU over the steps that reached heel contact (the fall included);
//   - the split over the stages of a controller sample (gait::StageTiming: linearize, step
//     responses, matrices, free response, QP, plant, bookkeeping; wall-clock seconds of the
//     walking thread, with their percentages of the stages' sum and "other" = wall − sum);
//   - the controller samples and CPU per sample;
//   - CVODE's work per sample in the real plant and in the free responses (plant::PlantStats:
//     advance() calls and how many of them continued the last one, steps, RHS evaluations,
//     Jacobians, LU setups, Newton iterations, contact mode switches);
//   - peak memory of the process (getrusage ru_maxrss) before and after the walks;
//   - the first steps' descriptors (S, T, V_TO), so an approximation option's effect on
//     the gait can be read beside its effect on CPU (--set controller.move_blocks=4 ...).
// Every repeat must give the same steps bit for bit (the walk is deterministic); the report
// says whether it did.
//
// --against key=value (repeatable): a baseline, the same config with these overrides on top
// (say, the straightforward method: --against integrator.linear_solver=eigen_lu). Its walks
// alternate with the main ones (main, baseline, main, ...), so that both see the machine in
// the same state, and the report adds the baseline's figures and the ratios baseline / main of
// CPU per simulated second and per cycle, with both walks' outcome and mean step length, step
// time and V_TO over their landed steps from the third on. A rounding-level difference makes
// another walk (README "Performance"): judge the gait figures over many starts
// (scripts/walk_robustness.py --compare), not by this one pair.
//
// Exit codes (app/commands.hpp): 0 the walks ran (walked or fell: a fall is a figure, not a
// failure of the benchmark); 1 a walk failed numerically; 2 bad input (config, flag, a
// controller other than qdmc).
#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/json.hpp"
#include "config/error.hpp"
#include "config/run_config.hpp"
#include "gait/walker.hpp"
#include "store/walk_start.hpp"

namespace biped::app {

namespace {

long peak_rss_kib() {
  rusage ru{};
  if (getrusage(RUSAGE_SELF, &ru) != 0) return -1;
  return ru.ru_maxrss;  // Linux: KiB
}

struct Stage {
  const char* name;
  double seconds;
};

std::vector<Stage> stages_of(const gait::StageTiming& t) {
  return {{"linearize", t.linearize_s},   {"step_response", t.step_response_s}, {"matrices", t.matrices_s},
          {"free_response", t.free_response_s}, {"qp", t.qp_s},                   {"plant", t.plant_s},
          {"bookkeeping", t.bookkeeping_s}};
}

// One walk's figures.
struct RunFigures {
  double cpu_s = 0, wall_s = 0, t_end_s = 0;
  long samples = 0;
  int steps_landed = 0;     // steps that reached heel contact
  int steps_complete = 0;   // ... whose double support ended too
  int cycles = 0;           // complete gait cycles (the walker's count)
  std::string status, message;
  gait::StageTiming timing;
  plant::PlantStats plant, prediction;
  std::vector<gait::StepRecord> steps;
};

bool same_steps(const std::vector<gait::StepRecord>& a, const std::vector<gait::StepRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].t_toe_off_s != b[i].t_toe_off_s || a[i].t_heel_contact_s != b[i].t_heel_contact_s ||
        a[i].step_length_m != b[i].step_length_m || a[i].push_off_speed_m_per_s != b[i].push_off_speed_m_per_s)
      return false;
  return true;
}

double ratio(double a, double b) { return b > 0 ? a / b : std::nan(""); }

struct Report {
  std::string config;
  std::vector<std::string> overrides;
  std::vector<std::string> against;  // the baseline's extra overrides (a baseline report)
  int repeat = 1;
  bool identical = true;
  std::vector<double> cpu_each_s;
  RunFigures best;
  long rss_before_kib = 0, rss_after_kib = 0;
  // derived
  double cpu_per_sim_s = 0, real_time_factor = 0, cpu_per_step_s = 0, cpu_per_cycle_s = 0, cpu_per_sample_ms = 0;
};

Report derive(Report r) {
  const RunFigures& b = r.best;
  r.cpu_per_sim_s = ratio(b.cpu_s, b.t_end_s);
  r.real_time_factor = ratio(b.t_end_s, b.cpu_s);
  r.cpu_per_step_s = ratio(b.cpu_s, b.steps_landed);
  r.cpu_per_cycle_s = 2.0 * r.cpu_per_step_s;
  r.cpu_per_sample_ms = 1e3 * ratio(b.cpu_s, static_cast<double>(b.samples));
  return r;
}

double step_time(const gait::StepRecord& s) { return s.t_heel_contact_s - s.t_toe_off_s; }

// Means of S, T and V_TO over the landed steps from the third on (the start's transient out);
// NaN when there are none.
struct StepMeans {
  double step_length_m = std::nan(""), step_time_s = std::nan(""), push_off_speed_m_per_s = std::nan("");
  int steps = 0;
};
StepMeans step_means(const std::vector<gait::StepRecord>& steps) {
  StepMeans m;
  double s = 0, t = 0, v = 0;
  for (std::size_t i = 2; i < steps.size(); ++i) {
    if (steps[i].t_heel_contact_s <= 0) continue;
    s += steps[i].step_length_m;
    t += step_time(steps[i]);
    v += steps[i].push_off_speed_m_per_s;
    ++m.steps;
  }
  if (m.steps > 0) {
    m.step_length_m = s / m.steps;
    m.step_time_s = t / m.steps;
    m.push_off_speed_m_per_s = v / m.steps;
  }
  return m;
}

std::string comparison_json(const Report& main, const Report& base) {
  const StepMeans a = step_means(main.best.steps), b = step_means(base.best.steps);
  std::string j = "\"against\": {\"overrides\": [";
  for (std::size_t i = 0; i < base.against.size(); ++i) j += (i ? ", " : "") + json::string(base.against[i]);
  j += "], \"cpu_seconds_each\": [";
  for (std::size_t i = 0; i < base.cpu_each_s.size(); ++i) j += (i ? ", " : "") + json::number(base.cpu_each_s[i]);
  j += "], ";
  j += fmt::format("\"identical\": {}, \"status\": {}, \"t_end\": {}, \"steps_landed\": {}, \"cycles\": {}, ",
                   json::boolean(base.identical), json::string(base.best.status), json::number(base.best.t_end_s),
                   json::integer(base.best.steps_landed), json::integer(base.best.cycles));
  j += fmt::format("\"cpu_seconds\": {}, \"cpu_per_simulated_second\": {}, \"cpu_per_cycle\": {}, ",
                   json::number(base.best.cpu_s), json::number(base.cpu_per_sim_s), json::number(base.cpu_per_cycle_s));
  j += fmt::format("\"ratio_cpu_per_simulated_second\": {}, \"ratio_cpu_per_cycle\": {}, ",
                   json::number(ratio(base.cpu_per_sim_s, main.cpu_per_sim_s)),
                   json::number(ratio(base.cpu_per_cycle_s, main.cpu_per_cycle_s)));
  j += fmt::format("\"mean_step_length\": [{}, {}], \"mean_step_time\": [{}, {}], \"mean_push_off_speed\": [{}, {}]}}",
                   json::number(a.step_length_m), json::number(b.step_length_m), json::number(a.step_time_s),
                   json::number(b.step_time_s), json::number(a.push_off_speed_m_per_s),
                   json::number(b.push_off_speed_m_per_s));
  return j;
}

std::string comparison_table(const Report& main, const Report& base) {
  const StepMeans a = step_means(main.best.steps), b = step_means(base.best.steps);
  std::string t = "  against        ";
  for (const auto& o : base.against) t += fmt::format(" --set {}", o);
  t += fmt::format("\n                  (its {} walks alternating with these; CPU each:", base.repeat);
  for (double c : base.cpu_each_s) t += fmt::format(" {:.3f}", c);
  t += fmt::format(" s; steps {})\n", base.identical ? "bit-identical" : "DIFFER between runs");
  t += fmt::format("    per simulated s {:.3f} against {:.3f} CPU s: x{:.2f}\n", main.cpu_per_sim_s, base.cpu_per_sim_s,
                   ratio(base.cpu_per_sim_s, main.cpu_per_sim_s));
  t += fmt::format("    per cycle       {:.3f} against {:.3f} CPU s: x{:.2f}\n", main.cpu_per_cycle_s,
                   base.cpu_per_cycle_s, ratio(base.cpu_per_cycle_s, main.cpu_per_cycle_s));
  t += fmt::format("    outcome         {} ({} cycles) against {} ({} cycles)\n", main.best.status, main.best.cycles,
                   base.best.status, base.best.cycles);
  t += fmt::format("    steps 3 on      S {:.4f} / {:.4f} m, T {:.4f} / {:.4f} s, V_TO {:.4f} / {:.4f} m/s ({} / {} steps)\n",
                   a.step_length_m, b.step_length_m, a.step_time_s, b.step_time_s, a.push_off_speed_m_per_s,
                   b.push_off_speed_m_per_s, a.steps, b.steps);
  t += "                  (one walk each: compare gait figures over many starts, scripts/walk_robustness.py --compare)\n";
  return t;
}

std::string to_json(const Report& r) {
  const RunFigures& b = r.best;
  std::string j = "{";
  j += fmt::format("\"config\": {}, ", json::string(r.config));
  j += "\"overrides\": [";
  for (std::size_t i = 0; i < r.overrides.size(); ++i) j += (i ? ", " : "") + json::string(r.overrides[i]);
  j += "], ";
  j += fmt::format("\"repeat\": {}, ", json::integer(r.repeat));
  j += "\"cpu_seconds_each\": [";
  for (std::size_t i = 0; i < r.cpu_each_s.size(); ++i) j += (i ? ", " : "") + json::number(r.cpu_each_s[i]);
  j += "], ";
  j += fmt::format("\"identical\": {}, ", json::boolean(r.identical));
  j += fmt::format("\"status\": {}, ", json::string(b.status));
  j += fmt::format("\"message\": {}, ", json::string(b.message));
  j += fmt::format("\"t_end\": {}, ", json::number(b.t_end_s));
  j += fmt::format("\"steps_landed\": {}, ", json::integer(b.steps_landed));
  j += fmt::format("\"steps_complete\": {}, ", json::integer(b.steps_complete));
  j += fmt::format("\"cycles\": {}, ", json::integer(b.cycles));
  j += fmt::format("\"cpu_seconds\": {}, ", json::number(b.cpu_s));
  j += fmt::format("\"wall_seconds\": {}, ", json::number(b.wall_s));
  j += fmt::format("\"cpu_per_simulated_second\": {}, ", json::number(r.cpu_per_sim_s));
  j += fmt::format("\"real_time_factor\": {}, ", json::number(r.real_time_factor));
  j += fmt::format("\"cpu_per_step\": {}, ", json::number(r.cpu_per_step_s));
  j += fmt::format("\"cpu_per_cycle\": {}, ", json::number(r.cpu_per_cycle_s));
  j += fmt::format("\"samples\": {}, ", json::integer(b.samples));
  j += fmt::format("\"cpu_per_sample_ms\": {}, ", json::number(r.cpu_per_sample_ms));
  j += "\"stages\": {";
  const auto st = stages_of(b.timing);
  double sum = 0;
  for (const auto& s : st) sum += s.seconds;
  for (std::size_t i = 0; i < st.size(); ++i) j += fmt::format("{}\"{}\": {}", i ? ", " : "", st[i].name, json::number(st[i].seconds));
  j += fmt::format(", \"other\": {}", json::number(b.wall_s - sum));
  j += "}, ";
  j += "\"cvode_per_sample\": {";
  for (int w = 0; w < 2; ++w) {
    const plant::PlantStats& p = w == 0 ? b.plant : b.prediction;
    const double n = static_cast<double>(b.samples);
    j += fmt::format("{}\"{}\": {{\"advance_calls\": {}, \"continued_calls\": {}, \"steps\": {}, \"rhs_evals\": {}, "
                     "\"jac_evals\": {}, \"lin_setups\": {}, \"newton_iters\": {}, \"events\": {}}}",
                     w ? ", " : "", w ? "prediction" : "plant", json::number(p.advance_calls / n),
                     json::number(p.continued_calls / n), json::number(p.steps / n), json::number(p.rhs_evals / n),
                     json::number(p.jac_evals / n), json::number(p.lin_setups / n), json::number(p.newton_iters / n),
                     json::number(p.events / n));
  }
  j += "}, ";
  j += fmt::format("\"peak_rss_kib_before\": {}, ", json::integer(r.rss_before_kib));
  j += fmt::format("\"peak_rss_kib\": {}, ", json::integer(r.rss_after_kib));
  j += "\"steps_detail\": [";
  for (std::size_t i = 0; i < b.steps.size(); ++i) {
    const auto& s = b.steps[i];
    const bool landed = s.t_heel_contact_s > 0;
    j += fmt::format("{}{{\"swing\": \"{}\", \"step_length\": {}, \"step_time\": {}, \"push_off_speed\": {}}}",
                     i ? ", " : "", s.swing_side == 0 ? "right" : "left",
                     json::number(landed ? s.step_length_m : std::nan("")),
                     json::number(landed ? step_time(s) : std::nan("")), json::number(s.push_off_speed_m_per_s));
  }
  j += "]";
  return j + "}\n";
}

std::string to_table(const Report& r) {
  const RunFigures& b = r.best;
  std::string t = fmt::format("biped bench: {}", r.config);
  for (const auto& o : r.overrides) t += fmt::format(" --set {}", o);
  t += "\n";
  t += fmt::format("  runs            {} (figures of the fastest; CPU each:", r.repeat);
  for (double c : r.cpu_each_s) t += fmt::format(" {:.3f}", c);
  t += fmt::format(" s; steps {})\n", r.identical ? "bit-identical" : "DIFFER between runs");
  t += fmt::format("  outcome         {}{}\n", b.status, b.message.empty() ? "" : ": " + b.message);
  t += fmt::format("  simulated       {:.3f} s: {} steps landed, {} complete (with their double support), {} gait cycles\n",
                   b.t_end_s, b.steps_landed, b.steps_complete, b.cycles);
  t += fmt::format("  CPU             {:.3f} s (wall {:.3f} s)\n", b.cpu_s, b.wall_s);
  t += fmt::format("  per simulated s {:.3f} CPU s   (real-time factor {:.3f})\n", r.cpu_per_sim_s, r.real_time_factor);
  t += fmt::format("  per step        {:.3f} CPU s   (run CPU / steps landed; per cycle = 2 steps: {:.3f} s; paper: 40 s per cycle)\n",
                   r.cpu_per_step_s, r.cpu_per_cycle_s);
  t += fmt::format("  samples         {}   ({:.3f} ms CPU per sample)\n", b.samples, r.cpu_per_sample_ms);
  const auto st = stages_of(b.timing);
  double sum = 0;
  for (const auto& s : st) sum += s.seconds;
  t += "  stages (wall s of the walking thread, share of the wall time)\n";
  for (const auto& s : st)
    t += fmt::format("    {:<14}{:9.3f} s {:6.1f} %   {:8.3f} ms/sample\n", s.name, s.seconds,
                     100.0 * ratio(s.seconds, b.wall_s), 1e3 * ratio(s.seconds, static_cast<double>(b.samples)));
  t += fmt::format("    {:<14}{:9.3f} s {:6.1f} %\n", "other", b.wall_s - sum, 100.0 * ratio(b.wall_s - sum, b.wall_s));
  t += "  CVODE per sample (calls, continued, steps, RHS, Jacobians, LU setups, Newton iterations, mode switches)\n";
  for (int w = 0; w < 2; ++w) {
    const plant::PlantStats& p = w == 0 ? b.plant : b.prediction;
    const double n = static_cast<double>(b.samples);
    t += fmt::format("    {:<14}{:6.1f} {:6.1f} {:7.1f} {:7.1f} {:5.1f} {:6.1f} {:7.1f} {:5.2f}\n", w ? "free response" : "plant",
                     p.advance_calls / n, p.continued_calls / n, p.steps / n, p.rhs_evals / n, p.jac_evals / n,
                     p.lin_setups / n, p.newton_iters / n, p.events / n);
  }
  t += fmt::format("  peak memory     {:.1f} MiB (ru_maxrss; {:.1f} MiB before the first walk)\n", r.rss_after_kib / 1024.0,
                   r.rss_before_kib / 1024.0);
  t += "  first steps     ";
  const std::size_t n = std::min<std::size_t>(2, b.steps.size());
  if (n == 0) t += "none";
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = b.steps[i];
    if (i) t += "\n                  ";
    if (s.t_heel_contact_s > 0)
      t += fmt::format("{} S {:.4f} m, T {:.4f} s, V_TO {:.4f} m/s", s.swing_side == 0 ? "right" : "left ",
                       s.step_length_m, step_time(s), s.push_off_speed_m_per_s);
    else
      t += fmt::format("{} (no heel contact), V_TO {:.4f} m/s", s.swing_side == 0 ? "right" : "left ",
                       s.push_off_speed_m_per_s);
  }
  return t + "\n";
}

RunFigures run_once(const config::RunConfig& c, const gait::WalkSettings& ws) {
  const gait::StartState start = store::walk_start_of(c);
  const auto w0 = std::chrono::steady_clock::now();
  gait::WalkResult r = gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, start, ws);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  RunFigures f;
  f.cpu_s = r.cpu_seconds;
  f.wall_s = wall;
  f.t_end_s = r.t_end_s;
  f.samples = static_cast<long>(r.samples.size());
  for (const auto& s : r.steps) {
    if (s.t_heel_contact_s > 0) ++f.steps_landed;
    if (s.complete) ++f.steps_complete;
  }
  f.cycles = r.cycles_completed;
  f.status = r.status;
  f.message = r.message;
  f.timing = r.timing;
  f.plant = r.plant_stats;
  f.prediction = r.prediction_stats;
  f.steps = std::move(r.steps);
  return f;
}

// Adds the i-th walk to the report: the fastest is kept, every one must repeat the first.
void add_run(Report& rep, RunFigures f, int i) {
  rep.cpu_each_s.push_back(f.cpu_s);
  if (i == 0) {
    rep.best = std::move(f);
    return;
  }
  rep.identical = rep.identical && same_steps(rep.best.steps, f.steps) && rep.best.t_end_s == f.t_end_s;
  if (f.cpu_s < rep.best.cpu_s) rep.best = std::move(f);
}

bool load_bench_config(const std::string& path, const std::vector<std::string>& overrides, config::RunConfig& c) {
  if (!load_config(path, overrides, c)) return false;
  if (c.controller.type != config::ControllerType::kQdmc) {
    std::fprintf(stderr, "%s: controller.type: biped bench times the walking controller; expected qdmc\n",
                 path.c_str());
    return false;
  }
  return true;
}

}  // namespace

int run_bench(const BenchArgs& a) {
  config::RunConfig c, cb;
  if (!load_bench_config(a.config, a.overrides, c)) return kExitBadInput;
  const bool with_baseline = !a.against.empty();
  std::vector<std::string> base_overrides = a.overrides;
  base_overrides.insert(base_overrides.end(), a.against.begin(), a.against.end());
  if (with_baseline && !load_bench_config(a.config, base_overrides, cb)) return kExitBadInput;

  Report rep, base;
  rep.config = base.config = a.config;
  rep.overrides = a.overrides;
  base.overrides = base_overrides;
  base.against = a.against;
  rep.repeat = base.repeat = a.repeat;
  rep.rss_before_kib = peak_rss_kib();
  gait::WalkSettings ws;  // as biped simulate: the trajectory at ≥ 1 kHz
  ws.record_rate_hz = std::max(1000.0, c.simulation.record_rate_Hz);
  gait::WalkSettings wsb = ws;
  wsb.record_rate_hz = std::max(1000.0, cb.simulation.record_rate_Hz);
  bool failed = false;
  for (int i = 0; i < a.repeat; ++i) {
    RunFigures f = run_once(c, ws);
    failed = failed || f.status == "failed";
    add_run(rep, std::move(f), i);
    if (with_baseline) {  // alternating: both see the machine alike
      RunFigures g = run_once(cb, wsb);
      failed = failed || g.status == "failed";
      add_run(base, std::move(g), i);
    }
  }
  rep.rss_after_kib = peak_rss_kib();
  rep = derive(std::move(rep));
  if (with_baseline) base = derive(std::move(base));
  std::string text = a.json ? to_json(rep) : to_table(rep);
  if (with_baseline) {
    if (a.json)
      text = text.substr(0, text.rfind('}')) + ", " + comparison_json(rep, base) + "}\n";
    else
      text += comparison_table(rep, base);
  }
  std::fputs(text.c_str(), stdout);
  if (!rep.identical || (with_baseline && !base.identical))
    std::fprintf(stderr, "biped bench: the repeated walks differ: the walk is not deterministic\n");
  if (failed) std::fprintf(stderr, "biped bench: a walk failed: %s\n", rep.best.message.c_str());
  return failed ? kExitRunFailed : kExitOk;
}

}  // namespace biped::app

#include "gait/walker.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "gait/biped_plant.hpp"
#include "gait/control_step.hpp"
#include "gait/reconstruction.hpp"

namespace biped::gait {

using model::ContactMode;
using model::kNq;

const char* to_string(Phase p) {
  switch (p) {
    case Phase::kSwing: return "swing";
    case Phase::kLanding: return "landing";
    case Phase::kDoubleSupport: return "double_support";
  }
  return "unknown";
}

namespace {

// The per-sample re-plan of the swing: App. B's defaults, failures not described (discarded).
constexpr ReconstructionSettings kQuietReplan = [] {
  ReconstructionSettings s;
  s.describe_failures = false;
  return s;
}();

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool foot_in_contact(const plant::PlantState& s, int side) {
  return s.contact.mode[model::heel_of(side)] != ContactMode::kAir ||
         s.contact.mode[model::ball_of(side)] != ContactMode::kAir;
}
bool foot_sticks(const plant::PlantState& s, int side) {
  return s.contact.mode[model::heel_of(side)] == ContactMode::kStick ||
         s.contact.mode[model::ball_of(side)] == ContactMode::kStick;
}

// The fall criteria of DESIGN.md: returns a message, empty while standing.
std::string fall_check(const model::Model& m, const plant::PlantState& s, const WalkSettings& w) {
  const model::VecQd q = s.x.head<kNq>();
  const auto k = model::kinematics<double>(m.body, q);
  const double standing_hip = m.body.segment[model::kThighR].length_m + m.body.segment[model::kShankR].length_m -
                              m.body.foot.heel_local_m.y;
  const double hip_h = q[model::kHipY] - m.ground.height_m(q[model::kHipX]);
  if (hip_h < w.fall_hip_height_fraction * standing_hip)
    return "hip height " + std::to_string(hip_h) + " m below " + std::to_string(w.fall_hip_height_fraction) +
           " of its standing height " + std::to_string(standing_hip) + " m";
  if (std::fabs(q[model::kPhiTrunk]) > w.fall_trunk_angle_rad)
    return std::string("trunk ") + (q[model::kPhiTrunk] > 0 ? "backward" : "forward") + " past " +
           std::to_string(w.fall_trunk_angle_rad * 180.0 / M_PI) + " deg";
  // knees (the shanks' origins) and the head at the ground
  for (int side = 0; side < 2; ++side) {
    const auto& p = k.origin[model::shank_of(side)];
    if (p.y() < m.ground.height_m(p.x())) return std::string(side == 0 ? "right" : "left") + " knee at the ground";
  }
  return {};
}


}  // namespace

StartState start_state(const model::Model& m, const WalkingStart& w) {
  model::VecQd q0, qd0;
  walking_start_state(m, w, q0, qd0);
  StartState s;
  s.state = plant::make_state(m, q0, qd0);
  s.stance_side = w.stance_side;
  return s;
}

WalkResult walk(const model::Model& m, const GaitSpec& gait, const ControllerSpec& ctrl,
                const plant::IntegratorSettings& plant_settings, const WalkingStart& start,
                const WalkSettings& settings) {
  return walk(m, gait, ctrl, plant_settings, start_state(m, start), settings);
}

WalkResult walk(const model::Model& m, const GaitSpec& gait, const ControllerSpec& ctrl,
                const plant::IntegratorSettings& plant_settings, const StartState& start,
                const WalkSettings& settings) {
  using clock = std::chrono::steady_clock;
  const double cpu0 = thread_cpu_seconds();
  WalkResult res;
  plant::Plant real(m, plant_settings);
  BipedPlant bp(m, ctrl.prediction);
  ControlStep controller(bp, ctrl);

  BipedState st;
  st.s = start.state;

  const double dt = ctrl.sample_time_s;
  auto samples_of = [dt](double t_s) { return std::max(1, static_cast<int>(std::lround(t_s / dt))); };  // ≥ 1
  // the swing's horizon from App. B's step time (at the toe-off and at every re-plan)
  auto swing_samples_of = [&](double step_time_s) { return samples_of(step_time_s + ctrl.swing_time_offset_s); };
  const double dt_rec = 1.0 / settings.record_rate_hz;
  // The result's records, reserved for the longest walk (settings.max_duration_s), so that
  // the sample loop allocates nothing: one trajectory record per 1/record_rate s, one sample
  // record per sample, at most one step per two samples, and the contact events (a few per
  // step; more only when the contact chatters). Untouched reserved pages cost no memory.
  const auto max_samples_reserved = static_cast<std::size_t>(settings.max_duration_s / dt) + 2;
  res.trajectory.reserve(static_cast<std::size_t>(settings.record_rate_hz * settings.max_duration_s) + 2);
  res.trajectory.events.reserve(4 * max_samples_reserved);
  res.samples.reserve(max_samples_reserved);
  res.steps.reserve(max_samples_reserved / 2 + 2);

  // phase state
  Phase phase = Phase::kSwing;
  int swing = 1 - start.stance_side;  // swing leg (swing phase) / back leg (double support)
  int stance = start.stance_side;     // stance leg / front leg
  double phase_start = 0.0;
  int planned_samples = 0;
  int samples_in_phase = 0;
  double swing_thigh_ref_rad = 0.0;
  double speed_ref = 0.0;
  int right_contacts = 0;
  bool front_ball_landed = false;  // since the last heel contact (front_foot_flat_after_ball_contact)
  Eigen::VectorXd u = Eigen::VectorXd::Zero(bp.num_inputs());
  const auto& act = bp.actuated_joints();
  for (std::size_t i = 0; i < act.size(); ++i) u[static_cast<int>(i)] = start.u_Nm[static_cast<std::size_t>(act[i])];
  // torques that restart from zero in a new swing instead of being held as u(k-1)
  auto relax_at_toe_off = [&] {
    for (std::size_t i = 0; i < act.size(); ++i)
      if ((ctrl.relax_swing_leg_at_toe_off && act[i] / 3 == swing) ||
          (ctrl.relax_stance_ankle_at_toe_off && act[i] == model::joint_of(stance, 2)))
        u[static_cast<int>(i)] = 0.0;
  };
  relax_at_toe_off();
  model::PlantInput in = bp.plant_input(u);

  auto stance_flags = [&]() {
    std::array<bool, 2> f{};
    f[stance] = true;
    if (phase != Phase::kSwing) f[swing] = true;
    return f;
  };

  auto contact_posture = [&]() {
    ContactPosture cp;
    cp.swing_knee_flexion_rad = gait.swing_knee_flexion_at_contact_rad;
    cp.swing_ankle_rad = gait.swing_ankle_at_contact_rad;
    cp.trunk_phi_rad = -gait.trunk_angle_rad;
    return cp;
  };

  // Begins a swing phase of leg `swing` at the current state: App. B reconstruction.
  auto begin_swing = [&]() -> bool {
    phase = Phase::kSwing;
    phase_start = st.s.t_s;
    samples_in_phase = 0;
    const LegDescriptors& d = gait.leg[swing];
    const SwingStart ss = swing_start_from_state(m, st.s.x.head<kNq>(), st.s.x.tail<kNq>(), stance);
    const ContactPosture cp = contact_posture();
    Reconstruction r;
    if (d.step_time_s) {
      r = reconstruct_step_length(m, ss, cp, *d.step_time_s, ss.com_vx_m_per_s);
    } else {
      r = reconstruct_step_time(m, ss, cp, *d.step_length_m, ss.com_vx_m_per_s);
    }
    StepRecord step;
    step.swing_side = swing;
    step.t_toe_off_s = st.s.t_s;
    step.push_off_speed_m_per_s = ss.com_vx_m_per_s;
    if (!r.ok && ctrl.swing_without_reachable_contact && r.contact_posture_found && !res.steps.empty()) {
      r.step_time_s = res.steps.back().planned_step_time_s;  // the previous plan; the re-plan takes over
      r.ok = true;
      ++res.unplanned_swings;
    }
    if (!r.ok) {
      res.status = "fell";
      res.message = "no heel contact reachable from the swing start at t = " + std::to_string(st.s.t_s) +
                    " s: " + r.message;
      return false;
    }
    planned_samples = swing_samples_of(r.step_time_s);
    swing_thigh_ref_rad = r.swing_thigh_rad;
    step.planned_step_time_s = r.step_time_s;
    step.planned_step_length_m = r.step_length_m;
    step.swing_thigh_reference_deg = swing_thigh_ref_rad * 180.0 / M_PI;
    res.steps.push_back(step);
    return true;
  };

  // Begins double support (leg `stance` in front, `swing` behind).
  auto begin_double_support = [&]() -> bool {
    phase = Phase::kDoubleSupport;
    phase_start = st.s.t_s;
    samples_in_phase = 0;
    // from the heel contact itself: whole samples, the last one cut at the planned duration
    planned_samples = ctrl.samples_start_at_heel_contact
                          ? std::max(1, static_cast<int>(std::ceil(gait.double_support_time_s / dt - 1e-9)))
                          : samples_of(gait.double_support_time_s);
    const LegDescriptors& d = gait.leg[swing];  // the back leg pushes off
    if (d.push_off_speed_m_per_s) {
      speed_ref = *d.push_off_speed_m_per_s;
    } else {
      // the back leg also takes the next step: its S and T give the push-off speed
      const SwingStart ss = swing_start_predicted_at_toe_off(m, st.s.x.head<kNq>(), st.s.x.tail<kNq>(), stance,
                                                             gait.double_support_time_s);
      const Reconstruction r =
          reconstruct_push_off_speed(m, ss, contact_posture(), *d.step_length_m, *d.step_time_s);
      if (!r.ok) {
        res.status = "fell";
        res.message = "no push-off speed reconstructs the commanded step at t = " + std::to_string(st.s.t_s) +
                      " s: " + r.message;
        return false;
      }
      speed_ref = r.push_off_speed_m_per_s;
    }
    if (!res.steps.empty()) res.steps.back().push_off_reference_m_per_s = speed_ref;
    return true;
  };

  // The swing phase's limits with the swing-foot clearance (ControllerSpec) added.
  PhaseSpec swing_spec = gait.swing;
  if (ctrl.clearance_m > 0.0) {
    for (const char* name : {"swing_heel_height", "swing_ball_height"}) {
      OutputLimit l;
      parse_output_name(name, l.output);
      l.min = ctrl.clearance_m;
      l.start_fraction = ctrl.clearance_start_fraction;
      l.active_fraction = ctrl.clearance_active_fraction;
      swing_spec.limits.push_back(l);
    }
  }
  // The outputs of the optional objectives beyond Table C2 (gait_spec.hpp).
  OutputSpec swing_ankle_spec, stance_foot_spec, back_knee_spec, front_foot_spec, swing_heel_spec, swing_ball_spec;
  OutputSpec swing_shank_spec, swing_shank_rate_spec;
  parse_output_name("swing_shank_angle", swing_shank_spec);
  parse_output_name("swing_shank_rate", swing_shank_rate_spec);
  parse_output_name("swing_heel_height", swing_heel_spec);
  parse_output_name("swing_ball_height", swing_ball_spec);
  parse_output_name("swing_ankle_dorsiflexion", swing_ankle_spec);
  parse_output_name("front_foot_angle", front_foot_spec);
  parse_output_name("stance_foot_angle", stance_foot_spec);
  parse_output_name("back_knee_flexion", back_knee_spec);

  // Objectives of this sample.
  auto build_problem = [&](SampleProblem& p) {
    const PhaseSpec& ps = (phase == Phase::kSwing) ? swing_spec : gait.push_off;
    Roles roles;
    roles.swing_or_back = swing;
    roles.stance_or_front = stance;
    roles.double_support = phase != Phase::kSwing;
    const int remaining = planned_samples - samples_in_phase;
    p.min_horizon = (phase != Phase::kSwing && ctrl.push_off_min_horizon > 0) ? ctrl.push_off_min_horizon
                                                                             : ctrl.min_horizon;
    p.horizon = std::max(p.min_horizon, remaining);
    p.outputs.clear();
    p.objectives.clear();
    for (const Objective& o : ps.objectives) {
      SampleObjective so;
      so.name = &o.output.name;
      so.weight = o.weight;
      so.end_point = o.end_point;
      so.reference = o.reconstructed ? reconstructed_reference(o, speed_ref, swing_thigh_ref_rad, gait.trunk_angle_rad)
                                     : (o.trunk_reference ? gait.trunk_angle_rad : o.reference);
      p.outputs.push_back(resolve(o.output, roles));
      p.objectives.push_back(so);
    }
    auto add_objective = [&](const OutputSpec& spec, double reference, double weight, bool end_point) {
      SampleObjective so;
      so.name = &spec.name;
      so.weight = weight;
      so.end_point = end_point;
      so.reference = reference;
      p.outputs.push_back(resolve(spec, roles));
      p.objectives.push_back(so);
    };
    if (phase == Phase::kSwing && gait.swing_ankle_weight > 0.0)
      add_objective(swing_ankle_spec, gait.swing_ankle_at_contact_rad, gait.swing_ankle_weight, true);
    if (phase == Phase::kSwing && gait.stance_foot_flat_weight > 0.0)
      add_objective(stance_foot_spec, std::atan(m.ground.slope), gait.stance_foot_flat_weight, false);
    if (phase != Phase::kSwing && gait.back_knee_flexion_at_toe_off_rad > 0.0)
      add_objective(back_knee_spec, gait.back_knee_flexion_at_toe_off_rad, gait.back_knee_weight, true);
    if (phase != Phase::kSwing && gait.front_foot_flat_weight > 0.0 && !res.steps.empty() &&
        (!gait.front_foot_flat_after_ball_contact || front_ball_landed)) {
      // the front foot lowered from its heel-contact angle to flat by front_foot_flat_time_s,
      // or (front_foot_flat_after_ball_contact) kept flat from its ball's first touch-down
      const StepRecord& step = res.steps.back();
      const double flat = std::atan(m.ground.slope);
      const double phi_hc = step.x_at_contact[model::angle_coord(model::foot_of(stance))];
      const double left_s = gait.front_foot_flat_time_s - (st.s.t_s - step.t_heel_contact_s);
      add_objective(front_foot_spec, flat, gait.front_foot_flat_weight, false);
      if (!gait.front_foot_flat_after_ball_contact && left_s > 0.0 && gait.front_foot_flat_time_s > 0.0) {
        p.objectives.back().ramp_from = flat + (phi_hc - flat) * left_s / gait.front_foot_flat_time_s;
        p.objectives.back().ramp_time_s = left_s;
      }
    }
    // samples until the swing shank passes the vertical, at its present rate (0: not asked,
    // past it, or not swinging forward): the swing foot's lowest point on its arc
    int shank_vertical_in = 0;
    if (phase == Phase::kSwing && ctrl.clearance_until_shank_vertical) {
      const double phi = BipedPlant::output_value(m, resolve(swing_shank_spec, roles), st.s);
      const double rate = BipedPlant::output_value(m, resolve(swing_shank_rate_spec, roles), st.s);
      if (phi < 0.0 && rate > 0.0) shank_vertical_in = static_cast<int>(std::ceil(-phi / rate / dt)) + 1;
    }
    for (const OutputLimit& l : ps.limits) {
      const ResolvedOutput r = resolve(l.output, roles);
      if (r.quantity == Quantity::kNormalForce && st.s.contact.mode[r.index] == ContactMode::kAir) continue;
      if (r.quantity == Quantity::kCenterOfPressure) {
        // a foot on one point has its CoP there, which no move can shift in the frozen contact
        const int side = model::side_of_foot(r.index);
        if (st.s.contact.mode[model::heel_of(side)] == ContactMode::kAir ||
            st.s.contact.mode[model::ball_of(side)] == ContactMode::kAir)
          continue;
      }
      SampleObjective so;
      so.name = &l.output.name;
      so.weight = 0.0;
      so.y_min = l.min;
      so.y_max = l.max;
      if (l.active_fraction < 1.0 || l.start_fraction > 0.0) {
        int until = static_cast<int>(std::floor(l.active_fraction * planned_samples)) - samples_in_phase;
        const int from = static_cast<int>(std::ceil(l.start_fraction * planned_samples)) - samples_in_phase;
        if (phase == Phase::kSwing && r.quantity == Quantity::kPointHeight && shank_vertical_in > 0)
          until = std::max(until, std::min(shank_vertical_in, p.horizon - 1));
        if (until <= 0 || until < from) continue;  // outside its window for the whole horizon
        so.limit_samples = until;
        so.limit_from = std::max(1, from);
      }
      p.outputs.push_back(r);
      p.objectives.push_back(so);
    }
    if (phase == Phase::kSwing && ctrl.clearance_ground_m) {
      // the ground after the clearance window, to the horizon's last sample but one
      int from = 1;
      if (ctrl.clearance_m > 0.0)
        from = std::max(1, static_cast<int>(std::floor(ctrl.clearance_active_fraction * planned_samples)) -
                               samples_in_phase + 1);
      const int until = p.horizon - 1;
      if (until >= from)
        for (const OutputSpec& spec : {swing_heel_spec, swing_ball_spec}) {
          SampleObjective so;
          so.weight = 0.0;
          so.y_min = *ctrl.clearance_ground_m;
          so.limit_samples = until;
          so.limit_from = from;
          p.outputs.push_back(resolve(spec, roles));
          p.objectives.push_back(so);
        }
    }
    if (ctrl.stance_force_limits && (phase == Phase::kSwing || ctrl.push_off_force_limits)) {
      auto add_force = [&](int point) {
        if (st.s.contact.mode[point] == ContactMode::kAir) return;
        ResolvedOutput r;
        r.quantity = Quantity::kNormalForce;
        r.index = point;
        SampleObjective so;
        so.weight = 0.0;
        so.y_min = ctrl.min_normal_force_N;
        p.outputs.push_back(r);
        p.objectives.push_back(so);
      };
      add_force(model::heel_of(stance));
      add_force(model::ball_of(stance));
      if (phase != Phase::kSwing) {
        if (ctrl.back_heel_force_limit) add_force(model::heel_of(swing));
        if (ctrl.back_ball_force_limit) add_force(model::ball_of(swing));
      }
    }
  };

  // what every return reports: where the walk ended, its CPU and CVODE's work
  auto finish = [&] {
    res.t_end_s = st.s.t_s;
    res.cpu_seconds = thread_cpu_seconds() - cpu0;
    res.plant_stats = real.stats();
    res.prediction_stats = bp.prediction_stats();
  };
  if (!begin_swing()) {
    finish();
    return res;
  }
  res.trajectory.record(m, st.s, in);

  SampleProblem prob;
  plant::EventBuffer ev;
  const int max_samples = static_cast<int>(settings.max_duration_s / dt);
  for (int k = 0; k < max_samples; ++k) {
    // 1. the controller (the swing's end re-planned from the current state when asked)
    if (ctrl.replan_swing_every_sample && phase == Phase::kSwing && samples_in_phase > 0 &&
        !gait.leg[swing].step_time_s) {
      const SwingStart ss = swing_start_from_state(m, st.s.x.head<kNq>(), st.s.x.tail<kNq>(), stance);
      const Reconstruction r = reconstruct_step_time(m, ss, contact_posture(), *gait.leg[swing].step_length_m,
                                                     ss.com_vx_m_per_s, kQuietReplan);
      if (r.ok) planned_samples = samples_in_phase + swing_samples_of(r.step_time_s);
    }
    build_problem(prob);
    prob.stance = stance_flags();
    // the contact masks: the swing foot's heel and ball where the option is on in this phase
    const bool in_swing = phase == Phase::kSwing;
    const auto swing_foot_if = [&](bool on) {
      std::array<bool, model::kNumContacts> mask{};
      if (on) mask[model::heel_of(swing)] = mask[model::ball_of(swing)] = true;
      return mask;
    };
    prob.predict_in_air = swing_foot_if(in_swing && ctrl.swing_foot_predicted_in_air);
    prob.predict_until_touch_down = swing_foot_if(in_swing && ctrl.swing_prediction_ends_at_touch_down);
    prob.linearize_as_air = swing_foot_if(in_swing && ctrl.swing_ends_at_rest);
    if (!in_swing && ctrl.push_off_on_ball) prob.linearize_as_air[model::heel_of(swing)] = true;
    prob.linearize_pinned = {};
    if (!in_swing && ctrl.push_off_front_ball_pinned) prob.linearize_pinned[model::ball_of(stance)] = true;
    prob.move_suppression = move_suppression_of(ctrl, !in_swing, stance);
    prob.torque_weight = torque_weight_of(ctrl, !in_swing, stance);
    prob.step_response = phase == Phase::kSwing ? ctrl.step_response : ctrl.push_off_step_response;
    prob.linearization = phase == Phase::kSwing ? ctrl.linearization : ctrl.push_off_linearization;
    prob.free_response_along_plan =
        phase == Phase::kSwing ? ctrl.free_response_along_last_plan : ctrl.push_off_free_response_along_last_plan;
    prob.phase_start = samples_in_phase == 0;
    SampleRecord rec;
    rec.t_s = st.s.t_s;
    rec.phase = phase;
    rec.horizon = prob.horizon;
    if (!controller.step(st, u, prob, rec, res.timing)) {
      res.status = "failed";
      res.message = "controller at t = " + std::to_string(st.s.t_s) + " s: " + controller.last_error();
      break;
    }
    res.samples.push_back(rec);
    in = bp.plant_input(u);
    in.stance = stance_flags();

    // 2. the plant over one sample, recording at the record rate, stopping at every event
    const auto t_plant = clock::now();
    // with samples_start_at_heel_contact the sample across the planned double-support end is
    // cut there (the samples after it, with double_support_ends_at_toe_off, are whole again)
    const double ds_end_s = phase_start + gait.double_support_time_s;
    const double t_end = (ctrl.samples_start_at_heel_contact && phase == Phase::kDoubleSupport &&
                          st.s.t_s < ds_end_s - 1e-12)
                             ? std::min(st.s.t_s + dt, ds_end_s)
                             : st.s.t_s + dt;
    bool failed = false;
    bool heel_contact = false, stuck = false;
    double t_event_hc = 0.0;
    double step_len_at_hc = 0.0;
    while (st.s.t_s < t_end - 1e-12) {
      const double next_rec = std::min(t_end, (std::floor(st.s.t_s / dt_rec + 1e-9) + 1.0) * dt_rec);
      ev.clear();
      const auto r = real.advance(st.s, in, next_rec - st.s.t_s, &ev, /*stop_at_event=*/true);
      if (r.status != plant::AdvanceStatus::kOk) {
        res.status = "failed";
        res.message = "plant at t = " + std::to_string(st.s.t_s) + " s: " + real.last_error();
        failed = true;
        break;
      }
      res.trajectory.add_events(ev);
      for (int e = 0; e < ev.count; ++e) {
        const auto& x = ev.events[e];
        const int side = (x.point == model::kHeelL || x.point == model::kBallL) ? model::kLeft : model::kRight;
        const bool touches_down = x.from == ContactMode::kAir;
        const bool comes_to_rest = x.to == ContactMode::kStick;
        if (phase != Phase::kSwing && x.point == model::ball_of(stance) && touches_down) front_ball_landed = true;
        if (phase == Phase::kSwing && side == swing && !heel_contact &&
            (touches_down || (ctrl.swing_ends_at_rest && comes_to_rest))) {
          // a touch-down ends the swing only in front of the stance foot: a toe that brushes
          // the ground behind it (foot clearance) is a scuff and the swing goes on
          const model::VecQd q = st.s.x.head<kNq>();
          const double x_heel_sw = model::contact_point_position(m, q, model::heel_of(swing)).x();
          const double x_ball_st = model::contact_point_position(m, q, model::ball_of(stance)).x();
          if (x_heel_sw <= x_ball_st) {
            if (touches_down) ++res.scuffs;
            continue;
          }
          if (ctrl.swing_ends_at_rest && !comes_to_rest) {
            ++res.brushes;  // touched down sliding: the swing goes on until a point rests
            continue;
          }
          heel_contact = true;
          t_event_hc = x.t_s;
          if (ctrl.swing_ends_at_rest) res.steps.back().t_stick_s = x.t_s;
          step_len_at_hc = model::contact_point_position(m, q, model::heel_of(swing)).x() -
                           model::contact_point_position(m, q, model::heel_of(stance)).x();
          for (int i = 0; i < model::kNx; ++i) res.steps.back().x_at_contact[i] = st.s.x[i];
        }
      }
      if (heel_contact && ctrl.samples_start_at_heel_contact) break;  // the sample ends here
      if (!r.stopped_at_event || std::fabs(st.s.t_s - next_rec) < 1e-12) res.trajectory.record(m, st.s, in);
    }
    res.timing.plant_s += std::chrono::duration<double>(clock::now() - t_plant).count();
    if (failed) break;
    ++samples_in_phase;

    // 3. phase transitions (at the sample boundary, which is the heel contact itself with
    //    samples_start_at_heel_contact; event times are exact)
    const auto t_book = clock::now();
    if (heel_contact) {
      StepRecord& step = res.steps.back();
      step.t_heel_contact_s = t_event_hc;
      step.step_length_m = step_len_at_hc;
      if (swing == model::kRight && ++right_contacts > gait.cycles) break;
      // double-support control begins at heel contact (its planned duration counts from
      // here); the double support itself is measured from the landed foot's zero velocity
      std::swap(swing, stance);  // the landed leg is now in front
      front_ball_landed = false;
      if (!begin_double_support()) break;
      stuck = true;
    }
    if (phase != Phase::kSwing && st.s.contact.mode[model::ball_of(stance)] != ContactMode::kAir)
      front_ball_landed = true;  // the front foot flat (front_foot_flat_after_ball_contact)
    if (phase == Phase::kDoubleSupport && res.steps.back().t_stick_s == 0.0 && foot_sticks(st.s, stance))
      res.steps.back().t_stick_s = st.s.t_s;
    if (!stuck && phase == Phase::kDoubleSupport) {
      const bool back_off = !foot_in_contact(st.s, swing);
      const int clock_samples = ctrl.double_support_ends_at_toe_off ? 2 * planned_samples : planned_samples;
      if (back_off || samples_in_phase >= clock_samples) {
        if (!res.steps.empty()) {
          res.steps.back().t_next_toe_off_s = st.s.t_s;
          res.steps.back().complete = true;
        }
        if (!begin_swing()) break;
        relax_at_toe_off();
      }
    }
    const std::string fell = fall_check(m, st.s, settings);
    res.timing.bookkeeping_s += std::chrono::duration<double>(clock::now() - t_book).count();
    if (!fell.empty()) {
      res.status = "fell";
      res.message = fell + " at t = " + std::to_string(st.s.t_s) + " s";
      break;
    }
  }
  res.cycles_completed = std::max(0, right_contacts - 1);
  if (res.status == "walked" && right_contacts <= gait.cycles) {
    res.status = "failed";
    res.message = "time limit of " + std::to_string(settings.max_duration_s) + " s reached";
  }
  finish();
  return res;
}

}  // namespace biped::gait

// biped model [CONFIG] [--set key=value ...] [--json]: the body the config describes.
//
// Prints, per segment, mass (kg), length (m), centre of mass in the segment frame (m) and
// moment of inertia about it (kg m²); the foot contact points relative to the ankle (m); per
// joint the passive stiffness K (N m/rad) and damping D (N m s/rad), neutral angle and range
// of motion (deg) and whether it is actuated; the total mass and the standing height. With
// --json, the same as one JSON object on stdout (SI units, angles in degrees as the keys
// say). A config error goes to stderr and the exit code is 2.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/json.hpp"
#include "config/error.hpp"
#include "config/run_config.hpp"

namespace biped::app {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// physics.riener_edrich's names, as the config spells them
const char* human_passive_name(model::HumanPassiveJoints h) {
  switch (h) {
    case model::HumanPassiveJoints::kNone: return "none";
    case model::HumanPassiveJoints::kHipsKnees: return "hips_knees";
    case model::HumanPassiveJoints::kAnkles: return "ankles";
    case model::HumanPassiveJoints::kAll: return "all";
  }
  return "?";
}

std::string to_json(const config::RunConfig& c) {
  const model::BodyParams& b = c.model.body;
  std::string s = "{\n";
  s += fmt::format("  \"source\": {},\n", c.source_path.empty() ? "null" : json::string(c.source_path));
  s += fmt::format("  \"body_mass_kg\": {},\n", json::number(c.body_mass_kg));
  s += fmt::format("  \"body_height_m\": {},\n", json::number(b.height_m));
  s += fmt::format("  \"total_mass_kg\": {},\n", json::number(b.total_mass_kg()));
  s += fmt::format("  \"standing_height_m\": {},\n", json::number(b.standing_height_m()));
  s += fmt::format("  \"head_top_above_hip_m\": {},\n", json::number(b.head_top_above_hip_m));
  s += "  \"segments\": [\n";
  for (int i = 0; i < model::kNumSegments; ++i) {
    const model::SegmentParams& g = b.segment[i];
    s += fmt::format(
        "    {{\"name\": {}, \"mass_kg\": {}, \"length_m\": {}, \"com_local_m\": {}, "
        "\"inertia_kgm2\": {}}}{}\n",
        json::string(model::kSegmentNames[i]), json::number(g.mass_kg), json::number(g.length_m),
        json::pair(g.com_local_m.x, g.com_local_m.y), json::number(g.inertia_kgm2),
        i + 1 < model::kNumSegments ? "," : "");
  }
  s += "  ],\n";
  s += fmt::format("  \"foot\": {{\"heel_local_m\": {}, \"ball_local_m\": {}, \"toe_local_m\": {}}},\n",
                   json::pair(b.foot.heel_local_m.x, b.foot.heel_local_m.y),
                   json::pair(b.foot.ball_local_m.x, b.foot.ball_local_m.y),
                   json::pair(b.foot.toe_local_m.x, b.foot.toe_local_m.y));
  s += "  \"joints\": [\n";
  for (int i = 0; i < model::kNumJoints; ++i) {
    const model::JointParams& j = c.model.joints[i];
    const std::string stance =
        j.has_stance_variant
            ? fmt::format("{{\"stiffness_Nm_per_rad\": {}, \"damping_Nms_per_rad\": {}}}",
                          json::number(j.stance.stiffness_Nm_per_rad),
                          json::number(j.stance.damping_Nms_per_rad))
            : "null";
    s += fmt::format(
        "    {{\"name\": {}, \"actuated\": {}, \"stiffness_Nm_per_rad\": {}, "
        "\"damping_Nms_per_rad\": {}, \"neutral_deg\": {}, \"range_deg\": {}, "
        "\"stop_stiffness_Nm_per_rad\": {}, \"stop_smoothing_deg\": {}, \"stop_damping_Nms_per_rad\": {}, "
        "\"stance\": {}}}{}\n",
        json::string(model::kJointNames[i]), json::boolean(j.actuated),
        json::number(j.passive.stiffness_Nm_per_rad), json::number(j.passive.damping_Nms_per_rad),
        json::number(j.neutral_rad * kRadToDeg),
        json::pair(j.min_rad * kRadToDeg, j.max_rad * kRadToDeg),
        json::number(j.stop_stiffness_Nm_per_rad), json::number(j.stop_smoothing_rad * kRadToDeg),
        json::number(j.stop_damping_Nms_per_rad), stance, i + 1 < model::kNumJoints ? "," : "");
  }
  s += "  ],\n";
  const model::ContactParams& k = c.model.contact;
  s += fmt::format(
      "  \"contact\": {{\"stiffness_x_N_per_m\": {}, \"stiffness_y_N_per_m\": {}, "
      "\"damping_x_Ns_per_m\": {}, \"damping_y_Ns_per_m\": {}, \"friction\": {}, "
      "\"normal_damper_pulls\": {}, \"enabled\": {}}},\n",
      json::number(k.stiffness_x_N_per_m), json::number(k.stiffness_y_N_per_m),
      json::number(k.damping_x_Ns_per_m), json::number(k.damping_y_Ns_per_m), json::number(k.friction),
      json::boolean(k.normal_damper_pulls), json::boolean(k.enabled));
  s += fmt::format("  \"riener_edrich\": {},\n", json::string(human_passive_name(c.model.riener_edrich)));
  s += fmt::format("  \"ground_slope\": {},\n", json::number(c.model.ground.slope));
  s += fmt::format("  \"gravity_m_per_s2\": {}\n", json::number(c.model.gravity_m_per_s2));
  s += "}\n";
  return s;
}

// ---- the table ----

std::string to_table(const config::RunConfig& c) {
  const model::BodyParams& b = c.model.body;
  std::string s;
  s += fmt::format("biped model: {}\n",
                   c.source_path.empty() ? std::string("built-in defaults") : c.source_path);
  s += fmt::format(
      "body: Winter (Dempster) proportions scaled to {:.2f} kg, {:.3f} m, then the config's "
      "overrides\n\n",
      c.body_mass_kg, b.height_m);

  s += fmt::format("{:<10} {:>9} {:>9} {:>9} {:>9} {:>10}\n", "segment", "mass", "length", "com x",
                   "com y", "inertia");
  s += fmt::format("{:<10} {:>9} {:>9} {:>9} {:>9} {:>10}\n", "", "kg", "m", "m", "m", "kg m²");
  for (int i = 0; i < model::kNumSegments; ++i) {
    const model::SegmentParams& g = b.segment[i];
    s += fmt::format("{:<10} {:>9.3f} {:>9.4f} {:>9.4f} {:>9.4f} {:>10.5f}\n", model::kSegmentNames[i],
                     g.mass_kg, g.length_m, g.com_local_m.x, g.com_local_m.y, g.inertia_kgm2);
  }

  s += fmt::format("\n{:<10} {:>9} {:>9}   (relative to the ankle, foot frame)\n", "foot point",
                   "x m", "y m");
  const std::pair<const char*, model::Vec2d> points[] = {
      {"heel", b.foot.heel_local_m}, {"ball", b.foot.ball_local_m}, {"toe", b.foot.toe_local_m}};
  for (const auto& [name, p] : points) s += fmt::format("{:<10} {:>9.4f} {:>9.4f}\n", name, p.x, p.y);

  s += fmt::format("\n{:<12} {:>8} {:>9} {:>11} {:>8} {:>17} {:>9} {:>15}\n", "joint", "actuated",
                   "K", "D", "neutral", "range", "stop K", "stance K, D");
  s += fmt::format("{:<12} {:>8} {:>9} {:>11} {:>8} {:>17} {:>9} {:>15}\n", "", "", "N m/rad",
                   "N m s/rad", "deg", "deg", "N m/rad", "");
  for (int i = 0; i < model::kNumJoints; ++i) {
    const model::JointParams& j = c.model.joints[i];
    const std::string range =
        fmt::format("[{:.1f}, {:.1f}]", j.min_rad * kRadToDeg, j.max_rad * kRadToDeg);
    const std::string stance = j.has_stance_variant ? fmt::format("{:g}, {:g}", j.stance.stiffness_Nm_per_rad,
                                                                  j.stance.damping_Nms_per_rad)
                                                    : "-";
    s += fmt::format("{:<12} {:>8} {:>9.3g} {:>11.3g} {:>8.1f} {:>17} {:>9.4g} {:>15}\n",
                     model::kJointNames[i], j.actuated ? "yes" : "no",
                     j.passive.stiffness_Nm_per_rad, j.passive.damping_Nms_per_rad,
                     j.neutral_rad * kRadToDeg, range, j.stop_stiffness_Nm_per_rad, stance);
  }

  s += fmt::format("\nhuman passive moments (Riener & Edrich 1999, added to K): {}\n",
                   human_passive_name(c.model.riener_edrich));
  s += fmt::format("\ntotal mass       {:.2f} kg\n", b.total_mass_kg());
  s += fmt::format("standing height  {:.3f} m   (sole to the top of the head, neutral posture)\n",
                   b.standing_height_m());
  // no trailing blanks
  std::string trimmed;
  std::size_t start = 0;
  while (start < s.size()) {
    const std::size_t end = s.find('\n', start);
    std::string line = s.substr(start, end - start);
    line.erase(line.find_last_not_of(' ') + 1);
    trimmed += line + "\n";
    start = end + 1;
  }
  return trimmed;
}

}  // namespace

int run_model(const ModelArgs& a) {
  config::RunConfig c;
  if (!load_config(a.config, a.overrides, c)) return kExitBadInput;
  const std::string out = a.json ? to_json(c) : to_table(c);
  std::fputs(out.c_str(), stdout);
  return kExitOk;
}

}  // namespace biped::app

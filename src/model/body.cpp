#include "model/body.hpp"

#include <cmath>

namespace biped::model {

double BodyParams::total_mass_kg() const {
  double m = 0.0;
  for (const auto& s : segment) m += s.mass_kg;
  return m;
}

double BodyParams::standing_height_m() const {
  const double sole = std::fmax(-foot.heel_local_m.y, -foot.ball_local_m.y);
  return sole + segment[kShankR].length_m + segment[kThighR].length_m + head_top_above_hip_m;
}

BodyParams winter_body(double mass_kg, double height_m) {
  const double M = mass_kg;
  const double H = height_m;
  BodyParams b;
  b.height_m = H;

  SegmentParams hat;
  hat.mass_kg = 0.678 * M;
  hat.length_m = 0.288 * H;
  hat.com_local_m = {0.0, 0.626 * hat.length_m};
  hat.inertia_kgm2 = hat.mass_kg * std::pow(0.496 * hat.length_m, 2);

  SegmentParams thigh;
  thigh.mass_kg = 0.100 * M;
  thigh.length_m = 0.245 * H;
  thigh.com_local_m = {0.0, -0.433 * thigh.length_m};
  thigh.inertia_kgm2 = thigh.mass_kg * std::pow(0.323 * thigh.length_m, 2);

  SegmentParams shank;
  shank.mass_kg = 0.0465 * M;
  shank.length_m = 0.246 * H;
  shank.com_local_m = {0.0, -0.433 * shank.length_m};
  shank.inertia_kgm2 = shank.mass_kg * std::pow(0.302 * shank.length_m, 2);

  FootGeometry f;
  f.heel_local_m = {-0.0332 * H, -0.039 * H};
  f.ball_local_m = {0.0868 * H, -0.039 * H};
  f.toe_local_m = {0.1184 * H, -0.039 * H};

  SegmentParams foot;
  foot.mass_kg = 0.0145 * M;
  foot.com_local_m = {0.0426 * H, -0.0195 * H};
  const double ankle_ball = std::hypot(f.ball_local_m.x, f.ball_local_m.y);
  foot.length_m = ankle_ball;
  foot.inertia_kgm2 = foot.mass_kg * std::pow(0.475 * ankle_ball, 2);

  b.segment[kTrunk] = hat;
  b.segment[kThighR] = b.segment[kThighL] = thigh;
  b.segment[kShankR] = b.segment[kShankL] = shank;
  b.segment[kFootR] = b.segment[kFootL] = foot;
  b.foot = f;
  // Landmarks (Winter Fig. 4.1): hip 0.530 H, so the head's top is 0.470 H above the hip.
  b.head_top_above_hip_m = 0.470 * H;
  return b;
}

}  // namespace biped::model

#pragma once
// Segment inertial parameters and foot geometry (Sect. 2.1 of the paper; App. C).
//
// Deviation from the paper: the paper scales segments to an 80 kg, 1.90 m male with the
// regression equations of Chandler et al. (1975), which we do not have. The default here is
// Winter's table of Dempster's proportions (Winter, Biomechanics and Motor Control of Human
// Movement, Table 4.1 and Fig. 4.1), scaled by body mass M and height H:
//
//   segment  mass/M   length        CoM from proximal / length   radius of gyration / length
//   HAT      0.678    0.288 H       0.626 (above the hip)         0.496
//   thigh    0.100    0.245 H       0.433                          0.323
//   shank    0.0465   0.246 H       0.433                          0.302
//   foot     0.0145   —             0.0426 H ahead, 0.0195 H below the ankle
//                                   gyration 0.475 × |ankle → ball| (Winter's foot segment
//                                   runs from the malleolus to metatarsal II)
//
// Foot points, scaled from a 1.90 m body (gait2d / Winter): ankle 0.039 H above the sole,
// heel 0.0332 H behind the ankle, ball 0.0868 H ahead, toe tip 0.1184 H ahead.
// Every value can be overridden from the config (see config/), and `biped model` prints them.
//
// Local frames: each segment's origin is its proximal joint (the hip for the trunk and the
// thighs, the knee for a shank, the ankle for a foot); at φ = 0 the local x axis points
// forward and y up, so a leg segment hangs along −y and the trunk stands along +y.
#include <array>
#include <string>

#include "model/types.hpp"

namespace biped::model {

struct Vec2d {
  double x = 0.0;
  double y = 0.0;
};

struct SegmentParams {
  double mass_kg = 0.0;
  double length_m = 0.0;       // proximal joint to distal joint (trunk: hip to shoulder)
  Vec2d com_local_m;           // centre of mass in the segment's local frame
  double inertia_kgm2 = 0.0;   // moment of inertia about the centre of mass
};

struct FootGeometry {
  Vec2d heel_local_m;  // heel contact point, relative to the ankle, foot frame
  Vec2d ball_local_m;  // ball (metatarsal head) contact point
  Vec2d toe_local_m;   // toe tip (drawing only)

  // The contact point c (ContactPoint: a heel or a ball) in its foot's frame.
  const Vec2d& contact_local_m(int c) const {
    return (c == kHeelR || c == kHeelL) ? heel_local_m : ball_local_m;
  }
};

struct BodyParams {
  std::array<SegmentParams, kNumSegments> segment{};
  FootGeometry foot{};
  double head_top_above_hip_m = 0.0;  // drawing and standing height only
  double height_m = 0.0;              // nominal body height that the defaults were scaled from

  double total_mass_kg() const;
  // Height from the sole to the top of the head in the neutral standing posture.
  double standing_height_m() const;
};

// Winter's (Dempster) proportions scaled to the given body mass and height.
BodyParams winter_body(double mass_kg, double height_m);

}  // namespace biped::model

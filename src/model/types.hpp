#pragma once
// Indices, sizes and conventions shared by every layer of biped.
//
// Conventions (stated once, used everywhere):
//   * SI units inside (m, kg, s, N, N m, rad). Degrees appear only at the YAML edge and in
//     printed tables; names carry the unit where a number has one.
//   * World frame: x forward (direction of walking), y up, gravity −y.
//   * Generalized coordinates q (9): hip x, hip y, then seven ABSOLUTE segment angles from
//     the vertical, positive counter-clockwise (a leg segment with φ > 0 points forward of
//     the joint above it; the trunk with φ > 0 leans BACKWARD).
//   * Joint angle θ = φ_distal − φ_proximal, so: hip θ > 0 is flexion (thigh ahead of the
//     trunk), knee θ < 0 is flexion (as in the paper's Fig. 6), ankle θ > 0 is dorsiflexion.
//   * Joint moment M (active or passive) acts on the distal segment, positive in the
//     direction of increasing θ (its reaction, −M, acts on the proximal segment). Joint
//     power is M·θ̇.
#include <array>
#include <cstdint>

namespace biped::model {

inline constexpr int kNq = 9;         // generalized coordinates
inline constexpr int kNx = 2 * kNq;   // state (q, q̇)
inline constexpr int kNumSegments = 7;
inline constexpr int kNumJoints = 6;  // actuated-able joints: hips, knees, ankles
inline constexpr int kNumContacts = 4;

enum Segment : int { kTrunk = 0, kThighR, kShankR, kFootR, kThighL, kShankL, kFootL };
enum Coord : int {
  kHipX = 0, kHipY, kPhiTrunk, kPhiThighR, kPhiShankR, kPhiFootR, kPhiThighL, kPhiShankL, kPhiFootL
};
enum Side : int { kRight = 0, kLeft = 1 };
enum Joint : int { kHipR = 0, kKneeR, kAnkleR, kHipL, kKneeL, kAnkleL };
enum ContactPoint : int { kHeelR = 0, kBallR, kHeelL, kBallL };

// The coordinate index of a segment's angle.
constexpr int angle_coord(int segment) { return kPhiTrunk + segment; }
// Parent segment in the planar tree (−1: attached to the floating hip point).
constexpr std::array<int, kNumSegments> kParent = {-1, -1, kThighR, kShankR, -1, kThighL, kShankL};
// Proximal and distal segment of each joint.
constexpr std::array<int, kNumJoints> kJointProximal = {kTrunk, kThighR, kShankR, kTrunk, kThighL, kShankL};
constexpr std::array<int, kNumJoints> kJointDistal = {kThighR, kShankR, kFootR, kThighL, kShankL, kFootL};
// The foot segment carrying each contact point, and whether it is the heel.
constexpr std::array<int, kNumContacts> kContactSegment = {kFootR, kFootR, kFootL, kFootL};

constexpr int joint_of(int side, int j /*0 hip, 1 knee, 2 ankle*/) { return 3 * side + j; }
constexpr int thigh_of(int side) { return side == kRight ? kThighR : kThighL; }
constexpr int shank_of(int side) { return side == kRight ? kShankR : kShankL; }
constexpr int foot_of(int side) { return side == kRight ? kFootR : kFootL; }
constexpr int heel_of(int side) { return side == kRight ? kHeelR : kHeelL; }
constexpr int ball_of(int side) { return side == kRight ? kBallR : kBallL; }
constexpr int side_of_foot(int foot) { return foot == kFootL ? kLeft : kRight; }

inline constexpr std::array<const char*, kNumSegments> kSegmentNames = {
    "trunk", "thigh_r", "shank_r", "foot_r", "thigh_l", "shank_l", "foot_l"};
inline constexpr std::array<const char*, kNumJoints> kJointNames = {
    "right_hip", "right_knee", "right_ankle", "left_hip", "left_knee", "left_ankle"};
inline constexpr std::array<const char*, kNumContacts> kContactNames = {
    "heel_r", "ball_r", "heel_l", "ball_l"};
inline constexpr std::array<const char*, kNq> kCoordNames = {
    "hip_x", "hip_y", "phi_trunk", "phi_thigh_r", "phi_shank_r", "phi_foot_r",
    "phi_thigh_l", "phi_shank_l", "phi_foot_l"};

}  // namespace biped::model

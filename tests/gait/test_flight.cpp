// Flight phases (gait/flight.hpp): on hand-made records whose answers are known, and on the
// plant's passive drop, whose flight lasts sqrt(2 h / g) (free fall from rest).
#include <gtest/gtest.h>

#include <cmath>

#include "gait/flight.hpp"
#include "model/dynamics.hpp"
#include "plant/passive_run.hpp"

using namespace biped;
using model::ContactMode;

namespace {

// A 1 kHz record over [0, 1] s: the CoM's vertical velocity is t (so the take-off velocity
// names the sample), the contact modes at t = 0 are `initial`.
plant::Trajectory record(std::array<std::uint8_t, model::kNumContacts> initial) {
  plant::Trajectory tr;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-3;
    tr.time_s.push_back(t);
    tr.com_vel_m_per_s.push_back({1.0, t});
    tr.contact_mode.push_back(initial);
  }
  return tr;
}

void event(plant::Trajectory& tr, double t, model::ContactPoint p, ContactMode from, ContactMode to) {
  tr.events.push_back({t, p, from, to});
}

constexpr auto kStick = static_cast<std::uint8_t>(ContactMode::kStick);

}  // namespace

TEST(GaitFlight, NoneWhileAPointStaysOnTheGround) {
  plant::Trajectory tr = record({kStick, kStick, 0, 0});
  // the right foot rolls onto its ball; the left foot touches down and the right one leaves
  event(tr, 0.20, model::kHeelR, ContactMode::kStick, ContactMode::kAir);
  event(tr, 0.40, model::kHeelL, ContactMode::kAir, ContactMode::kStick);
  event(tr, 0.45, model::kBallR, ContactMode::kStick, ContactMode::kSlideForward);
  event(tr, 0.50, model::kBallR, ContactMode::kSlideForward, ContactMode::kAir);
  // the left foot rolls onto its ball; then at one instant its ball leaves as the right heel
  // lands, the leaving listed first
  event(tr, 0.60, model::kBallL, ContactMode::kAir, ContactMode::kStick);
  event(tr, 0.65, model::kHeelL, ContactMode::kStick, ContactMode::kAir);
  event(tr, 0.70, model::kBallL, ContactMode::kStick, ContactMode::kAir);
  event(tr, 0.70, model::kHeelR, ContactMode::kAir, ContactMode::kStick);
  const gait::FlightSummary f = gait::find_flights(tr);
  EXPECT_EQ(f.count(), 0);
  EXPECT_EQ(f.total_s, 0.0);
  EXPECT_EQ(f.longest_s, 0.0);
}

TEST(GaitFlight, IntervalsBetweenTheLastLiftOffAndTheFirstTouchDown) {
  plant::Trajectory tr = record({kStick, kStick, 0, 0});
  event(tr, 0.2004, model::kHeelR, ContactMode::kStick, ContactMode::kAir);
  event(tr, 0.3002, model::kBallR, ContactMode::kStick, ContactMode::kAir);       // flight 1 begins
  event(tr, 0.4903, model::kBallL, ContactMode::kAir, ContactMode::kSlideForward); // ... and ends
  event(tr, 0.5000, model::kHeelL, ContactMode::kAir, ContactMode::kStick);
  event(tr, 0.6000, model::kBallL, ContactMode::kSlideForward, ContactMode::kStick);
  event(tr, 0.7000, model::kHeelL, ContactMode::kStick, ContactMode::kAir);
  event(tr, 0.7501, model::kBallL, ContactMode::kStick, ContactMode::kAir);       // flight 2 begins
  event(tr, 0.7600, model::kHeelR, ContactMode::kAir, ContactMode::kStick);       // ... and ends
  event(tr, 0.9000, model::kHeelR, ContactMode::kStick, ContactMode::kAir);       // flight 3, to the end
  const gait::FlightSummary f = gait::find_flights(tr);
  ASSERT_EQ(f.count(), 3);
  EXPECT_DOUBLE_EQ(f.phases[0].t_start_s, 0.3002);
  EXPECT_NEAR(f.phases[0].duration_s, 0.1901, 1e-12);
  EXPECT_TRUE(f.phases[0].landed);
  EXPECT_DOUBLE_EQ(f.phases[0].takeoff_com_vy_m_per_s, 0.300);  // the sample nearest 0.3002 s
  EXPECT_NEAR(f.phases[1].duration_s, 0.0099, 1e-12);
  EXPECT_DOUBLE_EQ(f.phases[1].takeoff_com_vy_m_per_s, 0.750);
  EXPECT_NEAR(f.phases[2].duration_s, 0.1, 1e-12);
  EXPECT_FALSE(f.phases[2].landed);
  EXPECT_NEAR(f.total_s, 0.1901 + 0.0099 + 0.1, 1e-12);
  EXPECT_NEAR(f.longest_s, 0.1901, 1e-12);
}

TEST(GaitFlight, ARecordThatStartsInTheAirStartsItsFirstFlightThere) {
  plant::Trajectory tr = record({0, 0, 0, 0});
  event(tr, -0.5, model::kHeelR, ContactMode::kStick, ContactMode::kAir);  // before the record: ignored
  event(tr, 0.25, model::kHeelR, ContactMode::kAir, ContactMode::kStick);
  const gait::FlightSummary f = gait::find_flights(tr);
  ASSERT_EQ(f.count(), 1);
  EXPECT_EQ(f.phases[0].t_start_s, 0.0);
  EXPECT_EQ(f.phases[0].duration_s, 0.25);
  EXPECT_TRUE(f.phases[0].landed);
  EXPECT_EQ(gait::find_flights(plant::Trajectory{}).count(), 0);
}

// The plant's passive drop from rest, feet flat 5 cm above the floor: every segment falls
// together (the joints sit at their neutral angles, so no passive moment acts), heels and
// balls touch down at once after sqrt(2 h / g) = 0.10096 s. The landing time comes from
// CVODE's root finding on the contact gap, so it matches to far better than the 2 ms record.
TEST(GaitFlight, PassiveDropFliesForTheFreeFallTime) {
  const model::Model m = model::default_model();
  const double h = 0.05;
  const model::VecQd q = model::standing_posture(m, h);
  const plant::PlantState x0 = plant::make_state(m, q, model::VecQd::Zero(), 0.0);
  plant::PassiveRunSettings rs;
  rs.duration_s = 0.4;
  const plant::PassiveRunResult r = plant::run_passive(m, plant::IntegratorSettings{}, x0, rs);
  ASSERT_EQ(r.status, plant::RunStatus::kCompleted) << r.message;
  const gait::FlightSummary f = gait::find_flights(r.trajectory);
  ASSERT_GE(f.count(), 1);
  EXPECT_EQ(f.phases[0].t_start_s, 0.0);
  EXPECT_NEAR(f.phases[0].duration_s, std::sqrt(2 * h / m.gravity_m_per_s2), 1e-5);
  EXPECT_TRUE(f.phases[0].landed);
  EXPECT_EQ(f.phases[0].takeoff_com_vy_m_per_s, 0.0);
  // the soft contact's damping (App. C) absorbs the impact: no bounce back into the air
  EXPECT_EQ(f.count(), 1);
}

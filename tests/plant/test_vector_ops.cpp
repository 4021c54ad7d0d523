// plant/vector_ops.hpp: every fixed-length operation gives the bits of SUNDIALS' serial
// N_Vector operation it replaces, on random data and on the linear sum's special cases
// (a = ±1, a = ±b, zeros, in place), and a plant integrated with either gives the same bits.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "model/dynamics.hpp"
#include "plant/plant.hpp"
#include "plant/vector_ops.hpp"

using namespace biped;
using model::kNx;

namespace {

// Two vector families on one context: `serial` as SUNDIALS makes it, `fixed` with the
// fixed-length operations installed; the same data in both.
struct Vectors {
  SUNContext ctx = nullptr;
  std::vector<N_Vector> serial, fixed;
  explicit Vectors(int n) {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create");
    N_Vector proto = N_VNew_Serial(kNx, ctx);
    plant::install_fixed_length_ops(proto);
    for (int i = 0; i < n; ++i) {
      serial.push_back(N_VNew_Serial(kNx, ctx));
      fixed.push_back(N_VClone(proto));  // clones carry the installed operations
    }
    N_VDestroy(proto);
  }
  ~Vectors() {
    for (N_Vector v : serial) N_VDestroy(v);
    for (N_Vector v : fixed) N_VDestroy(v);
    SUNContext_Free(&ctx);
  }
  void fill(int i, const std::vector<double>& d) {
    std::memcpy(NV_DATA_S(serial[i]), d.data(), kNx * sizeof(double));
    std::memcpy(NV_DATA_S(fixed[i]), d.data(), kNx * sizeof(double));
  }
  bool same(int i) const {
    return std::memcmp(NV_DATA_S(serial[i]), NV_DATA_S(fixed[i]), kNx * sizeof(double)) == 0;
  }
};

std::vector<double> random_vector(std::mt19937& rng, bool positive = false) {
  std::uniform_real_distribution<double> d(positive ? 0.1 : -3.0, 3.0);
  std::vector<double> v(kNx);
  for (double& x : v) x = d(rng) * std::pow(10.0, static_cast<int>(d(rng)));
  return v;
}

bool bits_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(VectorOps, InstalledOnlyOnSerialVectorsOfTheStateLength) {
  SUNContext ctx = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &ctx), 0);
  N_Vector wrong = N_VNew_Serial(kNx + 1, ctx);
  EXPECT_THROW(plant::install_fixed_length_ops(wrong), std::invalid_argument);
  EXPECT_THROW(plant::install_fixed_length_ops(nullptr), std::invalid_argument);
  N_VDestroy(wrong);
  SUNContext_Free(&ctx);
}

// Every (a, b) pair that selects a different branch of N_VLinearSum_Serial, out of place
// and in place (z = x, z = y): the results are the serial ones, bit for bit.
TEST(VectorOps, LinearSumGivesTheSerialBitsInEveryCase) {
  std::mt19937 rng(7);
  const double r1 = 0.37, r2 = -2.9;
  const std::vector<std::pair<double, double>> ab = {
      {1, 1}, {1, -1}, {-1, 1}, {-1, -1}, {1, r1}, {r1, 1}, {-1, r1}, {r1, -1}, {r1, r1}, {r1, -r1},
      {-r1, r1}, {r1, r2}, {0, r1}, {r1, 0}, {0, 0}, {1, 0}, {0, -1}, {-0.0, 0.0}};
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    for (const auto& [a, b] : ab) {
      for (int where = 0; where < 3; ++where) {  // z separate, z = x, z = y
        Vectors v(3);
        v.fill(0, random_vector(rng));
        v.fill(1, random_vector(rng));
        v.fill(2, random_vector(rng));
        const int z = where == 0 ? 2 : where == 1 ? 0 : 1;
        N_VLinearSum(a, v.serial[0], b, v.serial[1], v.serial[z]);
        N_VLinearSum(a, v.fixed[0], b, v.fixed[1], v.fixed[z]);
        ASSERT_TRUE(v.same(z)) << "a " << a << " b " << b << " where " << where;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 20 * 18 * 3);
}

TEST(VectorOps, ElementwiseOperationsAndNormsGiveTheSerialBits) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    Vectors v(4);
    const auto x = random_vector(rng), y = random_vector(rng, true), w = random_vector(rng, true);
    const double c = std::uniform_real_distribution<double>(-5, 5)(rng);
    auto reset = [&] { v.fill(0, x); v.fill(1, y); v.fill(2, w); v.fill(3, random_vector(rng)); };
    auto both = [&](auto&& op, const char* what) {
      reset();
      op(v.serial);
      op(v.fixed);
      for (int i = 0; i < 4; ++i) ASSERT_TRUE(v.same(i)) << what << " vector " << i;
    };
    both([&](auto& s) { N_VConst(c, s[3]); }, "const");
    both([&](auto& s) { N_VProd(s[0], s[1], s[3]); }, "prod");
    both([&](auto& s) { N_VDiv(s[0], s[1], s[3]); }, "div");
    both([&](auto& s) { N_VScale(c, s[0], s[3]); }, "scale");
    both([&](auto& s) { N_VScale(c, s[0], s[0]); }, "scale in place");
    both([&](auto& s) { N_VScale(1.0, s[0], s[3]); }, "copy");
    both([&](auto& s) { N_VScale(-1.0, s[0], s[3]); }, "negate");
    both([&](auto& s) { N_VAbs(s[0], s[3]); }, "abs");
    both([&](auto& s) { N_VInv(s[1], s[3]); }, "inv");
    both([&](auto& s) { N_VAddConst(s[0], c, s[3]); }, "add const");
    reset();
    EXPECT_TRUE(bits_equal(N_VDotProd(v.serial[0], v.serial[1]), N_VDotProd(v.fixed[0], v.fixed[1])));
    EXPECT_TRUE(bits_equal(N_VMaxNorm(v.serial[0]), N_VMaxNorm(v.fixed[0])));
    EXPECT_TRUE(bits_equal(N_VMin(v.serial[0]), N_VMin(v.fixed[0])));
    EXPECT_TRUE(bits_equal(N_VWrmsNorm(v.serial[0], v.serial[2]), N_VWrmsNorm(v.fixed[0], v.fixed[2])));
    EXPECT_TRUE(bits_equal(N_VWSqrSumLocal(v.serial[0], v.serial[2]), N_VWSqrSumLocal(v.fixed[0], v.fixed[2])));
  }
}

// A plant integrated through impacts (the drop of tests/plant/test_plant_jacobian.cpp's
// kind: the standing body falling onto the ground) ends at the same bits with either.
TEST(VectorOps, APlantIntegratesToTheSameBitsWithEither) {
  const model::Model m = model::default_model();
  plant::IntegratorSettings serial, fixed;
  serial.vector_ops = plant::VectorOpsKind::kSerial;
  fixed.vector_ops = plant::VectorOpsKind::kFixedLength;
  model::VecQd q = model::standing_posture(m, 0.0);
  q[model::kHipY] += 0.02;  // 2 cm above the ground
  q[model::kPhiThighR] -= 0.3;
  model::VecQd qd = model::VecQd::Zero();
  qd[model::kHipX] = 1.0;
  std::vector<plant::PlantState> end;
  std::vector<int> events;
  for (const auto& st : {serial, fixed}) {
    plant::Plant p(m, st);
    plant::PlantState s = plant::make_state(m, q, qd);
    model::PlantInput in;
    for (int k = 0; k < 60; ++k) {
      in.torque_Nm[0] = 10.0 * std::sin(0.1 * k);
      ASSERT_EQ(p.advance(s, in, 0.005).status, plant::AdvanceStatus::kOk) << p.last_error();
    }
    end.push_back(s);
    events.push_back(p.stats().events);
  }
  EXPECT_GT(events[0], 0);  // it did land
  EXPECT_EQ(events[0], events[1]);
  EXPECT_EQ(std::memcmp(end[0].x.data(), end[1].x.data(), kNx * sizeof(double)), 0);
  for (int c = 0; c < model::kNumContacts; ++c) EXPECT_EQ(end[0].contact.mode[c], end[1].contact.mode[c]);
}

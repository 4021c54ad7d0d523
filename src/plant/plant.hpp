#pragma once
// The plant: the nonlinear biped integrated by SUNDIALS CVODE (BDF, dense direct solver),
// with contact-mode switches found by root functions and the integrator re-initialised at
// every switch (App. A; DESIGN.md "Integration").
//
// Root functions, two per contact point (mode-dependent; nothing switches inside the RHS):
//   air:    g₀ = gap d                 (↓ through 0: touch-down → slide, or stick if v_t = 0)
//           g₁ = 1                     (inactive)
//   stick:  g₀ = gap d                 (↑ through 0: lift-off → air)
//           g₁ = μ|F_n| − |F_t|        (↓ through 0: friction exceeded → slide, σ = −sign F_t)
//   slide:  g₀ = gap d                 (↑ through 0: lift-off → air)
//           g₁ = σ v_t                 (↓ through 0: the point stops → stick, anchor there)
//
// advance(state, input, dt) integrates from state.t_s to state.t_s + dt with the input held
// (zero-order hold) and updates the state in place. It is called many times per controller
// sample on copies of the state (the free response y* of the QDMC); the CVODE memory is
// owned by the Plant object and re-initialised on each call — unless the call starts
// exactly where the last one ended (IntegratorSettings::continuation), when CVODE goes on —
// so a Plant is per thread and per run, while the Model it points to is shared and immutable.
// CVODE's Jacobian is analytic (state_jacobian, linearize.hpp) or its own difference
// quotients, its linear solver Eigen's fixed-size LU or SUNLinSol_Dense (settings.hpp).
#include <memory>
#include <string>

#include "model/dynamics.hpp"
#include "plant/settings.hpp"
#include "plant/state.hpp"

namespace biped::plant {

enum class AdvanceStatus { kOk = 0, kFailed };

struct AdvanceResult {
  AdvanceStatus status = AdvanceStatus::kOk;
  int steps = 0;        // CVODE internal steps taken
  int rhs_evals = 0;    // right-hand-side evaluations
  int events = 0;       // mode switches
  bool stopped_at_event = false;  // returned early at a mode switch (stop_at_event)
};

// Counters accumulated over the Plant's lifetime (for benchmarks and reports).
struct PlantStats {
  long advance_calls = 0;
  long steps = 0;
  long rhs_evals = 0;
  long jac_evals = 0;
  long lin_setups = 0;     // CVODE linear-solver setups (I − γJ formed and LU-factored)
  long newton_iters = 0;   // CVODE nonlinear (Newton) iterations
  long events = 0;
  long continued_calls = 0;  // advance() calls that continued the previous one (no CVodeReInit)
};

class Plant {
 public:
  Plant(const model::Model& model, const IntegratorSettings& settings);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // Integrates the state over dt with the input held. Appends mode switches to `events`
  // when given. With stop_at_event the call returns at the first mode switch, the state at
  // the switch (already in its new mode) and state.t_s the switch time. On failure the state
  // is left at the last good point and last_error() says why.
  AdvanceResult advance(PlantState& state, const model::PlantInput& input, double dt_s,
                        EventBuffer* events = nullptr, bool stop_at_event = false);

  const std::string& last_error() const { return last_error_; }
  const PlantStats& stats() const { return stats_; }
  // Contact points that cannot touch down: while in the air they pass through the ground
  // (no gap root, no force). Off (all false) for a plant that models the world; used for a
  // prediction consistent with a linearization that has those points in the air.
  void set_no_touch_down(const std::array<bool, model::kNumContacts>& mask) { no_touch_down_ = mask; }
  const model::Model& model() const { return model_; }

  // Internal: called by the CVODE callbacks.
  int rhs(double t, const double* x, double* xdot);
  int roots(double t, const double* x, double* g);
  // ∂(rhs)/∂x into J (column-major kNx × kNx) with IntegratorSettings::jacobian = kAnalytic.
  int jacobian(double t, const double* x, double* J);
  // Sets the contact state and input that rhs() and jacobian() read (advance() sets them
  // itself; for tests of the callbacks). `input` must outlive the calls.
  void bind(const model::ContactState& contact, const model::PlantInput& input);
  void set_error(const std::string& msg) { last_error_ = msg; }

 private:
  struct Sundials;  // RAII owner of SUNContext, N_Vector, SUNMatrix, SUNLinearSolver, CVODE memory
  const model::Model& model_;
  IntegratorSettings settings_;
  std::unique_ptr<Sundials> sun_;
  // what the callbacks read during one advance()
  const model::PlantInput* input_ = nullptr;
  model::ContactState contact_;
  std::array<bool, model::kNumContacts> no_touch_down_{};
  std::string last_error_;
  PlantStats stats_;
  PlantStats counted_;  // CVODE's counters already added to stats_ since the last CVodeReInit
  // where the last advance() ended (IntegratorSettings::continuation)
  struct Resume {
    bool valid = false;
    double t_s = 0.0;
    StateVector x;
    model::ContactState contact;
    model::PlantInput input;
  } resume_;
};

// Quantities at a state that the recorder stores: contact forces, passive joint moments.
model::DynamicsTerms<double> evaluate_terms(const model::Model& m, const PlantState& s,
                                            const model::PlantInput& in);

}  // namespace biped::plant

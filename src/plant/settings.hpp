#pragma once
// Integrator settings of the plant (CVODE, BDF with a dense direct linear solver). The
// defaults of jacobian, continuation and linear_solver are the fast ones, measured in README
// "Speed" (together about half the CPU per controller sample of CVODE's own difference
// quotients, restarts at every call and SUNLinSol_Dense); each of the three changes the
// results within the tolerances only, and the old behaviour is a setting away.
namespace biped::plant {

// The Jacobian ∂F/∂x of the right-hand side that CVODE's Newton iteration uses. It changes
// only how fast the Newton iteration converges, not what it converges to: the two differ in
// the results by the integrator's tolerance, not more (README "Speed").
enum class JacobianMethod {
  kDifferenceQuotient,  // CVODE's own dense difference quotients (18 RHS evaluations each)
  kAnalytic,            // plant::state_jacobian (linearize.hpp): forward-mode AD, exact
};

// The dense linear solver of the Newton iteration's 18 × 18 systems (I − γJ) δ = r. All three
// solve the same systems; their solutions differ by rounding (README "Speed").
enum class LinearSolverKind {
  kSundialsDense,  // SUNLinSol_Dense: SUNDIALS' LU with partial pivoting
  kEigenLu,        // the same LU by Eigen's fixed-size PartialPivLU (rounding-level differences)
  kSchur,          // the same systems through their block structure: a 9 × 9 LU (newton_schur.hpp)
};

// The arithmetic of CVODE's vectors (vector_ops.hpp). Both give the same bits.
enum class VectorOpsKind {
  kSerial,       // Debian's serial N_Vector as it comes (generic loops of run-time length)
  kFixedLength,  // the same operations at compile-time length 18 (bit-identical, faster)
};

struct IntegratorSettings {
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;   // on q (m, rad) and q̇ (m/s, rad/s)
  double max_step_s = 0.0;            // 0: no limit
  int max_steps_per_call = 20000;     // CVODE mxstep per advance()
  int max_events_per_call = 200;      // mode switches per advance() before giving up (chattering)
  JacobianMethod jacobian = JacobianMethod::kAnalytic;
  // An advance() that starts exactly where the previous one ended (same time, state, contact
  // modes and input, no mode switch in between) continues CVODE's integration — its step
  // size, order and history — instead of re-initialising it at order 1 with a tiny first
  // step. Changes the results within the tolerances, not more (README "Speed").
  bool continuation = true;
  LinearSolverKind linear_solver = LinearSolverKind::kSchur;
  VectorOpsKind vector_ops = VectorOpsKind::kFixedLength;
};

}  // namespace biped::plant

// CVODE plant: see plant.hpp for the equations, the root functions and the mode switches.
// Every SUNDIALS call's return value is checked and reported with the function's name.
#include "plant/plant.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_matrix.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "plant/linearize.hpp"
#include "plant/newton_schur.hpp"
#include "plant/vector_ops.hpp"

namespace biped::plant {

using model::ContactMode;
using model::kNq;
using model::kNx;

namespace {

int rhs_callback(realtype t, N_Vector y, N_Vector ydot, void* user) {
  return static_cast<Plant*>(user)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

double* matrix_data(SUNMatrix A);  // below

int jac_callback(realtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user, N_Vector, N_Vector,
                 N_Vector) {
  return static_cast<Plant*>(user)->jacobian(t, N_VGetArrayPointer(y), matrix_data(J));
}

int root_callback(realtype t, N_Vector y, realtype* g, void* user) {
  return static_cast<Plant*>(user)->roots(t, N_VGetArrayPointer(y), g);
}

void error_callback(int code, const char* module, const char* function, char* msg, void* user) {
  if (code > 0) return;  // warnings
  static_cast<Plant*>(user)->set_error(std::string(module) + "/" + function + ": " + msg);
}

void check(int flag, const char* fn) {
  if (flag < 0) throw std::runtime_error(std::string(fn) + " failed with flag " + std::to_string(flag));
}

constexpr int kNumRoots = 2 * model::kNumContacts;

// IntegratorSettings::linear_solver = kEigenLu: a SUNDIALS direct linear solver on the same
// dense matrix (I − γJ, formed by CVODE) that factors it with Eigen's fixed-size 18 × 18
// partial-pivoting LU instead of SUNDIALS' generic loops (SUNDlsMat_denseGETRF/GETRS, a
// third of a walk's instructions). The same algorithm (row pivoting on the largest entry):
// the solutions differ from SUNLinSol_Dense's by rounding only.
using Mat18 = Eigen::Matrix<double, kNx, kNx>;
using Vec18 = Eigen::Matrix<double, kNx, 1>;
// With the analytic Jacobian the matrix too is Eigen's: a fixed-size 18 × 18 SUNMatrix whose
// copy and I − γJ are unrolled Eigen expressions instead of SUNDIALS' generic dense loops
// (SUNMatCopy_Dense, SUNMatScaleAddI_Dense: a tenth of a walk's time once the LU is Eigen's).
// CVODE's difference-quotient Jacobian needs SUNDIALS' dense matrix, so that keeps it.
struct EigenMatContent {
  Mat18 a;
};
Mat18& mat_of(SUNMatrix A) { return static_cast<EigenMatContent*>(A->content)->a; }
SUNMatrix make_eigen_mat(SUNContext ctx);
SUNMatrix_ID eigen_mat_id(SUNMatrix) { return SUNMATRIX_CUSTOM; }
SUNMatrix eigen_mat_clone(SUNMatrix A) { return make_eigen_mat(A->sunctx); }
void eigen_mat_destroy(SUNMatrix A) {
  if (!A) return;
  delete static_cast<EigenMatContent*>(A->content);
  A->content = nullptr;
  SUNMatFreeEmpty(A);
}
int eigen_mat_zero(SUNMatrix A) {
  mat_of(A).setZero();
  return 0;
}
int eigen_mat_copy(SUNMatrix from, SUNMatrix to) {
  mat_of(to) = mat_of(from);
  return 0;
}
int eigen_mat_scale_add_identity(realtype c, SUNMatrix A) {  // A = c A + I
  Mat18& a = mat_of(A);
  a *= c;
  a.diagonal().array() += 1.0;
  return 0;
}
int eigen_mat_space(SUNMatrix, long* lrw, long* liw) {
  *lrw = kNx * kNx;
  *liw = 0;
  return 0;
}
SUNMatrix make_eigen_mat(SUNContext ctx) {
  SUNMatrix A = SUNMatNewEmpty(ctx);
  if (!A) return nullptr;
  A->ops->getid = eigen_mat_id;
  A->ops->clone = eigen_mat_clone;
  A->ops->destroy = eigen_mat_destroy;
  A->ops->zero = eigen_mat_zero;
  A->ops->copy = eigen_mat_copy;
  A->ops->scaleaddi = eigen_mat_scale_add_identity;
  A->ops->space = eigen_mat_space;
  A->content = new EigenMatContent;
  mat_of(A).setZero();
  return A;
}
// The column-major 18 × 18 data of either matrix kind.
double* matrix_data(SUNMatrix A) {
  return SUNMatGetID(A) == SUNMATRIX_DENSE ? SUNDenseMatrix_Data(A) : mat_of(A).data();
}

// kEigenLu's factorization, in the interface NewtonSchur has (setup → 0 or the first zero
// pivot k + 1; solve b → x, which may be the same vector).
struct EigenLu18 {
  Eigen::PartialPivLU<Mat18> lu;
  int setup(const Eigen::Ref<const Mat18>& m) {
    lu.compute(m);
    const auto d = lu.matrixLU().diagonal();
    for (int i = 0; i < kNx; ++i)
      if (d[i] == 0.0 || !std::isfinite(d[i])) return i + 1;
    return 0;
  }
  void solve(const double* b, double* x) const {
    Eigen::Map<Vec18> xv(x);
    xv = lu.solve(Eigen::Map<const Vec18>(b));
  }
};

// A SUNDIALS direct linear solver around a Factorization (EigenLu18 or NewtonSchur): CVODE's
// matrix is factored at setup, a zero pivot reported as SUNLinSol_Dense does (recoverable:
// CVODE retries with a smaller step).
template <class Factorization>
struct DirectSolver {
  Factorization f;
  sunindextype last_flag = 0;

  static DirectSolver& of(SUNLinearSolver S) { return *static_cast<DirectSolver*>(S->content); }
  static SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int initialize(SUNLinearSolver S) {
    of(S).last_flag = 0;
    return SUNLS_SUCCESS;
  }
  static int setup(SUNLinearSolver S, SUNMatrix A) {
    DirectSolver& d = of(S);
    d.last_flag = d.f.setup(Eigen::Map<const Mat18>(matrix_data(A)));
    return d.last_flag == 0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
  }
  static int solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    DirectSolver& d = of(S);
    d.f.solve(N_VGetArrayPointer(b), N_VGetArrayPointer(x));
    d.last_flag = 0;
    return SUNLS_SUCCESS;
  }
  static sunindextype last(SUNLinearSolver S) { return of(S).last_flag; }
  static int free(SUNLinearSolver S) {
    if (!S) return SUNLS_SUCCESS;
    delete static_cast<DirectSolver*>(S->content);
    S->content = nullptr;
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
  }
  static SUNLinearSolver make(SUNContext ctx) {
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    if (!S) return nullptr;
    S->ops->gettype = type;
    S->ops->getid = id;
    S->ops->initialize = initialize;
    S->ops->setup = setup;
    S->ops->solve = solve;
    S->ops->lastflag = last;
    S->ops->free = free;
    S->content = new DirectSolver;
    return S;
  }
};

}  // namespace

// RAII owner of every SUNDIALS handle of one plant.
struct Plant::Sundials {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* cvode = nullptr;

  explicit Sundials(const IntegratorSettings& st) {
    // the Eigen matrix serves both of biped's own solvers (with the analytic Jacobian)
    const bool own_solver = st.linear_solver != LinearSolverKind::kSundialsDense;
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = N_VNew_Serial(kNx, ctx);
    if (!y) throw std::runtime_error("N_VNew_Serial failed");
    if (st.vector_ops == VectorOpsKind::kFixedLength) install_fixed_length_ops(y);  // before any clone
    N_VConst(0.0, y);
    A = own_solver && st.jacobian == JacobianMethod::kAnalytic ? make_eigen_mat(ctx) : SUNDenseMatrix(kNx, kNx, ctx);
    if (!A) throw std::runtime_error("SUNDenseMatrix failed");
    // kSchur: the same Newton systems through their block structure (newton_schur.hpp)
    LS = st.linear_solver == LinearSolverKind::kSchur     ? DirectSolver<NewtonSchur>::make(ctx)
         : st.linear_solver == LinearSolverKind::kEigenLu ? DirectSolver<EigenLu18>::make(ctx)
                                                           : SUNLinSol_Dense(y, A, ctx);
    if (!LS) throw std::runtime_error("creating the linear solver failed");
    cvode = CVodeCreate(CV_BDF, ctx);
    if (!cvode) throw std::runtime_error("CVodeCreate failed");
  }
  ~Sundials() {
    if (cvode) CVodeFree(&cvode);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
  Sundials(const Sundials&) = delete;
  Sundials& operator=(const Sundials&) = delete;
};

namespace {
bool same_contact(const model::ContactState& a, const model::ContactState& b) {
  return a.mode == b.mode && a.anchor_x == b.anchor_x && a.anchor_y == b.anchor_y;
}
bool same_input(const model::PlantInput& a, const model::PlantInput& b) {
  return a.torque_Nm == b.torque_Nm && a.stance == b.stance;
}
}  // namespace

Plant::Plant(const model::Model& model, const IntegratorSettings& settings)
    : model_(model), settings_(settings), sun_(std::make_unique<Sundials>(settings)) {
  void* cv = sun_->cvode;
  check(CVodeInit(cv, rhs_callback, 0.0, sun_->y), "CVodeInit");
  check(CVodeSetUserData(cv, this), "CVodeSetUserData");
  check(CVodeSetErrHandlerFn(cv, error_callback, this), "CVodeSetErrHandlerFn");
  check(CVodeSStolerances(cv, settings_.relative_tolerance, settings_.absolute_tolerance), "CVodeSStolerances");
  check(CVodeSetLinearSolver(cv, sun_->LS, sun_->A), "CVodeSetLinearSolver");
  if (settings_.jacobian == JacobianMethod::kAnalytic) check(CVodeSetJacFn(cv, jac_callback), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(cv, settings_.max_steps_per_call), "CVodeSetMaxNumSteps");
  if (settings_.max_step_s > 0.0) check(CVodeSetMaxStep(cv, settings_.max_step_s), "CVodeSetMaxStep");
  check(CVodeRootInit(cv, kNumRoots, root_callback), "CVodeRootInit");
  check(CVodeSetNoInactiveRootWarn(cv), "CVodeSetNoInactiveRootWarn");
}

Plant::~Plant() = default;

int Plant::rhs(double /*t*/, const double* x, double* xdot) {
  const Eigen::Map<const model::VecQd> q(x);
  const Eigen::Map<const model::VecQd> qd(x + kNq);
  const model::VecQd qdd = model::forward_dynamics<double>(model_, q, qd, contact_, *input_);
  for (int i = 0; i < kNq; ++i) {
    if (!std::isfinite(qdd[i])) return 1;  // recoverable: CVODE retries with a smaller step
    xdot[i] = x[kNq + i];
    xdot[kNq + i] = qdd[i];
  }
  return 0;
}

int Plant::jacobian(double /*t*/, const double* x, double* J) {
  const Eigen::Map<const Eigen::Matrix<double, kNx, 1>> xv(x);
  Eigen::Map<Eigen::Matrix<double, kNx, kNx>> A(J);  // SUNDIALS dense: column-major, kNx × kNx
  Eigen::Matrix<double, kNx, kNx> a;
  state_jacobian(model_, xv, contact_, *input_, a);
  if (!a.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
  A = a;
  return 0;
}

void Plant::bind(const model::ContactState& contact, const model::PlantInput& input) {
  contact_ = contact;
  input_ = &input;
}

namespace {
struct PointState {
  Eigen::Vector2d p, v;
  model::ContactForce<double> f;
};

PointState point_state(const model::Model& m, const model::Kinematics<double>& k, const model::VecQd& qd,
                       const model::ContactState& cs, int c) {
  const auto pj = model::point_jacobian(m.body, k, qd, model::kContactSegment[c], m.body.foot.contact_local_m(c));
  PointState ps;
  ps.p = pj.p;
  ps.v = pj.v;
  ps.f = model::contact_force(m.contact, m.ground, cs.mode[c], cs.anchor_x[c], cs.anchor_y[c], pj.p.x(),
                              pj.p.y(), pj.v.x(), pj.v.y());
  return ps;
}
}  // namespace

int Plant::roots(double /*t*/, const double* x, double* g) {
  const Eigen::Map<const model::VecQd> q(x);
  const model::VecQd qd = Eigen::Map<const model::VecQd>(x + kNq);
  if (!model_.contact.enabled) {
    for (int i = 0; i < kNumRoots; ++i) g[i] = 1.0;
    return 0;
  }
  const auto k = model::kinematics<double>(model_.body, q);
  for (int c = 0; c < model::kNumContacts; ++c) {
    const PointState ps = point_state(model_, k, qd, contact_, c);
    g[2 * c] = (no_touch_down_[c] && contact_.mode[c] == ContactMode::kAir) ? 1.0 : ps.f.gap;
    switch (contact_.mode[c]) {
      case ContactMode::kAir: g[2 * c + 1] = 1.0; break;
      case ContactMode::kStick:
        g[2 * c + 1] = model_.contact.friction * std::fabs(ps.f.normal) - std::fabs(ps.f.tangential);
        break;
      case ContactMode::kSlideForward: g[2 * c + 1] = ps.f.v_tangential; break;
      case ContactMode::kSlideBackward: g[2 * c + 1] = -ps.f.v_tangential; break;
    }
  }
  return 0;
}

AdvanceResult Plant::advance(PlantState& state, const model::PlantInput& input, double dt_s,
                             EventBuffer* events, bool stop_at_event) {
  AdvanceResult res;
  void* cv = sun_->cvode;
  input_ = &input;
  contact_ = state.contact;
  double* y = N_VGetArrayPointer(sun_->y);
  for (int i = 0; i < kNx; ++i) y[i] = state.x[i];
  double t = state.t_s;
  const double t_end = state.t_s + dt_s;
  ++stats_.advance_calls;

  auto fail = [&](const std::string& why) {
    res.status = AdvanceStatus::kFailed;
    last_error_ = why;
    for (int i = 0; i < kNx; ++i) state.x[i] = y[i];
    state.t_s = t;
    state.contact = contact_;
    return res;
  };
  // CVODE's counters run from the last CVodeReInit: subtract what an earlier call that this
  // one continues (IntegratorSettings::continuation) has already counted
  auto collect = [&]() {
    PlantStats now;
    CVodeGetNumSteps(cv, &now.steps);
    CVodeGetNumRhsEvals(cv, &now.rhs_evals);
    CVodeGetNumJacEvals(cv, &now.jac_evals);
    CVodeGetNumLinSolvSetups(cv, &now.lin_setups);
    CVodeGetNumNonlinSolvIters(cv, &now.newton_iters);
    const long nst = now.steps - counted_.steps;
    res.steps += static_cast<int>(nst);
    res.rhs_evals += static_cast<int>(now.rhs_evals - counted_.rhs_evals);
    stats_.steps += nst;
    stats_.rhs_evals += now.rhs_evals - counted_.rhs_evals;
    stats_.jac_evals += now.jac_evals - counted_.jac_evals;
    stats_.lin_setups += now.lin_setups - counted_.lin_setups;
    stats_.newton_iters += now.newton_iters - counted_.newton_iters;
    counted_ = now;
  };
  auto restart = [&](double t0) -> bool {
    int dirs[kNumRoots];
    for (int c = 0; c < model::kNumContacts; ++c) {
      dirs[2 * c] = (contact_.mode[c] == ContactMode::kAir) ? -1 : +1;
      dirs[2 * c + 1] = -1;
    }
    counted_ = {};
    return CVodeReInit(cv, t0, sun_->y) >= 0 && CVodeSetRootDirection(cv, dirs) >= 0 &&
           CVodeSetStopTime(cv, t_end) >= 0;
  };

  if (!(dt_s > 0.0)) return res;
  last_error_.clear();
  // continuation: this call starts exactly where the last one ended without an event, with
  // the same modes and input, so CVODE's history (step size, order) is still this trajectory's
  const bool resume = settings_.continuation && resume_.valid && resume_.t_s == state.t_s &&
                      resume_.x == state.x && same_contact(resume_.contact, state.contact) &&
                      same_input(resume_.input, input);
  resume_.valid = false;
  if (resume) {
    ++stats_.continued_calls;
    if (CVodeSetStopTime(cv, t_end) < 0) return fail("CVodeSetStopTime failed: " + last_error_);
  } else if (!restart(t)) {
    return fail("CVodeReInit failed: " + last_error_);
  }

  int rootsfound[kNumRoots];
  while (true) {
    const int flag = CVode(cv, t_end, sun_->y, &t, CV_NORMAL);
    if (flag == CV_ROOT_RETURN) {
      collect();
      check(CVodeGetRootInfo(cv, rootsfound), "CVodeGetRootInfo");
      const Eigen::Map<const model::VecQd> q(y);
      const model::VecQd qd = Eigen::Map<const model::VecQd>(y + kNq);
      const auto k = model::kinematics<double>(model_.body, q);
      for (int c = 0; c < model::kNumContacts; ++c) {
        const bool gap_root = rootsfound[2 * c] != 0;
        const bool mode_root = rootsfound[2 * c + 1] != 0;
        if (!gap_root && !mode_root) continue;
        const PointState ps = point_state(model_, k, qd, contact_, c);
        const ContactMode from = contact_.mode[c];
        ContactMode to = from;
        if (gap_root) {
          if (from == ContactMode::kAir) {
            const double vt = ps.f.v_tangential;
            to = vt > 0.0 ? ContactMode::kSlideForward
                          : (vt < 0.0 ? ContactMode::kSlideBackward : ContactMode::kStick);
          } else {
            to = ContactMode::kAir;
          }
        } else if (from == ContactMode::kStick) {
          const double ft = ps.f.tangential;
          const double vt = ps.f.v_tangential;
          const double dir = (ft != 0.0) ? -ft : vt;
          to = dir >= 0.0 ? ContactMode::kSlideForward : ContactMode::kSlideBackward;
        } else if (from == ContactMode::kSlideForward || from == ContactMode::kSlideBackward) {
          to = ContactMode::kStick;
        }
        if (to == ContactMode::kStick) {
          contact_.anchor_x[c] = ps.p.x();
          contact_.anchor_y[c] = ps.p.y();
        }
        contact_.mode[c] = to;
        if (to != from) {
          ++res.events;
          ++stats_.events;
          if (events) events->push({t, c, from, to});
        }
      }
      if (res.events > settings_.max_events_per_call) {
        return fail("more than " + std::to_string(settings_.max_events_per_call) +
                    " contact mode switches in one step of " + std::to_string(dt_s) + " s (chattering)");
      }
      if (t >= t_end) break;
      if (stop_at_event && res.events > 0) {
        res.stopped_at_event = true;
        for (int i = 0; i < kNx; ++i) state.x[i] = y[i];
        state.t_s = t;
        state.contact = contact_;
        return res;
      }
      if (!restart(t)) return fail("CVodeReInit failed: " + last_error_);
      continue;
    }
    if (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN) {
      collect();
      break;
    }
    collect();
    return fail(last_error_.empty() ? "CVode failed with flag " + std::to_string(flag) : last_error_);
  }
  for (int i = 0; i < kNx; ++i) state.x[i] = y[i];
  state.t_s = t_end;
  state.contact = contact_;
  if (settings_.continuation && res.events == 0) {
    resume_.valid = true;
    resume_.t_s = state.t_s;
    resume_.x = state.x;
    resume_.contact = state.contact;
    resume_.input = input;
  }
  return res;
}

PlantState make_state(const model::Model& m, const model::VecQd& q, const model::VecQd& qd, double t_s) {
  PlantState s;
  s.t_s = t_s;
  s.x.head<kNq>() = q;
  s.x.tail<kNq>() = qd;
  const auto k = model::kinematics<double>(m.body, q);
  for (int c = 0; c < model::kNumContacts; ++c) {
    s.contact.mode[c] = ContactMode::kAir;
    const PointState ps = point_state(m, k, qd, s.contact, c);
    if (m.contact.enabled && ps.f.gap < 0.0) {
      s.contact.mode[c] = ContactMode::kStick;
      s.contact.anchor_x[c] = ps.p.x();
      s.contact.anchor_y[c] = ps.p.y();
    }
  }
  return s;
}

model::DynamicsTerms<double> evaluate_terms(const model::Model& m, const PlantState& s,
                                            const model::PlantInput& in) {
  model::DynamicsTerms<double> terms;
  model::MatQd M;
  model::VecQd f;
  const model::VecQd q = s.x.head<kNq>();
  const model::VecQd qd = s.x.tail<kNq>();
  model::mass_and_forces<double>(m, q, qd, s.contact, in, M, f, &terms);
  return terms;
}

}  // namespace biped::plant

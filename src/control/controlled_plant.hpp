#pragma once
// What the QDMC controller knows of a plant (Sect. 2.3, Fig. 3): a state it can copy, a
// nonlinear advance over one sample with the inputs held, a linearization at a state with
// discrete modes frozen, and the controlled outputs. The biped gait layer implements it for
// the biped; tests implement it for linear systems and a double pendulum.
//
// Virtual dispatch happens a few times per controller sample, never per right-hand side.
#include <Eigen/Core>
#include <memory>
#include <string>

namespace biped::control {

class ControlledPlant {
 public:
  virtual ~ControlledPlant() = default;
  virtual int num_states() const = 0;   // nx (continuous states of the linearization)
  virtual int num_inputs() const = 0;   // nu
  virtual int num_outputs() const = 0;  // ny

  // Opaque copyable state. The controller only copies and passes it around.
  struct State {
    virtual ~State() = default;
  };

  // Continuous-time linearization ẋ ≈ A_c x + B_c u and outputs y ≈ C x (+ const) at the
  // given state and inputs. A_c (nx×nx), B_c (nx×nu), C (ny×nx), preallocated by the caller.
  virtual void linearize(const State& s, const Eigen::Ref<const Eigen::VectorXd>& u,
                         Eigen::Ref<Eigen::MatrixXd> A_c, Eigen::Ref<Eigen::MatrixXd> B_c,
                         Eigen::Ref<Eigen::MatrixXd> C) = 0;

  // The controlled outputs at a state (ny).
  virtual void outputs(const State& s, Eigen::Ref<Eigen::VectorXd> y) = 0;

  // Nonlinear integration of a state over dt with u held; false on a numerical failure
  // (message in last_error()).
  virtual bool advance(State& s, const Eigen::Ref<const Eigen::VectorXd>& u, double dt_s) = 0;

  // Copies src into dst (same concrete type, created by clone_state()).
  virtual void copy_state(const State& src, State& dst) const = 0;
  virtual std::unique_ptr<State> clone_state(const State& s) const = 0;

  virtual const std::string& last_error() const = 0;
};

}  // namespace biped::control

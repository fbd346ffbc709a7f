// Refuses a trajectory that reaches the singular set of its formulation (issue 6): a Hadamard
// partition divides by its pivots (e.g. cos(phi) of the sled with y' dependent), so past a zero
// of one the integrated equations are not the model's. Checked on the output grid: a pivot that
// changes sign between two outputs has crossed zero (they are continuous along a trajectory), and
// one below sqrt(eps) of its initial size amplifies every rounding error by more than 1/sqrt(eps).
#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "run/integrate.hpp"

namespace maggi::run {

template <class S> class SingularSetMonitor {
 public:
  explicit SingularSetMonitor(const Problem& pb)
      : pb_(pb), k_(pb.model->kernels<S>()), p_(pb.p.begin(), pb.p.end()), u_(pb.u.begin(), pb.u.end()),
        now_(std::size_t(pb.model->n_pivots)) {}

  void check(S t, const S* x) {
    if (now_.empty() || !k_.pivots) return;
    pb_.update_inputs(t, u_.data());
    k_.pivots(t, x, p_.data(), u_.data(), now_.data());
    if (first_.empty()) {
      first_ = previous_ = now_;
      return;
    }
    for (std::size_t i = 0; i < now_.size(); ++i) {
      const bool crossed = (now_[i] > 0) != (previous_[i] > 0);
      const bool small = std::abs(now_[i]) <= std::sqrt(std::numeric_limits<S>::epsilon()) * std::abs(first_[i]);
      if (crossed || small)
        throw IntegrationError(
            fmt::format("the trajectory {} the singular set of the model's {} formulation at t = {:.6g}: {} = {:.3g} "
                        "(it was {:.3g} at the start), and the equations divide by it; simulate this scene with "
                        "formulation: null_space (or auto, the default), which has no singular set",
                        crossed ? "crossed" : "reached", pb_.model->formulation_kind, double(t),
                        pb_.model->pivot_names[i], double(now_[i]), double(first_[i])),
            double(t));
    }
    previous_ = now_;
  }

 private:
  const Problem& pb_;
  const Kernels<S>& k_;
  std::vector<S> p_, u_, now_, first_, previous_;
};

// A right-hand side that is not finite at a finite state is the model failing there (a reduced mass
// matrix that is not positive definite, a division by zero): say when, where and which quantity.
// Empty when xdot is finite.
template <class S>
std::string nonfinite_rhs_message(const Problem& pb, S t, const S* x, const S* xdot) {
  const CompiledModel& m = *pb.model;
  int bad = -1;
  for (int i = 0; i < m.n_state && bad < 0; ++i)
    if (!std::isfinite(xdot[i])) bad = i;
  if (bad < 0) return {};
  for (int i = 0; i < m.n_state; ++i)
    if (!std::isfinite(x[i])) return {};  // the state itself diverged: the recorder says so
  // a scene input that is not finite between output times (bind_scene checks it at them)
  for (const auto& [i, f] : pb.time_inputs) {
    const double v = f(double(t));
    if (!std::isfinite(v))
      return fmt::format("at t = {:.6g} the right-hand side is not finite because the scene's input '{}' is {} "
                         "there: an input must be finite over the whole run",
                         double(t), m.input_names[std::size_t(i)], v);
  }
  std::string state;
  constexpr int kShown = 12;
  for (int i = 0; i < m.n_state && i < kShown; ++i)
    state += fmt::format("{}{} = {:.6g}", i ? ", " : "", m.state_names[std::size_t(i)], double(x[i]));
  if (m.n_state > kShown) state += fmt::format(", ... ({} more)", m.n_state - kShown);
  const bool acceleration = bad >= m.n_coordinates;
  return fmt::format("at t = {:.6g} the right-hand side is not finite: d({})/dt = {} at the state [{}]; {}",
                     double(t), m.state_names[std::size_t(bad)], double(xdot[bad]), state,
                     acceleration ? "the reduced mass matrix is singular or not positive definite there, to working "
                                    "precision (or the model divides by zero: a singular configuration or a "
                                    "parameter outside its range)"
                                  : "the kinematics divide by zero there (a singular configuration)");
}

}  // namespace maggi::run

// The independent formulation every emitted model is compared with: the Routh-Voss equations with
// multipliers (Eqs. 16-17) assembled numerically from the model file alone, with GiNaC's plain
// diff (no directional derivatives, no block solves, no CSE), and the saddle-point system
//   [ M  -C^T ] [q'']   [ Q - h ]
//   [ C   0   ] [lam] = [ -gamma ]
// solved by Eigen. Only the parse stage and the assembly of T, Q and the constraint rows from
// bodies (detail::assemble, checked on its own in tests/derive/test_assemble.cpp) are shared with
// the code under test.
#pragma once
#include <Eigen/Dense>
#include <ginac/ginac.h>

#include <string>
#include <vector>

namespace maggi::test {

class RouthVoss {
 public:
  explicit RouthVoss(const std::string& model_path);
  ~RouthVoss();
  RouthVoss(const RouthVoss&) = delete;
  RouthVoss& operator=(const RouthVoss&) = delete;

  int n() const;
  int m() const;
  // x = [q, w] as in the emitted header; p, u in the model's order. Outputs xdot = [q', w'] and
  // lambda in the emitted convention (for the Hadamard form, the normalized rows of Eq. 40).
  void evaluate(double t, const std::vector<double>& x, const std::vector<double>& p, const std::vector<double>& u,
                std::vector<double>& xdot, std::vector<double>& lambda) const;
  // x = [q, q'] as in a null-space header: xdot = [q', q''] and lambda of the model's own rows.
  void evaluate_rates(double t, const std::vector<double>& x, const std::vector<double>& p,
                      const std::vector<double>& u, std::vector<double>& xdot, std::vector<double>& lambda) const;

 private:
  struct Impl;
  Impl* impl_;
  void saddle_point(GiNaC::exmap& v, const Eigen::MatrixXd& R, Eigen::VectorXd& qdd, Eigen::VectorXd& lambda) const;
};

}  // namespace maggi::test

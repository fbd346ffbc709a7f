// Output by Hermite interpolation for methods without a dense output of their own (rkf78, fixed
// steps): the integrator steps freely and the states on the output grid come from the Hermite
// polynomial through m consecutive accepted steps, matching x and x' = f(t, x) at each.
//
// With m nodes the polynomial has degree 2m - 1 and its error is (Hermite's remainder)
//   x(t) - H(t) = x^(2m)(xi) / (2m)! * prod_j (t - t_j)^2,
// i.e. O(h^(2m)) for steps of size h. m = ceil(p / 2) would match a method of global order p;
// the constant matters as much: on the free sled at rkf78's steps at rtol 1e-14 (h ~ 0.12) the
// degree-7 interpolant (m = 4) was 1.1e-11 off while the steps' own error was 2.2e-14 at t_end,
// so m = ceil(p / 2) + 2 nodes are used (rk4: 4 nodes, degree 7; dopri5: 5; rkf78: 6, degree 11,
// O(h^12)), which brought the max over the grid to the error at t_end (2.2e-14). The interval
// holding t is kept central in the window where the steps allow it (the remainder's product is
// smallest there); interpolation_bound below is the remainder's factor for equal steps.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace maggi::run::detail {

// m * m * n storage, allocated once; add() and the output calls allocate nothing.
template <class S>
class HermiteWindow {
 public:
  HermiteWindow(int nodes, int n_state)
      : m_(std::max(1, nodes)),
        n_(std::size_t(n_state)),
        t_(std::size_t(m_)),
        x_(std::size_t(m_) * n_),
        f_(x_.size()),
        z_(2 * std::size_t(m_)),
        c_(2 * std::size_t(m_)) {}

  int nodes() const { return m_; }
  int size() const { return count_; }
  S time(int j) const { return t_[slot(j)]; }  // j = 0: oldest node in the window

  // Appends an accepted node (t, x, f); drops the oldest when the window is full.
  void add(S t, const S* x, const S* f) {
    const std::size_t s = count_ < m_ ? std::size_t(count_) : std::size_t(first_);
    if (count_ < m_)
      ++count_;
    else
      first_ = (first_ + 1) % m_;
    t_[s] = t;
    std::copy(x, x + n_, x_.begin() + std::ptrdiff_t(s * n_));
    std::copy(f, f + n_, f_.begin() + std::ptrdiff_t(s * n_));
  }

  // The right end of the interval up to which outputs can be taken now: the central interval's
  // right end once the window is full (later nodes only move it on), the last node at the end.
  S ready_until(bool finished) const {
    if (count_ == 0) return S(0);
    if (finished || count_ < m_) return time(count_ - 1);
    return time((m_ - 1) / 2 + 1);
  }

  // H(t) on the nodes in the window (Newton form on the doubled nodes, divided differences).
  void evaluate(S t, S* out) const {
    const int k = 2 * count_;
    for (int j = 0; j < k; ++j) z_[std::size_t(j)] = time(j / 2);
    for (std::size_t i = 0; i < n_; ++i) {
      for (int j = 0; j < k; ++j) c_[std::size_t(j)] = x_[slot(j / 2) * n_ + i];
      for (int level = 1; level < k; ++level)
        for (int j = k - 1; j >= level; --j) {
          const S dz = z_[std::size_t(j)] - z_[std::size_t(j - level)];
          c_[std::size_t(j)] = (level == 1 && j % 2 == 1)
                                   ? f_[slot(j / 2) * n_ + i]  // repeated node: the derivative
                                   : (c_[std::size_t(j)] - c_[std::size_t(j - 1)]) / dz;
        }
      S v = c_[std::size_t(k - 1)];
      for (int j = k - 2; j >= 0; --j) v = v * (t - z_[std::size_t(j)]) + c_[std::size_t(j)];
      out[i] = v;
    }
  }

 private:
  std::size_t slot(int j) const { return std::size_t((first_ + j) % m_); }
  int m_;
  std::size_t n_;
  int count_ = 0, first_ = 0;
  std::vector<S> t_, x_, f_;
  mutable std::vector<S> z_, c_;
};

// Nodes for a method of global order p (0: variable order, treated as 8): ceil(p / 2) + 2.
inline int hermite_nodes(int order) {
  return ((order > 0 ? order : 8) + 1) / 2 + 2;
}

// prod_j (t - t_j)^2 / (2m)! for m equal steps h and t in the middle of the central interval:
// multiplied by max |x^(2m)| it bounds the interpolation error.
inline double interpolation_bound(int m, double h) {
  double prod = 1, fact = 1;
  const double mid = double((m - 1) / 2) + 0.5;  // t - t_0 in steps, central interval
  for (int j = 0; j < m; ++j) prod *= (mid - j) * (mid - j);
  for (int j = 2; j <= 2 * m; ++j) fact *= j;
  return prod / fact * std::pow(h, 2 * m);
}

}  // namespace maggi::run::detail

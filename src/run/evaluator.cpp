#include "run/evaluator.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <vector>

#include "run/detail/dense_solve.hpp"

namespace maggi::run {

namespace {

// A forward-mode dual number v + d eps (eps^2 = 0): one tangent direction per evaluation.
template <class R>
struct Dual {
  R v = 0, d = 0;
  Dual(R value = R(0), R tangent = R(0)) : v(value), d(tangent) {}
  Dual& operator+=(const Dual& o) { return v += o.v, d += o.d, *this; }
  Dual& operator-=(const Dual& o) { return v -= o.v, d -= o.d, *this; }
  Dual& operator*=(const Dual& o) { return *this = *this * o; }
  Dual& operator/=(const Dual& o) { return *this = *this / o; }
  friend Dual operator+(const Dual& a, const Dual& b) { return {a.v + b.v, a.d + b.d}; }
  friend Dual operator-(const Dual& a, const Dual& b) { return {a.v - b.v, a.d - b.d}; }
  friend Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
  friend Dual operator*(const Dual& a, const Dual& b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
  friend Dual operator/(const Dual& a, const Dual& b) {
    return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)};
  }
  friend bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
  friend Dual sqrt(const Dual& a) {
    const R s = std::sqrt(a.v);
    return {s, a.d / (2 * s)};
  }
  friend Dual sin(const Dual& a) { return {std::sin(a.v), a.d * std::cos(a.v)}; }
  friend Dual cos(const Dual& a) { return {std::cos(a.v), -a.d * std::sin(a.v)}; }
  friend Dual tan(const Dual& a) {
    const R t = std::tan(a.v);
    return {t, a.d * (1 + t * t)};
  }
  friend Dual exp(const Dual& a) {
    const R e = std::exp(a.v);
    return {e, a.d * e};
  }
  friend Dual log(const Dual& a) { return {std::log(a.v), a.d / a.v}; }
  friend Dual powi(const Dual& a, int n) {
    return {std::pow(a.v, R(n)), a.d * R(n) * std::pow(a.v, R(n - 1))};
  }
  friend Dual pow(const Dual& a, const Dual& b) {
    const R f = std::pow(a.v, b.v);
    R d = a.d * b.v * std::pow(a.v, b.v - 1);
    if (b.d != 0) d += b.d * f * std::log(a.v);
    return {f, d};
  }
};

template <class R>
R powi(R a, int n) {
  return std::pow(a, R(n));
}

}  // namespace

namespace detail {
template <class R>
struct RealOf<Dual<R>> {
  using type = R;
};
}  // namespace detail

class Evaluator {
 public:
  explicit Evaluator(tape::Tape tp) : tp_(std::move(tp)) {
    n_ = tp_.n, m_ = tp_.m, k_ = tp_.k, ns_ = tp_.n_state();
    np_ = int(tp_.parameter_names.size()), nu_ = int(tp_.input_names.size());
    std::size_t regs = 0;
    for (const tape::Program* p : programs()) regs = std::max(regs, p->code.size());
    std::apply([&](auto&... w) { (size(w, regs), ...); }, work_);
  }

  // The outputs of each program against the layouts of optimize.hpp: "" when they fit.
  std::string check() const {
    const bool ns = tp_.formulation_kind == "null_space";
    const auto tri = [](int a) { return std::size_t(a) * std::size_t(a + 1) / 2; };
    const std::size_t n = std::size_t(n_), m = std::size_t(m_), k = std::size_t(k_);
    const std::size_t rhs = ns ? n + tri(n_) + n + m * n + m : n + tri(k_) + k;
    const std::size_t reac = m == 0 ? 0 : ns ? tri(n_) + n + m * n + m : tri(k_) + k + m + m * k;
    const std::pair<const tape::Program*, std::size_t> want[] = {
        {&tp_.rhs, rhs},
        {&tp_.reactions, reac},
        {&tp_.kinematics, n},
        {&tp_.kinetic_energy, 1},
        {&tp_.potential_energy, 1},
        {&tp_.constraint_residuals, m},
        {&tp_.position_residuals, tp_.holonomic_rows.size()},
        {&tp_.constraint_matrix, m * n},
        {&tp_.pivots, tp_.pivot_names.size()}};
    if (!tp_.rhs.present || !tp_.kinematics.present) return "the tape has no rhs or kinematics";
    if (ns && m_ >= n_ && m_ > 0) return "more constraint rows than coordinates";
    if (!ns && tp_.formulation_kind != "maggi" && tp_.formulation_kind != "hadamard")
      return "unknown formulation " + tp_.formulation_kind;
    for (const auto& [p, size] : want)
      if (p->present && p->outputs.size() != size)
        return fmt::format("a program has {} outputs where its layout has {}", p->outputs.size(), size);
    return {};
  }

  const tape::Tape& tape() const { return tp_; }

  template <class S>
  void rhs(S t, const S* x, const S* p, const S* u, S* xdot) const {
    Work<S>& w = std::get<Work<S>>(work_);
    run(tp_.rhs, t, x, p, u, w.reg.data());
    const std::int32_t* o = tp_.rhs.outputs.data();
    for (int i = 0; i < n_; ++i) xdot[i] = w.reg[o[i]];
    o += n_;
    if (tp_.formulation_kind == "null_space") {
      null_space(w, o, static_cast<S*>(nullptr));
      for (int i = 0; i < n_; ++i) xdot[n_ + i] = w.qdd[i];
    } else {
      mass_and_force(w, o, tp_.rhs.diagonal_mass);
      for (int a = 0; a < k_; ++a) xdot[n_ + a] = w.wdot[a];
    }
  }

  template <class S>
  void reactions(S t, const S* x, const S* p, const S* u, S* lambda) const {
    if (m_ == 0) return;
    Work<S>& w = std::get<Work<S>>(work_);
    run(tp_.reactions, t, x, p, u, w.reg.data());
    const std::int32_t* o = tp_.reactions.outputs.data();
    if (tp_.formulation_kind == "null_space") {
      null_space(w, o, lambda);
      return;
    }
    o = mass_and_force(w, o, tp_.reactions.diagonal_mass);
    // lambda_k = I_k - Theta_k (Eq. 50) at the accelerations of (35b): lambda0 + lambda_w wdot
    const std::int32_t* lw = o + m_;
    for (int j = 0; j < m_; ++j) {
      S e = w.reg[o[j]];
      for (int b = 0; b < k_; ++b) e = e + w.reg[lw[j * k_ + b]] * w.wdot[b];
      lambda[j] = e;
    }
  }

  template <class S>
  void outputs(const tape::Program& pr, S t, const S* x, const S* p, const S* u, S* out) const {
    Work<S>& w = std::get<Work<S>>(work_);
    run(pr, t, x, p, u, w.reg.data());
    for (std::size_t j = 0; j < pr.outputs.size(); ++j) out[j] = w.reg[pr.outputs[j]];
  }

  template <class S>
  S scalar(const tape::Program& pr, S t, const S* x, const S* p, const S* u) const {
    Work<S>& w = std::get<Work<S>>(work_);
    run(pr, t, x, p, u, w.reg.data());
    return w.reg[pr.outputs[0]];
  }

  // d(xdot)/dx (row-major n_state x n_state), one dual-number pass of rhs per column
  template <class S>
  void jacobian(S t, const S* x, const S* p, const S* u, S* J) const {
    using D = Dual<S>;
    Work<D>& w = std::get<Work<D>>(work_);
    seed(w, x, p, u);
    for (int j = 0; j < ns_; ++j) {
      w.xs[j].d = 1;
      rhs<D>(D(t), w.xs.data(), w.ps.data(), w.us.data(), w.out.data());
      w.xs[j].d = 0;
      for (int i = 0; i < ns_; ++i) J[i * ns_ + j] = w.out[i].d;
    }
  }

  // d(xdot)/du (row-major n_state x n_inputs)
  template <class S>
  void input_jacobian(S t, const S* x, const S* p, const S* u, S* B) const {
    using D = Dual<S>;
    Work<D>& w = std::get<Work<D>>(work_);
    seed(w, x, p, u);
    for (int j = 0; j < nu_; ++j) {
      w.us[j].d = 1;
      rhs<D>(D(t), w.xs.data(), w.ps.data(), w.us.data(), w.out.data());
      w.us[j].d = 0;
      for (int i = 0; i < ns_; ++i) B[i * nu_ + j] = w.out[i].d;
    }
  }

 private:
  template <class S>
  struct Work {
    std::vector<S> reg;  // one per instruction of the largest program
    std::vector<S> mass, vec, wdot, qdd, ws;
    std::vector<S> xs, ps, us, out;  // the dual seeds (jacobian)
  };

  template <class S>
  void size(Work<S>& w, std::size_t regs) const {
    const int N = std::max(n_, k_);
    w.reg.resize(std::max<std::size_t>(regs, 1));
    w.mass.resize(std::size_t(N * N) + 1);
    w.vec.resize(std::size_t(N + m_ * n_ + m_) + 1);
    w.wdot.resize(std::size_t(k_) + 1);
    w.qdd.resize(std::size_t(n_) + 1);
    w.ws.resize(m_ > 0 && m_ < n_ ? std::size_t(detail::null_space_workspace(n_, m_)) : 1);
    w.xs.resize(std::size_t(ns_) + 1);
    w.ps.resize(std::size_t(np_) + 1);
    w.us.resize(std::size_t(nu_) + 1);
    w.out.resize(std::size_t(ns_) + 1);
  }

  template <class D, class S>
  void seed(Work<D>& w, const S* x, const S* p, const S* u) const {
    for (int i = 0; i < ns_; ++i) w.xs[i] = D(x[i]);
    for (int i = 0; i < np_; ++i) w.ps[i] = D(p[i]);
    for (int i = 0; i < nu_; ++i) w.us[i] = D(u[i]);
  }

  std::array<const tape::Program*, 9> programs() const {
    return {&tp_.rhs,
            &tp_.reactions,
            &tp_.kinematics,
            &tp_.kinetic_energy,
            &tp_.potential_energy,
            &tp_.constraint_residuals,
            &tp_.position_residuals,
            &tp_.constraint_matrix,
            &tp_.pivots};
  }

  template <class S>
  static void run(const tape::Program& pr, S t, const S* x, const S* p, const S* u, S* r) {
    using R = detail::real_t<S>;
    using std::cos, std::exp, std::log, std::pow, std::sin, std::sqrt, std::tan;
    const tape::Instr* code = pr.code.data();
    const long double* c = pr.constants.data();
    for (std::size_t i = 0, n = pr.code.size(); i < n; ++i) {
      const tape::Instr in = code[i];
      switch (in.op) {
        case tape::Op::x:
          r[i] = x[in.a];
          break;
        case tape::Op::p:
          r[i] = p[in.a];
          break;
        case tape::Op::u:
          r[i] = u[in.a];
          break;
        case tape::Op::t:
          r[i] = t;
          break;
        case tape::Op::constant:
          r[i] = S(static_cast<R>(c[in.a]));
          break;
        case tape::Op::add:
          r[i] = r[in.a] + r[in.b];
          break;
        case tape::Op::sub:
          r[i] = r[in.a] - r[in.b];
          break;
        case tape::Op::mul:
          r[i] = r[in.a] * r[in.b];
          break;
        case tape::Op::div:
          r[i] = r[in.a] / r[in.b];
          break;
        case tape::Op::neg:
          r[i] = -r[in.a];
          break;
        case tape::Op::powi:
          r[i] = powi(r[in.a], int(in.b));
          break;
        case tape::Op::pow:
          r[i] = pow(r[in.a], r[in.b]);
          break;
        case tape::Op::sqrt:
          r[i] = sqrt(r[in.a]);
          break;
        case tape::Op::sin:
          r[i] = sin(r[in.a]);
          break;
        case tape::Op::cos:
          r[i] = cos(r[in.a]);
          break;
        case tape::Op::tan:
          r[i] = tan(r[in.a]);
          break;
        case tape::Op::exp:
          r[i] = exp(r[in.a]);
          break;
        case tape::Op::log:
          r[i] = log(r[in.a]);
          break;
      }
    }
  }

  // emit_header.cpp mass_and_force: Mbar (lower triangle) and f from the outputs at o, then
  // Mbar wdot = f (Eq. 35b) by division (diagonal Mbar) or LDL^T; returns the next output.
  template <class S>
  const std::int32_t* mass_and_force(Work<S>& w, const std::int32_t* o, bool diagonal) const {
    const int k = k_;
    if (k == 0) return o;
    S* M = w.mass.data();
    for (int a = 0; a < k; ++a)
      for (int b = 0; b <= a; ++b) M[a * k + b] = w.reg[*o++];
    for (int a = 0; a < k; ++a) w.wdot[a] = w.reg[*o++];
    if (diagonal) {
      bool spd = true;
      for (int a = 0; a < k; ++a) spd = spd && M[a * k + a] > S(0);
      if (spd)
        for (int a = 0; a < k; ++a) w.wdot[a] /= M[a * k + a];
      else
        detail::poison(w.wdot.data(), k);
      return o;
    }
    if (detail::ldlt_factor(M, k))
      detail::ldlt_solve(M, k, w.wdot.data());
    else
      detail::poison(w.wdot.data(), k);
    return o;
  }

  // emit_header.cpp null_space_solve: M (full), h, a, gamma from the outputs at o, then q''.
  template <class S>
  void null_space(Work<S>& w, const std::int32_t* o, S* lambda) const {
    const int n = n_, m = m_;
    S* M = w.mass.data();
    S* h = w.vec.data();
    S* a = h + n;
    S* g = a + m * n;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) M[i * n + j] = M[j * n + i] = w.reg[*o++];
    for (int i = 0; i < n; ++i) h[i] = w.reg[*o++];
    if (m == 0) {
      for (int i = 0; i < n; ++i) w.qdd[i] = -h[i];
      if (detail::ldlt_factor(M, n))
        detail::ldlt_solve(M, n, w.qdd.data());
      else
        detail::poison(w.qdd.data(), n);
      return;
    }
    for (int j = 0; j < m * n; ++j) a[j] = w.reg[*o++];
    for (int j = 0; j < m; ++j) g[j] = w.reg[*o++];
    detail::null_space_solve(M, h, a, g, w.qdd.data(), lambda, n, m, w.ws.data());
  }

  tape::Tape tp_;
  int n_ = 0, m_ = 0, k_ = 0, ns_ = 0, np_ = 0, nu_ = 0;
  mutable std::tuple<Work<double>, Work<long double>, Work<Dual<double>>, Work<Dual<long double>>> work_;
};

namespace {

template <class S>
void bind(const Evaluator& e, Kernels<S>& k, bool only_missing) {
  using V = typename Kernels<S>::Vector;
  using Sc = typename Kernels<S>::Scalar;
  const tape::Tape& tp = e.tape();
  const void* ctx = &e;
  const auto set = [&](V& slot, V value) {
    if (!only_missing || !slot) slot = value;
  };
  const auto program = [&](V& slot, const tape::Program& pr,
                           void (*fn)(const void*, S, const S*, const S*, const S*, S*)) {
    if (pr.present) set(slot, V(fn, ctx));
  };
  if (!only_missing) {
    k.rhs = V([](const void* c, S t, const S* x, const S* p, const S* u,
                 S* o) { static_cast<const Evaluator*>(c)->rhs(t, x, p, u, o); },
              ctx);
    program(k.reactions, tp.reactions, [](const void* c, S t, const S* x, const S* p, const S* u, S* o) {
      static_cast<const Evaluator*>(c)->reactions(t, x, p, u, o);
    });
    k.kinematics = V(
        [](const void* c, S t, const S* x, const S* p, const S* u, S* o) {
          const auto* e = static_cast<const Evaluator*>(c);
          e->outputs(e->tape().kinematics, t, x, p, u, o);
        },
        ctx);
    program(k.constraint_residuals, tp.constraint_residuals,
            [](const void* c, S t, const S* x, const S* p, const S* u, S* o) {
              const auto* e = static_cast<const Evaluator*>(c);
              e->outputs(e->tape().constraint_residuals, t, x, p, u, o);
            });
    program(k.position_residuals, tp.position_residuals,
            [](const void* c, S t, const S* x, const S* p, const S* u, S* o) {
              const auto* e = static_cast<const Evaluator*>(c);
              e->outputs(e->tape().position_residuals, t, x, p, u, o);
            });
    program(k.constraint_matrix, tp.constraint_matrix,
            [](const void* c, S t, const S* x, const S* p, const S* u, S* o) {
              const auto* e = static_cast<const Evaluator*>(c);
              e->outputs(e->tape().constraint_matrix, t, x, p, u, o);
            });
    program(k.pivots, tp.pivots, [](const void* c, S t, const S* x, const S* p, const S* u, S* o) {
      const auto* e = static_cast<const Evaluator*>(c);
      e->outputs(e->tape().pivots, t, x, p, u, o);
    });
    if (tp.kinetic_energy.present)
      k.kinetic_energy = Sc(
          [](const void* c, S t, const S* x, const S* p, const S* u) {
            const auto* e = static_cast<const Evaluator*>(c);
            return e->scalar(e->tape().kinetic_energy, t, x, p, u);
          },
          ctx);
    if (tp.potential_energy.present)
      k.potential_energy = Sc(
          [](const void* c, S t, const S* x, const S* p, const S* u) {
            const auto* e = static_cast<const Evaluator*>(c);
            return e->scalar(e->tape().potential_energy, t, x, p, u);
          },
          ctx);
  }
  set(k.jacobian, V([](const void* c, S t, const S* x, const S* p, const S* u,
                       S* o) { static_cast<const Evaluator*>(c)->jacobian(t, x, p, u, o); },
                    ctx));
  set(k.input_jacobian, V([](const void* c, S t, const S* x, const S* p, const S* u,
                             S* o) { static_cast<const Evaluator*>(c)->input_jacobian(t, x, p, u, o); },
                          ctx));
}

constexpr const char* kForwardMode = "forward-mode derivatives of the tape (evaluator)";

}  // namespace

std::shared_ptr<const CompiledModel> interpreted_model(tape::Tape tp, std::string* error) {
  auto e = std::make_shared<Evaluator>(std::move(tp));
  if (const std::string why = e->check(); !why.empty()) {
    if (error) *error = "the tape does not fit its model: " + why;
    return nullptr;
  }
  const tape::Tape& t = e->tape();
  auto m = std::make_shared<CompiledModel>();
  m->name = t.name;
  m->n_coordinates = t.n, m->n_constraints = t.m, m->n_speeds = t.k, m->n_state = t.n_state();
  m->n_parameters = int(t.parameter_names.size()), m->n_inputs = int(t.input_names.size());
  m->state_names = t.state_names, m->parameter_names = t.parameter_names, m->input_names = t.input_names;
  m->reaction_names = t.reaction_names, m->pivot_names = t.pivot_names;
  m->formulation_kind = t.formulation_kind;
  m->holonomic_rows = t.holonomic_rows;
  m->n_holonomic = int(t.holonomic_rows.size()), m->n_pivots = int(t.pivot_names.size());
  m->has_potential_energy = t.potential_energy.present;
  m->default_parameters = t.parameter_defaults;
  m->default_inputs.assign(t.input_names.size(), 0.0);
  m->jacobian_kind = kForwardMode, m->input_jacobian_kind = kForwardMode;
  m->analytic_jacobian = true;
  m->backend = "interpreted";
  m->kernel_sources = "all kernels from the tape evaluator";
  bind(*e, m->f64, false);
  bind(*e, m->f80, false);
  m->keep_alive = e;
  return m;
}

std::shared_ptr<const CompiledModel> completed_model(std::shared_ptr<const CompiledModel> compiled,
                                                     tape::Tape tp, std::string* error) {
  const bool jac = compiled->f64.jacobian && compiled->f64.input_jacobian;
  const bool f80 = static_cast<bool>(compiled->f80.rhs);
  if (jac && f80) return compiled;
  auto e = std::make_shared<Evaluator>(std::move(tp));
  if (const std::string why = e->check(); !why.empty()) {
    if (error) *error = "the tape does not fit its model: " + why;
    return nullptr;
  }
  if (e->tape().n_state() != compiled->n_state) {
    if (error) *error = "the tape and the compiled object are of different models";
    return nullptr;
  }
  auto m = std::make_shared<CompiledModel>(*compiled);
  std::vector<std::string> from_tape;
  if (!jac) {
    bind(*e, m->f64, true);
    m->jacobian_kind = kForwardMode, m->input_jacobian_kind = kForwardMode;
    m->analytic_jacobian = true;
    from_tape.push_back("jacobian, input_jacobian");
  }
  if (!f80) {
    bind(*e, m->f80, false);
    from_tape.push_back("long double");
  }
  m->kernel_sources = fmt::format("compiled object; from the tape evaluator: {}", fmt::join(from_tape, "; "));
  m->keep_alive = std::make_shared<std::pair<std::shared_ptr<const void>, std::shared_ptr<Evaluator>>>(
      compiled->keep_alive, e);
  return m;
}

}  // namespace maggi::run

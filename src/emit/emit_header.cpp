#include <fmt/format.h>

#include <cstdio>
#include <functional>
#include <regex>
#include <sstream>
#include <unordered_set>

#include "emit/emit.hpp"
#include "emit/printers.hpp"
#include "emit/templates.hpp"

namespace maggi {

using namespace GiNaC;

namespace {

// Temporaries per part function of a kernel split for having more than --split-at of them: g++'s
// register allocation grows faster than linearly with a function's size, and once a kernel is split
// smaller parts cost nothing per call (bench/README.md, "rhs and reactions share their code": n-trailer
// N = 32, parts of 500 instead of 1500: g++ -O2 18 % less CPU and 30 % less memory, rhs per call the
// same). Kernels up to --split-at stay one function, which is faster per call than any split.
constexpr size_t kPartSize = 500;

// Tangent directions per dual-number evaluation of rhs in the AD Jacobians (bench/jacobian_bench).
constexpr int kJacobianChunk = 8;
// The tape jacobian takes all directions in one pass where its register file of dual numbers fits
// in this many doubles (n-trailer N = 32: 37 directions x 1209 registers, 367 KB, on the stack as
// every kernel's workspace), else as few equal passes as fit: its cost per step is mostly the
// dispatch, which one wide pass pays once (passes of 8 instead made N = 32's jacobian 1.8x and
// N = 16's 1.6x slower; bench/README.md, "The jacobian on rhs's tape").
constexpr long kTapeRegisterDoubles = 48 * 1024;

using SymSet = std::unordered_set<ex, std::hash<ex>, ex_is_equal>;

// The C++ text of a kernel's output i, as a function's tail reads it (rhs_tail).
using OutputText = std::function<std::string(size_t)>;

void used_symbols(const ex& e, SymSet& seen, SymSet& out) {
  if (is_a<symbol>(e)) {
    out.insert(e);
    return;
  }
  if (!seen.insert(e).second) return;
  for (size_t i = 0; i < e.nops(); ++i) used_symbols(e.op(i), seen, out);
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

// Text inside a C++ string literal.
std::string escaped(const std::string& text) {
  std::string s;
  for (char c : text) s += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return s;
}

std::string quoted_array(const std::string& name, const std::string& size, const std::vector<std::string>& items) {
  std::vector<std::string> q;
  for (const auto& i : items) q.push_back("\"" + i + "\"");
  if (q.empty()) return fmt::format("inline constexpr std::array<const char*, {}> {}{{}};\n", size, name);
  return fmt::format("inline constexpr std::array<const char*, {}> {}{{{{{}}}}};\n", size, name, join(q, ", "));
}

// `using std::cos;` etc. for the math functions the code calls: they are printed unqualified so
// that an automatic-differentiation Scalar's own are found by argument-dependent lookup.
std::string math_usings(const std::string& code) {
  static const char* names[] = {"cos", "exp", "log", "pow", "sin", "sqrt", "tan"};
  std::string s;
  for (const char* f : names) {
    static const std::regex word_start("[A-Za-z0-9_.:]");
    const std::string call = std::string(f) + "(";
    for (size_t at = code.find(call); at != std::string::npos; at = code.find(call, at + 1))
      if (at == 0 || !std::regex_match(code.substr(at - 1, 1), word_start)) {
        s += fmt::format("  using std::{};\n", f);
        break;
      }
  }
  return s;
}

class HeaderWriter {
 public:
  // rhs_tape: rhs's tape where the jacobian is AD on it (KernelSet::jacobian_tape), else nullptr
  HeaderWriter(const ModelSpec& spec, const MaggiSystem& sys, size_t split_at, const tape::Program* rhs_tape)
      : spec_(spec),
        sys_(sys),
        rhs_tape_(rhs_tape),
        cpp_(namer()),
        split_at_(split_at),
        part_size_(std::min(split_at, kPartSize)) {}

  std::string declarations(const KernelSet& ks) const {
    std::string s;
    s += "// Parameters with the model's defaults; one member per parameter, in model order.\n";
    s += "template <class Scalar>\nstruct BasicParameters {\n";
    for (const auto& p : spec_.parameters)
      s += fmt::format("  Scalar {} = static_cast<Scalar>({}L);\n", p.name, literal(p));
    s += "};\nusing Parameters = BasicParameters<double>;\n\n";
    s += "// Impressed-force inputs, supplied at run time (default 0).\n";
    s += "template <class Scalar>\nstruct BasicInputs {\n";
    for (const auto& u : spec_.inputs) s += fmt::format("  Scalar {} = 0;\n", u.name);
    s += "};\nusing Inputs = BasicInputs<double>;\n\n";
    s += fmt::format(
        "inline constexpr int n_coordinates = {}, n_constraints = {}, n_speeds = {}, n_state = {},\n"
        "                     n_parameters = {}, n_inputs = {};\n",
        sys_.n, sys_.m, sys_.k, sys_.n + sys_.k, spec_.parameters.size(), spec_.inputs.size());
    s += fmt::format("inline constexpr const char* model_name = \"{}\";\n", spec_.name);
    s += fmt::format("inline constexpr const char* formulation = \"{}\";\n", formulation());
    s += fmt::format("// maggi: x = [q, speeds of the completion]; hadamard: the same with the independent q'; "
                     "null_space: x = [q, q']\n"
                     "inline constexpr const char* formulation_kind = \"{}\";\n", formulation_kind());
    if (!sys_.formulation_choice.empty())  // why this one (formulation: auto says what it chose and why)
      s += fmt::format("inline constexpr const char* formulation_choice = \"{}\";\n",
                       escaped(sys_.formulation_choice));
    s += "// How jacobian and input_jacobian are formed: \"symbolic\" (straight-line derivatives),\n"
         "// \"forward-mode AD\" (rhs evaluated on detail_::Dual numbers) or \"forward-mode AD on the rhs\n"
         "// tape\" (rhs's kernel as a table, detail_::rhs_tape_, run on detail_::Dual numbers).\n";
    s += fmt::format("inline constexpr const char* jacobian_kind = \"{}\";\n", jacobian_kind(ks));
    s += fmt::format("inline constexpr const char* input_jacobian_kind = \"{}\";\n",
                     ks.jacobian_symbolic ? "forward-mode AD" : jacobian_kind(ks));
    s += quoted_array("state_names", "n_state", state_names());
    std::vector<std::string> pn, in, rn;
    for (const auto& p : spec_.parameters) pn.push_back(p.name);
    for (const auto& u : spec_.inputs) in.push_back(u.name);
    for (int j = 0; j < sys_.m; ++j) rn.push_back(reaction_name(sys_, j));
    s += quoted_array("parameter_names", "n_parameters", pn);
    std::vector<std::string> defaults;
    for (const auto& p : spec_.parameters) defaults.push_back(literal(p));
    s += fmt::format("inline constexpr std::array<double, n_parameters> parameter_defaults{}",
                     defaults.empty() ? std::string("{};\n") : "{{" + join(defaults, ", ") + "}};\n");
    s += quoted_array("input_names", "n_inputs", in);
    s += quoted_array("reaction_names", "n_constraints", rn);
    s += "\n// Constraint rows given at position level, f_k(q,t) = 0 (position_residuals gives f_k, in this order).\n";
    std::vector<std::string> hr;
    for (int j : sys_.holonomic_rows) hr.push_back(std::to_string(j));
    s += fmt::format("inline constexpr int n_holonomic = {};\n", hr.size());
    s += fmt::format("inline constexpr std::array<int, n_holonomic> holonomic_rows{}",
                     hr.empty() ? std::string("{};\n") : "{{" + join(hr, ", ") + "}};\n");
    s += "// Where this formulation divides by a quantity that can vanish: pivots gives them, in this order.\n";
    std::vector<std::string> pv;
    for (const auto& p : sys_.singular) {
      std::string e = cpp_.print(p.expression);  // the simplest form, which pivots() evaluates
      if (e.size() > SingularSet::kMaxWhere) e = e.substr(0, SingularSet::kMaxWhere - 40) + "...";
      pv.push_back(fmt::format("{} ({})", e, p.what));
    }
    s += fmt::format("inline constexpr int n_pivots = {};\n", pv.size());
    s += quoted_array("pivot_names", "n_pivots", pv);
    s += "\n// Build the structs from arrays in parameter_names / input_names order (for runtimes and sweeps).\n";
    s += from_array("BasicParameters", "parameters_from_array", pn);
    s += from_array("BasicInputs", "inputs_from_array", in);
    s += "\n// The structs in another scalar type (an automatic-differentiation type: constants, no derivative).\n";
    s += cast("BasicParameters", "cast_parameters", pn);
    s += cast("BasicInputs", "cast_inputs", in);
    return s;
  }

  // Names of the temporaries of the kernel about to be printed: locals, or for a large kernel
  // entries of a workspace array filled by part functions (one huge function is what makes g++
  // slow: its time grows faster than linearly with the size of a function). A kernel that
  // continues a split `base` (Kernel::base_body) shares base's part functions: its workspace is
  // base's followed by its own temporaries, so g++ sees base's code once.
  void begin(const Kernel& k, const Kernel* base = nullptr) const {
    split_names_.clear();
    shared_ = nullptr;
    if (base && k.base_body > 0 && base->body.size() > split_at_) {
      shared_ = base;
      for (size_t i = 0; i < base->body.size(); ++i)
        split_names_[base->body[i].lhs] = fmt::format("v_[{}]", i);
      for (size_t i = k.base_body; i < k.body.size(); ++i)
        split_names_[k.body[i].lhs] = fmt::format("v_[{}]", slot(k, i));
      return;
    }
    if (k.body.size() <= split_at_) return;
    for (size_t i = 0; i < k.body.size(); ++i) split_names_[k.body[i].lhs] = fmt::format("v_[{}]", i);
  }

  // Where temporary i of k lives in the workspace v_ (begin).
  size_t slot(const Kernel& k, size_t i) const {
    return shared_ ? shared_->body.size() + (i - k.base_body) : i;
  }

  static size_t parts(size_t temporaries, size_t per_part) { return (temporaries + per_part - 1) / per_part; }

  std::string function(const Kernel& k, const std::string& name, const std::string& doc, const std::string& out_param,
                       const std::string& tail, const std::string& ret = "void") const {
    const std::string params =
        "[[maybe_unused]] Scalar t, [[maybe_unused]] const Scalar* x_,\n"
        "    [[maybe_unused]] const BasicParameters<Scalar>& p_, [[maybe_unused]] const BasicInputs<Scalar>& u_";
    std::string s, calls;
    const bool split = !split_names_.empty();
    const size_t own = shared_ ? k.base_body : 0;  // the first temporary this function's parts compute
    size_t workspace = k.body.size();
    if (shared_) {
      workspace = shared_->body.size() + (k.body.size() - k.base_body);
      for (size_t part = 0; part < parts(shared_->body.size(), part_size_); ++part)
        calls += fmt::format("  detail_::{}_part{}(t, x_, p_, u_, v_);\n", shared_->name, part);
    }
    if (split) {
      for (size_t start = own, part = 0; start < k.body.size(); start += part_size_, ++part) {
        size_t end = std::min(k.body.size(), start + part_size_);
        std::vector<ex> rhs;
        for (size_t i = start; i < end; ++i) rhs.push_back(k.body[i].rhs);
        s += fmt::format("namespace detail_ {{\ntemplate <class Scalar>\nvoid {}_part{}({}, Scalar* v_) {{\n", name, part,
                         params);
        std::string body = unpack(rhs);
        for (size_t i = start; i < end; ++i)
          body += fmt::format("  v_[{}] = {};\n", slot(k, i), cpp_.print(k.body[i].rhs));
        s += math_usings(body) + body;
        s += "}\n}  // namespace detail_\n\n";
        calls += fmt::format("  detail_::{}_part{}(t, x_, p_, u_, v_);\n", name, part);
      }
    }
    s += doc;
    s += fmt::format("template <class Scalar>\n{} {}({}{}) {{\n", ret, name, params, out_param.empty() ? "" : ", " + out_param);
    s += fmt::format("  // {} temporaries, {} operations\n", k.body.size(), k.ops);
    std::string body;
    if (split) {
      body += unpack(k.outputs);
      if (shared_)
        body += fmt::format(
            "  // the temporaries: {} of {}'s, computed by its {} parts, then {} in {} parts\n  Scalar "
            "v_[{}];\n",
            k.base_body, shared_->name, parts(shared_->body.size(), part_size_), k.body.size() - k.base_body,
            parts(k.body.size() - k.base_body, part_size_), workspace);
      else
        body += fmt::format("  // the temporaries, computed in {} parts\n  Scalar v_[{}];\n",
                            parts(k.body.size(), part_size_), workspace);
      body += calls;
    } else {
      std::vector<ex> all;
      for (const auto& a : k.body) all.push_back(a.rhs);
      for (const auto& o : k.outputs) all.push_back(o);
      body += unpack(all);
      for (const auto& a : k.body) body += fmt::format("  const Scalar {} = {};\n", a.lhs.get_name(), cpp_.print(a.rhs));
    }
    body += tail;
    s += math_usings(body) + body;
    s += "}\n\n";
    return s;
  }

  // Fill Mbar and f from the kernel outputs at idx and solve Mbar wdot = f (Eq. 35b) by LDL^T:
  // after this, Mbar_ holds the factorization and wdot_ the accelerations.
  std::string mass_and_force(const Kernel& kr, size_t& idx, const OutputText& out) const {
    const int k = sys_.k;
    std::string t;
    if (k == 0) return t;
    t += fmt::format("  Scalar Mbar_[{0}][{0}];\n  Scalar wdot_[{0}];\n", k);
    bool diagonal = true;
    for (int a = 0; a < k; ++a)
      for (int b = 0; b <= a; ++b) {
        if (a != b && !kr.outputs[idx].is_zero()) diagonal = false;
        t += fmt::format("  Mbar_[{}][{}] = {};\n", a, b, out(idx++));
      }
    for (int a = 0; a < k; ++a) t += fmt::format("  wdot_[{}] = {};\n", a, out(idx++));
    if (diagonal) {
      // The quasi-velocities decouple the inertia (Mbar diagonal by construction): divide.
      t += "  // Mbar is diagonal for these quasi-velocities: each speed has its own equation.\n";
      std::string cond;
      for (int a = 0; a < k; ++a) cond += fmt::format("{}Mbar_[{}][{}] > Scalar(0)", a ? " && " : "", a, a);
      t += fmt::format("  [[maybe_unused]] const bool spd_ = {};\n", cond);
      t += "  if (spd_) {\n";
      for (int a = 0; a < k; ++a) t += fmt::format("    wdot_[{0}] /= Mbar_[{0}][{0}];\n", a);
      t += "  } else {\n    detail_::poison(wdot_);\n  }\n";
      return t;
    }
    t += "  // Mbar is the reduced mass matrix, symmetric positive definite: LDL^T, never an inverse.\n";
    t += "  [[maybe_unused]] const bool spd_ = detail_::ldlt_factor(Mbar_);\n";
    t += "  if (spd_) detail_::ldlt_solve(Mbar_, wdot_);\n  else detail_::poison(wdot_);\n";
    return t;
  }

  // Fill M, h, a, gamma from the kernel outputs at idx (see optimize.hpp) and solve for q'' (and
  // lambda_ when `reactions`): after this, qdd_ holds the accelerations.
  std::string null_space_solve(size_t& idx, bool reactions, const OutputText& out) const {
    const int n = sys_.n, m = sys_.m;
    std::string t = fmt::format("  Scalar M_[{0}][{0}];\n  Scalar h_[{0}];\n  Scalar qdd_[{0}];\n", n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) {
        t += fmt::format("  M_[{}][{}] = {};\n", i, j, out(idx++));
        if (i != j) t += fmt::format("  M_[{}][{}] = M_[{}][{}];\n", j, i, i, j);
      }
    for (int i = 0; i < n; ++i) t += fmt::format("  h_[{}] = {};\n", i, out(idx++));
    if (m == 0) {
      t += "  // no constraints: M q'' = -h by LDL^T (Lagrange's equations)\n";
      for (int i = 0; i < n; ++i) t += fmt::format("  qdd_[{0}] = -h_[{0}];\n", i);
      t += "  if (detail_::ldlt_factor(M_)) detail_::ldlt_solve(M_, qdd_);\n  else detail_::poison(qdd_);\n";
      return t;
    }
    t += fmt::format("  Scalar a_[{0}][{1}];\n  Scalar g_[{0}];\n", m, n);
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < n; ++i) t += fmt::format("  a_[{}][{}] = {};\n", j, i, out(idx++));
    for (int j = 0; j < m; ++j) t += fmt::format("  g_[{}] = {};\n", j, out(idx++));
    t += "  // Maggi's equations (35b) on an orthonormal null-space basis of a, computed here (QR)\n";
    t += fmt::format("  detail_::null_space_solve(M_, h_, a_, g_, qdd_, {});\n",
                     reactions ? "lambda_" : "static_cast<Scalar*>(nullptr)");
    return t;
  }

  // What rhs does after its kernel: xdot from the outputs (optimize.hpp's layout), Mbar wdot = f
  // (Eq. 35b) or the null-space solve. out(i) is the text of output i: the printed expression in rhs,
  // a register in the tape's rhs_on_tape (so both solve alike).
  std::string rhs_tail(const Kernel& kr, const OutputText& out) const {
    const int n = sys_.n, k = sys_.k;
    size_t idx = 0;
    std::string t;
    if (sys_.formulation == Formulation::null_space) {
      t += "  // the coordinates' rates are the state's speeds\n";
      for (int i = 0; i < n; ++i) t += fmt::format("  xdot_[{}] = {};\n", i, out(idx++));
      t += null_space_solve(idx, false, out);
      for (int i = 0; i < n; ++i) t += fmt::format("  xdot_[{}] = qdd_[{}];\n", n + i, i);
      return t;
    }
    t += "  // q' = A w + A_{n+1} (Eq. 20)\n";
    for (int i = 0; i < n; ++i) t += fmt::format("  xdot_[{}] = {};\n", i, out(idx++));
    t += "  // Maggi's equations (35b): Mbar(q,t) wdot = f(q,w,t)\n";
    t += mass_and_force(kr, idx, out);
    for (int a = 0; a < k; ++a) t += fmt::format("  xdot_[{}] = wdot_[{}];\n", n + a, a);
    return t;
  }

  OutputText printed(const Kernel& kr) const {
    return [this, &kr](size_t i) { return cpp_.print(kr.outputs[i]); };
  }

  std::string functions(const KernelSet& ks) const {
    if (sys_.formulation == Formulation::null_space) return null_space_functions(ks) + common_functions(ks);
    return maggi_functions(ks) + common_functions(ks);
  }

  std::string null_space_functions(const KernelSet& ks) const {
    const int m = sys_.m;
    std::string s;
    {
      begin(ks.rhs);
      const std::string tail = rhs_tail(ks.rhs, printed(ks.rhs));
      s += function(ks.rhs, "rhs",
                    "// xdot = [q', q'']: M q'' + h = a^T lambda with a q'' = gamma, projected on a numeric null-space\n"
                    "// basis of a (Maggi's equations (35b) in an orthonormal basis of the admissible velocities).\n",
                    "Scalar* xdot_", tail);
    }
    if (ks.outputs.reactions) {
      begin(ks.reactions, &ks.rhs);
      size_t idx = 0;
      std::string tail = m > 0 ? null_space_solve(idx, true, printed(ks.reactions)) : std::string();
      s += function(ks.reactions, "reactions",
                    "// The constraint reactions lambda_k (Eq. 50), with Q^(r)_i = sum_k lambda_k a^k_i (Eq. 16), from\n"
                    "// the range part of E - Q at the accelerations of rhs.\n",
                    "[[maybe_unused]] Scalar* lambda_", tail);
    }
    s += outputs_function(ks.kinematics, "kinematics", "// q': the state's speeds.\n", "qdot_");
    return s;
  }

  // The functions every formulation has, after the equations of motion.
  std::string common_functions(const KernelSet& ks) const {
    const int n = sys_.n, m = sys_.m;
    std::string s;
    // energy and residual code only when the scene asks for them (KernelSet::outputs)
    if (ks.outputs.energy) {
      begin(ks.kinetic_energy);
      s += function(ks.kinetic_energy, "kinetic_energy", "// T at the state.\n", "",
                    fmt::format("  return {};\n", cpp_.print(ks.kinetic_energy.outputs[0])), "Scalar");
      begin(ks.potential_energy);
      s += function(ks.potential_energy, "potential_energy",
                    "// V(q,t) (0 when the model has none); the energy is T + V.\n", "",
                    fmt::format("  return {};\n", cpp_.print(ks.potential_energy.outputs[0])), "Scalar");
    }
    if (ks.outputs.residuals) {
      begin(ks.constraint_residuals);
      std::string tail;
      for (int j = 0; j < m; ++j)
        tail += fmt::format("  r_[{}] = {};\n", j, cpp_.print(ks.constraint_residuals.outputs[j]));
      s += function(ks.constraint_residuals, "constraint_residuals",
                    "// a^k q' + a^k_{n+1} for k = 1..m (Eq. 4): zero up to rounding on the state.\n",
                    "[[maybe_unused]] Scalar* r_", tail);
      s += outputs_function(ks.position_residuals, "position_residuals",
                            "// f_k(q,t) of the constraints given at position level (holonomic_rows): their drift.\n",
                            "f_");
    }
    s += outputs_function(ks.constraint_matrix, "constraint_matrix",
                          fmt::format("// The constraint rows a^k_i(q,t) as the model gives them, row-major ({} x {}).\n", m, n),
                          "a_");
    s += outputs_function(ks.pivots, "pivots",
                          "// The pivots of this formulation's solve of a (pivot_names): it divides by them.\n", "d_");
    s += jacobian(ks);
    s += "// double overloads (the common case; no template argument needed)\n";
    s += "inline void rhs(double t, const double* x, const Parameters& p, const Inputs& u, double* xdot) {\n"
         "  rhs<double>(t, x, p, u, xdot);\n}\n";
    if (ks.outputs.reactions)
      s += "inline void reactions(double t, const double* x, const Parameters& p, const Inputs& u, double* lambda) {\n"
           "  reactions<double>(t, x, p, u, lambda);\n}\n";
    return s;
  }

  // A function writing the kernel's outputs to out[0..].
  std::string outputs_function(const Kernel& k, const std::string& name, const std::string& doc,
                               const std::string& out) const {
    begin(k);
    std::string tail;
    for (size_t j = 0; j < k.outputs.size(); ++j) tail += fmt::format("  {}[{}] = {};\n", out, j, cpp_.print(k.outputs[j]));
    return function(k, name, doc, fmt::format("[[maybe_unused]] Scalar* {}", out), tail);
  }

  std::string maggi_functions(const KernelSet& ks) const {
    const int m = sys_.m, k = sys_.k;
    std::string s;
    {
      begin(ks.rhs);
      const std::string tail = rhs_tail(ks.rhs, printed(ks.rhs));
      s += function(ks.rhs, "rhs", "// xdot = [q', wdot]: the kinematics (20) and Maggi's equations (35b).\n",
                    "Scalar* xdot_", tail);
    }
    if (ks.outputs.reactions) {
      begin(ks.reactions, &ks.rhs);
      std::string tail;
      size_t idx = 0;
      if (m > 0) {
        tail += mass_and_force(ks.reactions, idx, printed(ks.reactions));
        tail += "  // lambda_k = I_k - Theta_k, k = 1..m (Eq. 50), at the accelerations of (35b)\n";
        size_t l0 = idx, lw = idx + m;
        for (int j = 0; j < m; ++j) {
          std::string e = cpp_.print(ks.reactions.outputs[l0 + j]);
          for (int b = 0; b < k; ++b)
            e += fmt::format(" + ({})*wdot_[{}]", cpp_.print(ks.reactions.outputs[lw + j * k + b]), b);
          tail += fmt::format("  lambda_[{}] = {};\n", j, e);
        }
      }
      s += function(ks.reactions, "reactions",
                    "// The constraint reactions lambda_k (Eq. 50), with Q^(r)_i = sum_k lambda_k a^k_i (Eq. 16).\n",
                    "[[maybe_unused]] Scalar* lambda_", tail);
    }
    s += outputs_function(ks.kinematics, "kinematics", "// q' = A w + A_{n+1} (Eq. 20).\n", "qdot_");
    return s;
  }

  // The tape interpreters (detail_::run_tape): one case per tape::Op, generated from the enum so
  // that the table the emitter writes and the code that reads it cannot disagree. The first runs
  // on any Scalar; the second, for detail_::Dual, does each step in place with the arithmetic of
  // Dual's operators (combine, chain): the same results, without a call and a copy per step.
  static std::string tape_interpreter() {
    using tape::Op;
    std::string cases, dual;
    for (int o = 0; o <= int(Op::log); ++o) {
      // any Scalar: r[s.r] = e. Dual: v, then the tangent r.d = sa a.d (+ sb b.d when sb is set)
      std::string e, v, sa, sb;
      // a table, one line per op:
      // clang-format off
      switch (Op(o)) {
        case Op::x: e = "x[s.a]"; break;
        case Op::p: e = "p[s.a]"; break;
        case Op::u: e = "u[s.a]"; break;
        case Op::t: e = "t"; break;
        case Op::constant: e = "Scalar(c[s.a])"; break;
        case Op::add: e = "r[s.a] + r[s.b]", v = "a.v + b.v", sa = "T(1)", sb = "T(1)"; break;
        case Op::sub: e = "r[s.a] - r[s.b]", v = "a.v - b.v", sa = "T(1)", sb = "T(-1)"; break;
        case Op::mul: e = "r[s.a] * r[s.b]", v = "a.v * b.v", sa = "b.v", sb = "a.v"; break;
        case Op::div: e = "r[s.a] / r[s.b]", v = "a.v / b.v", sa = "T(1) / b.v", sb = "-v / b.v"; break;
        case Op::neg: e = "-r[s.a]", v = "-a.v", sa = "T(-1)"; break;
        case Op::powi: e = "pow(r[s.a], s.b)", v = "pow(a.v, s.b)", sa = "T(s.b) * pow(a.v, s.b - 1)"; break;
        case Op::pow: e = "pow(r[s.a], r[s.b])", v = "pow(a.v, b.v)", sa = "b.v * pow(a.v, b.v - T(1))"; break;
        case Op::sqrt: e = "sqrt(r[s.a])", v = "sqrt(a.v)", sa = "T(1) / (T(2) * v)"; break;
        case Op::sin: e = "sin(r[s.a])", v = "sin(a.v)", sa = "cos(a.v)"; break;
        case Op::cos: e = "cos(r[s.a])", v = "cos(a.v)", sa = "-sin(a.v)"; break;
        case Op::tan: e = "tan(r[s.a])", v = "tan(a.v)", sa = "T(1) + v * v"; break;
        case Op::exp: e = "exp(r[s.a])", v = "exp(a.v)", sa = "v"; break;
        case Op::log: e = "log(r[s.a])", v = "log(a.v)", sa = "T(1) / a.v"; break;
      }
      // clang-format on
      cases += fmt::format("      case {}: r[s.r] = {}; break;\n", o, e);
      if (v.empty()) {
        dual += fmt::format("      case {}: r[s.r] = {}; break;\n", o,
                            Op(o) == Op::constant ? "D(T(c[s.a]))" : e);
        continue;
      }
      std::string body = fmt::format("        const T v = {};\n", v);
      if (Op(o) == Op::pow) {  // as Dual's pow: a constant exponent (b.d = 0, the kernels' case) is a chain
        body +=
            "        bool constant_exponent = true;\n"
            "        for (int j = 0; j < C; ++j) constant_exponent = constant_exponent && b.d[j] == T(0);\n"
            "        if (constant_exponent)\n"
            "          tangent_scale<T, C>(r[s.r].d, " +
            sa +
            ", a.d);\n"
            "        else\n"
            "          tangent_lincomb<T, C>(r[s.r].d, " +
            sa + ", a.d, v * log(a.v), b.d);\n";
      } else if (!sb.empty()) {
        body += fmt::format("        tangent_lincomb<T, C>(r[s.r].d, {}, a.d, {}, b.d);\n", sa, sb);
      } else {
        body += fmt::format("        tangent_scale<T, C>(r[s.r].d, {}, a.d);\n", sa);
      }
      dual += fmt::format(
          "      case {}: {{\n        const D& a = r[s.a];\n{}{}        r[s.r].v = v;\n        break;\n      "
          "}}\n",
          o, sb.empty() && Op(o) != Op::pow ? "" : "        const D& b = r[s.b];\n", body);
    }
    const std::string usings =
        "  using std::cos;\n  using std::exp;\n  using std::log;\n  using std::pow;\n  using std::sin;\n"
        "  using std::sqrt;\n  using std::tan;\n";
    // (one switch per step: its indirect jump is most of the interpreter's time)
    return std::string(
               "// A straight-line kernel as data: step i writes register r[code[i].r] from x, p, u, t,\n") +
           "// a constant c[a] or registers written before it (op codes: maggi-gen's emit/tape.hpp).\n"
           "// The tape jacobian runs rhs's tape on dual numbers: g++ compiles this loop once, not\n"
           "// rhs's code again.\n"
           "struct TapeStep {\n  unsigned char op;\n  int r, a, b;\n};\n"
           "template <class Scalar>\n"
           "void run_tape(const TapeStep* code, int size, const long double* c, [[maybe_unused]] Scalar t,\n"
           "              const Scalar* x, const Scalar* p, const Scalar* u, Scalar* r) {\n" +
           usings +
           "  for (int i = 0; i < size; ++i) {\n    const TapeStep& s = code[i];\n    switch (s.op) {\n" +
           cases + "    }\n  }\n}\n" +
           "// The same on dual numbers, in place, with the arithmetic of Dual's operators (the same\n"
           "// results to the last bit). r[s.r] may be a or b (registers are reused): v and the tangent\n"
           "// coefficients are taken first, and each tangent entry is read before it is written.\n"
           "template <class T, int C>\n"
           "void run_tape(const TapeStep* code, int size, const long double* c, [[maybe_unused]] Dual<T, C> "
           "t,\n"
           "              const Dual<T, C>* x, const Dual<T, C>* p, const Dual<T, C>* u, Dual<T, C>* r) {\n"
           "  using D = Dual<T, C>;\n" +
           usings +
           "  for (int i = 0; i < size; ++i) {\n    const TapeStep& s = code[i];\n    switch (s.op) {\n" +
           dual + "    }\n  }\n}\n";
  }

  // rhs's tape as tables and rhs_on_tape, the same function as rhs (its tail is rhs's, reading
  // registers), then jacobian and input_jacobian by forward mode through it.
  std::string tape_jacobian(const KernelSet& ks) const {
    const tape::Program& pr = *rhs_tape_;
    const tape::Slots slots = tape::allocate_slots(pr);
    const int ns = sys_.n + sys_.k, nu = int(spec_.inputs.size());
    std::string steps, consts;
    for (size_t i = 0; i < pr.code.size(); ++i) {
      const tape::Instr& in = pr.code[i];
      int a = in.a, b = in.b;
      const int operands = tape::register_operands(in.op);
      if (operands >= 1) a = slots.slot[size_t(in.a)];
      if (operands == 2) b = slots.slot[size_t(in.b)];
      steps += fmt::format("{{{},{},{},{}}},{}", int(in.op), slots.slot[i], a, b, i % 8 == 7 ? "\n" : "");
    }
    for (size_t i = 0; i < pr.constants.size(); ++i) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%LaL", pr.constants[i]);
      consts += std::string(buf) + (i % 8 == 7 ? ",\n" : ",");
    }
    std::string s = "namespace detail_ {\n" + tape_interpreter();
    s += fmt::format("// rhs's kernel as a tape: {} steps ({} operations) in {} registers.\n", pr.code.size(),
                     pr.ops, slots.count);
    s += fmt::format("inline constexpr TapeStep rhs_tape_[{}] = {{\n{}}};\n", pr.code.size(), steps);
    s += fmt::format("inline constexpr long double rhs_tape_constants_[{}] = {{{}}};\n",
                     std::max<size_t>(pr.constants.size(), 1),
                     pr.constants.empty() ? std::string("0") : consts);
    const OutputText reg = [&](size_t i) { return fmt::format("r_[{}]", slots.slot[size_t(pr.outputs[i])]); };
    std::string tail = rhs_tail(ks.rhs, reg);
    const auto as_array = [](const char* name, const char* strct, const auto& items) {
      if (items.empty()) return fmt::format("  const Scalar* {} = nullptr;\n", name);
      std::vector<std::string> v;
      for (const auto& x : items) v.push_back(fmt::format("{}.{}", strct, x.name));
      return fmt::format("  const Scalar {}[{}] = {{{}}};\n", name, items.size(), join(v, ", "));
    };
    s += "// rhs evaluated on its tape: the same function as rhs.\n"
         "template <class Scalar>\n"
         "void rhs_on_tape(Scalar t, const Scalar* x_, [[maybe_unused]] const BasicParameters<Scalar>& p_,\n"
         "                 [[maybe_unused]] const BasicInputs<Scalar>& u_, Scalar* xdot_) {\n";
    s += as_array("pa_", "p_", spec_.parameters) + as_array("ua_", "u_", spec_.inputs);
    s += fmt::format("  Scalar r_[{}];\n", std::max(slots.count, 1));
    s +=
        fmt::format("  run_tape(rhs_tape_, {}, rhs_tape_constants_, t, x_, pa_, ua_, r_);\n", pr.code.size());
    s += tail + "}\n}  // namespace detail_\n\n";
    const int width = tape_width(ns, slots.count);
    return s +
           ad_jacobian("detail_::rhs_on_tape", width,
                       fmt::format("// d(xdot)/dx, row-major (n_state x n_state), by forward-mode automatic "
                                   "differentiation of\n"
                                   "// rhs on its tape ({} directions per pass; jacobian_kind says which): "
                                   "exact to rounding, and\n"
                                   "// no second copy of rhs's code for the compiler.\n",
                                   width)) +
           ad_input_jacobian("detail_::rhs_on_tape", std::max(1, std::min(nu, width)),
                             "// d(xdot)/du, row-major (n_state x n_inputs), by forward-mode automatic "
                             "differentiation of rhs\n"
                             "// on its tape in the inputs (input_jacobian_kind).\n");
  }

  // jacobian by forward mode through f (rhs, or detail_::rhs_on_tape), `width` directions per
  // evaluation of f on detail_::Dual.
  std::string ad_jacobian(const std::string& f, int width, const std::string& doc) const {
    const int ns = sys_.n + sys_.k;
    begin(Kernel{});
    return function(
        Kernel{}, "jacobian", doc, "Scalar* J_",
        fmt::format("  using D_ = detail_::Dual<Scalar, {0}>;\n"
                    "  const BasicParameters<D_> pd_ = cast_parameters<D_>(p_);\n"
                    "  const BasicInputs<D_> ud_ = cast_inputs<D_>(u_);\n"
                    "  detail_::forward_jacobian<{0}, {1}, {1}>(\n"
                    "      x_, [&](const D_* xd_, D_* fd_) {{ {2}<D_>(D_(t), xd_, pd_, ud_, fd_); }}, J_);\n",
                    width, ns, f));
  }

  // d(xdot)/du by forward mode through f in the inputs (they enter f linearly in most models, but
  // Mbar^{-1} and the null-space solve mix them, so no cheaper closed form is assumed).
  std::string ad_input_jacobian(const std::string& f, int width, const std::string& doc) const {
    const int ns = sys_.n + sys_.k, r = static_cast<int>(spec_.inputs.size());
    std::string body;
    if (r > 0) {
      std::vector<std::string> ua;
      for (const auto& u : spec_.inputs) ua.push_back("u_." + u.name);
      body = fmt::format(
          "  using D_ = detail_::Dual<Scalar, {0}>;\n"
          "  const BasicParameters<D_> pd_ = cast_parameters<D_>(p_);\n"
          "  D_ xd_[{1}];\n"
          "  for (int i = 0; i < {1}; ++i) xd_[i] = D_(x_[i]);\n"
          "  const Scalar ua_[{2}] = {{{3}}};\n"
          "  detail_::forward_jacobian<{0}, {2}, {1}>(\n"
          "      ua_, [&](const D_* ud_, D_* fd_) {{ {4}<D_>(D_(t), xd_, pd_, inputs_from_array<D_>(ud_), "
          "fd_); }}, B_);\n",
          width, ns, r, join(ua, ", "), f);
    }
    return function(Kernel{}, "input_jacobian", doc, "[[maybe_unused]] Scalar* B_", body);
  }

  // C tangent directions per evaluation of rhs on dual numbers: all of them up to 8 (one pass), else
  // chunks of 8 (bench/jacobian: wider chunks do not pay on the n-trailers).
  static int chunk(int directions) { return std::max(1, std::min(directions, kJacobianChunk)); }

  // Directions per pass of the tape jacobian: all of them where `registers` dual numbers of that
  // width fit in kTapeRegisterDoubles, else the passes that fit, of equal width (at least 8).
  static int tape_width(int directions, int registers) {
    const long fit = std::max<long>(kJacobianChunk, kTapeRegisterDoubles / std::max(registers, 1) - 1);
    const long passes = std::max<long>(1, (directions + fit - 1) / fit);
    return std::max(1, int((directions + passes - 1) / passes));
  }

  std::string jacobian(const KernelSet& ks) const {
    const int n = sys_.n, k = sys_.k, ns = n + k;
    if (ks.jacobian_tape) return tape_jacobian(ks);
    // input_jacobian on the jacobian's Dual type where that is AD: one instantiation of rhs on it
    const std::string input_doc =
        "// d(xdot)/du, row-major (n_state x n_inputs), by forward-mode automatic differentiation of rhs\n"
        "// in the inputs (input_jacobian_kind).\n";
    if (!ks.jacobian_symbolic)
      return ad_jacobian(
                 "rhs", chunk(ns),
                 fmt::format("// d(xdot)/dx, row-major (n_state x n_state), by forward-mode automatic "
                             "differentiation of rhs\n"
                             "// ({} directions per evaluation on dual numbers; jacobian_kind says which): "
                             "exact to\n"
                             "// rounding, and no code besides rhs itself.\n",
                             chunk(ns))) +
             ad_input_jacobian("rhs", chunk(ns), input_doc);
    const Kernel& kr = ks.jacobian;
    begin(kr);
    size_t idx = 0;
    std::string tail = mass_and_force(kr, idx, printed(kr));
    tail += "  // d(q')/dx\n";
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < ns; ++j) tail += fmt::format("  J_[{}] = {};\n", i * ns + j, cpp_.print(kr.outputs[idx++]));
    tail += "  // d(wdot)/dx_j = Mbar^{-1} (df/dx_j - dMbar/dx_j wdot)\n";
    tail += fmt::format("  Scalar dM_[{0}][{0}];\n  Scalar col_[{0}];\n", k);
    for (int j = 0; j < ns; ++j) {
      for (int a = 0; a < k; ++a)
        for (int b = 0; b <= a; ++b) {
          tail += fmt::format("  dM_[{}][{}] = {};\n", a, b, cpp_.print(kr.outputs[idx++]));
          if (a != b) tail += fmt::format("  dM_[{}][{}] = dM_[{}][{}];\n", b, a, a, b);
        }
      for (int a = 0; a < k; ++a) tail += fmt::format("  col_[{}] = {};\n", a, cpp_.print(kr.outputs[idx++]));
      for (int a = 0; a < k; ++a) {
        std::string prod;
        for (int b = 0; b < k; ++b) prod += fmt::format(" - dM_[{}][{}]*wdot_[{}]", a, b, b);
        tail += fmt::format("  col_[{}] = col_[{}]{};\n", a, a, prod);
      }
      tail += "  if (spd_) detail_::ldlt_solve(Mbar_, col_);\n  else detail_::poison(col_);\n";
      for (int a = 0; a < k; ++a) tail += fmt::format("  J_[{}] = col_[{}];\n", (n + a) * ns + j, a);
    }
    return function(kr, "jacobian",
                    "// d(xdot)/dx, row-major (n_state x n_state), symbolic (jacobian_kind says which).\n",
                    "Scalar* J_", tail) +
           ad_input_jacobian("rhs", chunk(ns), input_doc);
  }

  std::vector<std::string> state_names() const {
    std::vector<std::string> v;
    for (const auto& c : spec_.coordinates) v.push_back(c.name);
    for (const auto& w : sys_.speed_names) v.push_back(w);
    return v;
  }

  std::string formulation_kind() const {
    if (sys_.formulation == Formulation::null_space) return "null_space";
    return sys_.hadamard ? "hadamard" : "maggi";
  }

  std::string formulation() const {
    if (sys_.formulation == Formulation::null_space)
      return "null space: state (q, q'), M q'' + h = a^T lambda with a q'' = gamma, projected on an orthonormal "
             "basis of the null space of a from a QR at each evaluation (no singular set where a has full rank)";
    if (sys_.hadamard) {
      std::vector<std::string> dep;
      for (int j : sys_.dependent) dep.push_back(spec_.coordinates[j].name + "'");
      return fmt::format("Hadamard/Maggi special form (Eqs. 36-43), dependent velocities {}", join(dep, ", "));
    }
    if (sys_.m == 0) return "Lagrange (no constraints: Maggi's equations (35b) with a = 1)";
    return fmt::format("Maggi's equations (35b) in the quasi-velocities {} (Eq. 19)", join(sys_.speed_names, ", "));
  }

 private:
  // e as a decimal of 40 significant digits (GiNaC prints floats as 0.314... or 3.14...E-15, both C++ syntax)
  static std::string decimal(const ex& e) {
    const long saved = Digits;
    Digits = 40;
    std::ostringstream os;
    os << e.evalf();
    Digits = saved;
    return os.str();
  }

  static std::string literal(const Parameter& p) {
    // The text as written when it is a plain decimal (exact in long double); a constant expression
    // (pi/10) as a decimal of 40 significant digits, which the compiler rounds correctly to long double.
    static const std::string digits = "0123456789.eE+-";
    bool plain = !p.default_text.empty() && p.default_text.find_first_not_of(digits) == std::string::npos;
    std::string s = plain ? p.default_text : fmt::format("{:.17g}", p.default_value);
    if (!plain && !p.default_exact.is_zero()) s = decimal(p.default_exact);
    if (s.find_first_of(".eE") == std::string::npos) s += ".0";
    return s;
  }

  std::string cast(const std::string& type, const std::string& fn, const std::vector<std::string>& names) const {
    std::string s = fmt::format(
        "template <class To, class From>\n{0}<To> {1}([[maybe_unused]] const {0}<From>& from) {{\n  {0}<To> r;\n", type, fn);
    for (const auto& n : names) s += fmt::format("  r.{0} = To(from.{0});\n", n);
    s += "  return r;\n}\n";
    return s;
  }

  std::string from_array(const std::string& type, const std::string& fn, const std::vector<std::string>& names) const {
    std::string s = fmt::format("template <class Scalar>\n{}<Scalar> {}([[maybe_unused]] const Scalar* values) {{\n  {}<Scalar> r;\n",
                                type, fn, type);
    for (size_t i = 0; i < names.size(); ++i) s += fmt::format("  r.{} = values[{}];\n", names[i], i);
    s += "  return r;\n}\n";
    return s;
  }

  std::string unpack(const std::vector<ex>& exprs) const {
    SymSet seen, used;
    for (const auto& e : exprs) used_symbols(e, seen, used);
    std::string s;
    for (int i = 0; i < sys_.n; ++i)
      if (used.count(sys_.q[i])) s += fmt::format("  const Scalar {} = x_[{}];\n", spec_.coordinates[i].name, i);
    for (int b = 0; b < sys_.k; ++b)
      if (used.count(sys_.w[b])) s += fmt::format("  const Scalar {} = x_[{}];\n", sys_.speed_names[b], sys_.n + b);
    for (const auto& p : spec_.parameters)
      if (used.count(p.sym)) s += fmt::format("  const Scalar {0} = p_.{0};\n", p.name);
    for (const auto& u : spec_.inputs)
      if (used.count(u.sym)) s += fmt::format("  const Scalar {0} = u_.{0};\n", u.name);
    return s;
  }

  SymbolNamer namer() const {
    return [this](const symbol& s) {
      auto it = split_names_.find(s);
      return it != split_names_.end() ? it->second : s.get_name();
    };
  }

  const ModelSpec& spec_;
  const MaggiSystem& sys_;
  const tape::Program* rhs_tape_;
  CppPrinter cpp_;
  size_t split_at_;
  size_t part_size_;  // temporaries per part function of a split kernel
  mutable std::unordered_map<ex, std::string, std::hash<ex>, ex_is_equal> split_names_;
  mutable const Kernel* shared_ = nullptr;  // the base whose part functions the current kernel calls
};

std::string names_or(const std::vector<std::string>& v, const char* none) {
  return v.empty() ? std::string(none) : join(v, ", ");
}

// The top comment's account of what the code was specialized for (effects, outputs, folded
// parameters, the scene), so a header says what it leaves out.
std::string specialization_lines(const ModelSpec& spec) {
  const Specialization& sp = spec.specialization;
  std::string s;
  if (sp.scene_file.empty()) {
    s += "// Specialization: none (the full model: every effect, every output).\n";
    if (!sp.enabled.empty()) s += fmt::format("// Effects: {}\n", join(sp.enabled, ", "));
    return s;
  }
  s += fmt::format("// Specialized for scene {} (regenerate with `maggi-gen {} --scene {} -o FILE`):\n", sp.scene_file,
                   spec.file, sp.scene_file);
  s += fmt::format("//   effects enabled: {}\n", names_or(sp.enabled, "none"));
  s += fmt::format("//   effects disabled (compiled out): {}\n", names_or(sp.disabled, "none"));
  std::vector<std::string> out{"state"}, left;
  (sp.outputs.reactions ? out : left).push_back("reactions");
  (sp.outputs.energy ? out : left).push_back("energy");
  (sp.outputs.residuals ? out : left).push_back("residuals");
  s += fmt::format("//   outputs: {}{}\n", join(out, ", "),
                   left.empty() ? std::string() : " (not emitted: " + join(left, ", ") + ")");
  std::vector<std::string> folded;
  for (const auto& f : sp.folded) folded.push_back(f.name + " = " + f.text);
  s += fmt::format("//   folded parameters: {}\n", names_or(folded, "none"));
  std::vector<std::string> dropped = sp.dropped_parameters;
  dropped.insert(dropped.end(), sp.dropped_inputs.begin(), sp.dropped_inputs.end());
  if (!dropped.empty())
    s += fmt::format("//   left out with the disabled effects: {}\n", join(dropped, ", "));
  return s;
}

std::string comment_lines(const std::string& text) {
  if (text.empty()) return "";
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) out += "// " + line + "\n";
  return out;
}

}  // namespace

std::string emit_header(const ModelSpec& spec, const MaggiSystem& sys, const KernelSet& ks, int split_at) {
  const auto ops_or = [](bool built, const Kernel& k) { return built ? std::to_string(k.ops) : std::string("(not emitted)"); };
  const tape::Program rhs_tape = ks.jacobian_tape ? emit_rhs_program(spec, sys, ks) : tape::Program{};
  HeaderWriter w(spec, sys, static_cast<size_t>(std::max(split_at, 1)),
                 ks.jacobian_tape ? &rhs_tape : nullptr);
  std::vector<std::string> singular;
  for (const auto& s : sys.singular) singular.push_back(fmt::format("{}: {}", s.what, s.where()));
  std::map<std::string, std::string> v = {
      {"TITLE", fmt::format("{}: equations of motion and constraint reactions", spec.name)},
      {"VERSION", kVersion},
      {"SOURCE", spec.file},
      {"DESCRIPTION", comment_lines(spec.description)},
      {"FORMULATION", w.formulation()},
      {"STRATEGY", sys.strategy},
      {"SINGULAR", singular.empty() ? std::string("none") : join(singular, "; ")},
      {"N", std::to_string(sys.n)},
      {"M", std::to_string(sys.m)},
      {"K", std::to_string(sys.k)},
      {"STATE", join(w.state_names(), ", ")},
      {"SPEEDS", sys.formulation == Formulation::null_space ? "the coordinate rates q'"
                 : sys.hadamard                             ? "the independent coordinate rates (Eq. 36)"
                                                            : "the quasi-velocities (Eq. 19)"},
      {"NUMERIC_HELPERS", sys.formulation == Formulation::null_space && sys.m > 0
                              ? templates::render("null_space_solve.hpp.in", {})
                              : std::string()},
      {"OPS",
       fmt::format(
           "rhs {}, reactions {}, kinematics {}, kinetic_energy {}, constraint_residuals {}, jacobian {}",
           ks.rhs.ops, ops_or(ks.outputs.reactions, ks.reactions), ks.kinematics.ops,
           ops_or(ks.outputs.energy, ks.kinetic_energy),
           ops_or(ks.outputs.residuals, ks.constraint_residuals),
           ks.jacobian_symbolic ? std::to_string(ks.jacobian.ops)
                                : fmt::format("(forward-mode AD of rhs{}; symbolic would be {})",
                                              ks.jacobian_tape ? " on its tape" : "",
                                              ks.jacobian.ops > 0 ? std::to_string(ks.jacobian.ops) + " ops"
                                                                  : std::string("too large to form")))},
      {"SPECIALIZATION", specialization_lines(spec)},
      {"NAMESPACE", spec.name},
      {"DECLARATIONS", w.declarations(ks)},
      {"FUNCTIONS", w.functions(ks)},
  };
  return templates::render("model.hpp.in", v);
}

}  // namespace maggi

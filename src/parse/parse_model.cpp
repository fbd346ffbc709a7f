#include <yaml-cpp/yaml.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "kinematics/kinematics.hpp"
#include "parse/detail/expr_parser.hpp"
#include "parse/detail/parse_frames.hpp"
#include "parse/detail/yaml_message.hpp"
#include "parse/limits.hpp"
#include "parse/parse.hpp"
#include "parse/quaternion.hpp"

namespace maggi {
namespace {

using detail::ExprContext;
using detail::SymbolEntry;

const std::set<std::string> kTopKeys = {"name",   "description",        "coordinates",      "parameters",
                                        "inputs", "kinetic_energy",     "constraints",      "generalized_forces",
                                        "quasi_velocities", "dependent", "bodies", "potential_energy",
                                        "forces", "torques", "holonomic_constraints", "rolling", "formulation",
                                        "dissipation", "effects", "frames", "points", "joints", "wheels",
                                        "closures"};
const char* kTopKeysHint =
    "allowed keys: name, coordinates, parameters, inputs, kinetic_energy, bodies, potential_energy, dissipation, "
    "forces, torques, effects, constraints, holonomic_constraints, rolling, generalized_forces, quasi_velocities, "
    "dependent, formulation, frames, points, joints, wheels, closures";
const char* kEffectHint =
    "an effect has any of description, generalized_forces ({coordinate: Q}), forces, torques (as at the top "
    "level), potential_energy V(q,t) and dissipation D(q,q',t)";

// C++ keywords and the names emitted code or the expression language keeps for itself.
const std::set<std::string> kReserved = {
    "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break", "case", "catch",
    "char", "char8_t", "char16_t", "char32_t", "class", "compl", "concept", "const", "consteval", "constexpr",
    "constinit", "const_cast", "continue", "co_await", "co_return", "co_yield", "decltype", "default", "delete",
    "do", "double", "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float", "for",
    "friend", "goto", "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
    "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register", "reinterpret_cast",
    "requires", "return", "short", "signed", "sizeof", "static", "static_assert", "static_cast", "struct",
    "switch", "template", "this", "thread_local", "throw", "true", "try", "typedef", "typeid", "typename",
    "union", "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq",
    // standard C/C++ macros the emitted header sees through <cmath> and <cstddef>: they expand
    // inside it whatever the name is used for
    "M_E", "M_LOG2E", "M_LOG10E", "M_LN2", "M_LN10", "M_PI", "M_PI_2", "M_PI_4", "M_1_PI", "M_2_PI",
    "M_2_SQRTPI", "M_SQRT2", "M_SQRT1_2", "NAN", "INFINITY", "HUGE_VAL", "HUGE_VALF", "HUGE_VALL",
    "FP_NAN", "FP_INFINITE", "FP_ZERO", "FP_SUBNORMAL", "FP_NORMAL", "FP_ILOGB0", "FP_ILOGBNAN", "FP_FAST_FMA",
    "MATH_ERRNO", "MATH_ERREXCEPT", "math_errhandling", "EDOM", "ERANGE", "EILSEQ", "errno", "EOF", "NULL",
    "EXIT_SUCCESS", "EXIT_FAILURE", "RAND_MAX", "CHAR_BIT", "INT_MAX", "INT_MIN", "LONG_MAX", "DBL_MAX",
    "DBL_MIN", "DBL_EPSILON", "FLT_MAX", "FLT_MIN", "FLT_EPSILON", "LDBL_MAX", "LDBL_EPSILON", "assert",
    "offsetof", "stdin", "stdout", "stderr", "isfinite", "isinf", "isnan", "isnormal", "signbit", "fpclassify",
    "isgreater", "isless", "isunordered", "unix", "linux",
    // ours
    "t", "pi", "sin", "cos", "tan", "exp", "log", "sqrt", "pow", "std", "Eigen", "Scalar", "main", "NULL"};

// Functions and types the C library declares at global scope (glibc's <math.h>, <stdlib.h>,
// <stddef.h>, <stdint.h>): harmless as members and locals, which shadow them, but a model named so
// emits `namespace exit {`, which collides with them.
const std::set<std::string> kGlobalLibraryNames = {
    "exit", "abort", "atexit", "quick_exit", "signal", "raise", "malloc", "calloc", "realloc", "free", "printf",
    "puts", "memcpy", "memset", "strlen", "system", "getenv", "rand", "srand", "time", "clock", "size_t",
    "ptrdiff_t", "max_align_t", "int8_t", "int16_t", "int32_t", "int64_t", "uint8_t", "uint16_t", "uint32_t",
    "uint64_t", "intptr_t", "uintptr_t", "div_t", "ldiv_t", "float_t", "double_t", "abs", "labs", "llabs", "fabs",
    "div", "fmod", "remainder", "remquo", "fma", "fmax", "fmin", "fdim", "nan", "exp2", "expm1", "log10", "log2",
    "log1p", "cbrt", "hypot", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh",
    "erf", "erfc", "tgamma", "lgamma", "gamma", "ceil", "floor", "trunc", "round", "lround", "llround",
    "nearbyint", "rint", "lrint", "llrint", "frexp", "ldexp", "modf", "scalbn", "scalbln", "ilogb", "logb",
    "nextafter", "nexttoward", "copysign", "j0", "j1", "jn", "y0", "y1", "yn", "drem", "significand", "exp10",
    "pow10", "finite"};

class ModelParser {
 public:
  ModelParser(std::string path, const std::string& text, Diagnostics& d, const SceneRequest* request)
      : path_(std::move(path)), text_(text), d_(d), request_(request) {}

  std::optional<ModelSpec> run() {
    YAML::Node root;
    try {
      root = YAML::Load(text_);
    } catch (const YAML::ParserException& e) {
      auto [msg, hint] =
          detail::yaml_error(e, "YAML syntax error: ", "check indentation, colons and quoting near this point");
      d_.error(at(e.mark), msg, hint);
      return std::nullopt;
    }
    if (!root.IsMap()) {
      d_.error({path_, 1, 1}, "a model file must be a YAML mapping (key: value)", "start with `name: my_model`");
      return std::nullopt;
    }
    ModelSpec s;
    s.file = path_;
    s.description = leading_comment();
    s.t = GiNaC::symbol("t", "t");

    std::map<std::string, YAML::Node> keys;
    for (auto it = root.begin(); it != root.end(); ++it) {
      std::string k = it->first.Scalar();
      if (!kTopKeys.count(k)) {
        d_.error(loc(it->first), fmt::format("unknown key '{}'", k), kTopKeysHint);
        continue;
      }
      if (keys.count(k)) {
        d_.error(loc(it->first), fmt::format("duplicate key '{}'", k), "give each key once");
        continue;
      }
      keys[k] = it->second;
      key_locs_[k] = loc(it->first);
    }
    auto need = [&](const char* k, const char* hint) -> std::optional<YAML::Node> {
      if (!keys.count(k)) {
        d_.error({path_, 1, 1}, fmt::format("missing required key '{}'", k), hint);
        return std::nullopt;
      }
      return keys[k];
    };

    // name
    if (auto n = need("name", "add `name: my_model` (a C++ identifier; it names the emitted namespace)")) {
      if (scalar(*n, "name")) {
        s.name = n->Scalar();
        s.name_loc = loc(*n);
        if (check_identifier(s.name, s.name_loc, "model name")) {
          if (auto why = namespace_name_problem(s.name); !why.empty())
            d_.error(s.name_loc, fmt::format("model name '{}' {}", s.name, why),
                     fmt::format("the model name becomes the emitted namespace; rename it, e.g. {}_model", s.name));
        }
      }
    }
    if (keys.count("description") && keys["description"].IsScalar()) s.description = keys["description"].Scalar();

    // Symbols in one fixed order: t, coordinates (q, q', q''), parameters, inputs, quasi-velocities.
    ctx_.symbols["t"] = {SymbolEntry::Kind::time, s.t, {}};
    ctx_.symbols["pi"] = {SymbolEntry::Kind::constant, GiNaC::Pi, {}};
    if (auto c = need("coordinates", "list the generalized coordinates, e.g. `coordinates: [x, y, phi]`")) {
      if (sequence(*c, "coordinates")) {
        for (const auto& item : *c) {
          if (!scalar(item, "a coordinate")) continue;
          Coordinate q;
          q.name = item.Scalar();
          q.loc = loc(item);
          if (!declare(q.name, q.loc, "coordinate")) continue;
          q.q = GiNaC::symbol(q.name);
          q.qd = GiNaC::symbol(q.name + "_dot");
          q.qdd = GiNaC::symbol(q.name + "_ddot");
          declare(q.name + "_dot", q.loc, fmt::format("velocity of '{}'", q.name));
          ctx_.symbols[q.name] = {SymbolEntry::Kind::coordinate, q.q, q.qd};
          s.coordinates.push_back(q);
        }
        if (s.coordinates.empty()) d_.error(loc(*c), "a model needs at least one coordinate");
      }
    }
    if (keys.count("parameters")) {
      const auto& p = keys["parameters"];
      if (p.IsMap()) {
        for (auto it = p.begin(); it != p.end(); ++it) {
          Parameter par;
          par.name = it->first.Scalar();
          par.loc = loc(it->first);
          if (!declare(par.name, par.loc, "parameter")) continue;
          declared_parameters_.push_back(par.name);
          // a number or a constant expression (pi/10), kept exact for the long double instantiation
          const auto value = it->second.IsScalar() ? detail::parse_constant(it->second.Scalar())
                                                   : std::variant<GiNaC::ex, detail::ExprError>(detail::ExprError{});
          if (const auto* e = std::get_if<GiNaC::ex>(&value)) {
            par.default_exact = *e;
            par.default_value = GiNaC::ex_to<GiNaC::numeric>(e->evalf()).to_double();
            par.default_text = it->second.Scalar();
          } else {
            d_.error(loc(it->second), fmt::format("the default value of parameter '{}' is not a constant", par.name),
                     "write `name: value`, a number or a constant expression, e.g. `m: 1.5` or `lam: pi/10`");
            continue;
          }
          if (!finite_default(par.default_value, loc(it->second), par.name)) continue;
          if (const SceneRequest::Fixed* f = fixed(par.name)) {
            // folded: the scene's number stands for the parameter in every expression
            ctx_.symbols[par.name] = {SymbolEntry::Kind::constant, fixed_value(*f), {}};
            s.specialization.folded.push_back({par.name, f->text});
            continue;
          }
          par.sym = GiNaC::symbol(par.name);
          ctx_.symbols[par.name] = {SymbolEntry::Kind::parameter, par.sym, {}};
          s.parameters.push_back(par);
        }
      } else if (!p.IsNull()) {
        d_.error(loc(p), "parameters must be a mapping of name: default value", "e.g. `parameters: {m: 1, I: 0.4}`");
      }
    }
    if (keys.count("inputs")) {
      const auto& in = keys["inputs"];
      if (sequence(in, "inputs")) {
        for (const auto& item : in) {
          if (!scalar(item, "an input")) continue;
          Input u;
          u.name = item.Scalar();
          u.loc = loc(item);
          if (!declare(u.name, u.loc, "input")) continue;
          u.sym = GiNaC::symbol(u.name);
          ctx_.symbols[u.name] = {SymbolEntry::Kind::input, u.sym, {}};
          s.inputs.push_back(u);
        }
      }
    }
    // Completion names are declared before expressions are read so that using one inside an
    // expression is reported as what it is.
    if (keys.count("formulation")) {
      const auto& f = keys["formulation"];
      s.formulation_loc = loc(f);
      if (!f.IsScalar() || (f.Scalar() != "maggi" && f.Scalar() != "null_space"))
        d_.error(loc(f), "formulation must be maggi or null_space",
                 "maggi: Maggi's equations (35b) in the completion's speeds; null_space: state (q, q'), "
                 "projected on a numeric null-space basis of a (no singular set)");
      else if (f.Scalar() == "null_space")
        s.formulation = Formulation::null_space;
    }
    bool have_qv = keys.count("quasi_velocities"), have_dep = keys.count("dependent");
    if (have_qv && have_dep) {
      d_.error(key_locs_["dependent"], "give either quasi_velocities or dependent, not both",
               "quasi_velocities complete a (Eq. 19); dependent names the velocities to solve for (Eq. 36)");
    }
    if (d_.has_errors()) return std::nullopt;

    s.kinetic_energy = ExprField{0, "", {}};
    if (keys.count("kinetic_energy")) s.kinetic_energy = expression(keys["kinetic_energy"], "kinetic_energy");
    if (keys.count("bodies")) bodies(keys["bodies"], s);
    if (!keys.count("kinetic_energy") && !keys.count("bodies"))
      d_.error({path_, 1, 1}, "the model gives neither kinetic_energy nor bodies",
               "add `bodies:` (particles, planar or rigid bodies) or `kinetic_energy:` T(q, q', t)");
    s.potential_energy = ExprField{0, "", {}};
    if (keys.count("potential_energy"))
      s.potential_energy = expression(keys["potential_energy"], "potential_energy", kNoVelocity);
    s.dissipation = ExprField{0, "", {}};
    if (keys.count("dissipation")) s.dissipation = expression(keys["dissipation"], "dissipation");
    if (keys.count("forces")) forces(keys["forces"], s, s.forces);
    if (keys.count("torques")) torques(keys["torques"], s, s.torques);
    if (keys.count("holonomic_constraints")) holonomic(keys["holonomic_constraints"], s);
    {
      // the vocabulary of src/kinematics: read here, resolved below (before the scene specializes)
      detail::YamlReader r{
          d_,
          [this](const YAML::Node& n) { return loc(n); },
          [this](const YAML::Node& n, const char* what) { return expression(n, what, kNoVelocity); },
          [this](const YAML::Node& n, const char* what) { return vector(n, what); },
          [this](const std::string& n, const SourceLoc& l, const std::string& w) { return check_identifier(n, l, w); },
          [this](const std::string& n, const SourceLoc& l, const std::string& w) { return declare(n, l, w); },
          [this](const YAML::Node& n, const GiNaC::symbol& x, const GiNaC::symbol& y) {
            const auto saved = ctx_.symbols;
            ctx_.symbols["x"] = {SymbolEntry::Kind::constant, x, {}};
            ctx_.symbols["y"] = {SymbolEntry::Kind::constant, y, {}};
            ExprField f = expression(n, "ground height", kNoVelocity);
            ctx_.symbols = saved;
            return f;
          }};
      if (keys.count("frames")) detail::read_frames(keys["frames"], r, s);
      if (keys.count("points")) detail::read_points(keys["points"], r, s);
      if (keys.count("joints")) detail::read_joints(keys["joints"], r, s);
      if (keys.count("wheels")) detail::read_wheels(keys["wheels"], r, s);
      if (keys.count("closures")) detail::read_closures(keys["closures"], r, s);
    }
    if (keys.count("rolling")) rolling(keys["rolling"], s);
    if (keys.count("constraints")) {
      const auto& cs = keys["constraints"];
      if (sequence(cs, "constraints")) {
        for (const auto& item : cs) {
          Constraint c;
          if (item.IsMap()) {
            for (auto it = item.begin(); it != item.end(); ++it) {
              std::string k = it->first.Scalar();
              if (k == "name") {
                c.name = it->second.Scalar();
                if (declare(c.name, loc(it->second), "constraint")) check_identifier(c.name, loc(it->second), "name");
              } else if (k == "expression") {
                c.expr = expression(it->second, "constraint");
              } else {
                d_.error(loc(it->first), fmt::format("unknown key '{}' in a constraint", k),
                         "a constraint has `name` (optional) and `expression`");
              }
            }
            if (c.expr.text.empty() && c.expr.loc.line == 0) {
              d_.error(loc(item), "constraint without an expression", "add `expression: ...` (linear in the velocities)");
              continue;
            }
          } else if (scalar(item, "a constraint")) {
            c.expr = expression(item, "constraint");
          } else {
            continue;
          }
          s.constraints.push_back(c);
        }
      }
    }
    s.generalized_forces.assign(s.coordinates.size(), ExprField{0, "0", {}});
    if (keys.count("generalized_forces")) generalized_forces(keys["generalized_forces"], s, s.generalized_forces);
    if (keys.count("effects")) effects(keys["effects"], s);
    const bool have_quaternion = complete_quaternions(s);
    if (have_quaternion && have_dep)
      d_.error(key_locs_["dependent"], "a model with a quaternion body cannot use `dependent:`",
               "a quaternion's speeds are its body's angular velocity, quasi-velocities formed automatically; "
               "give the other coordinates' speeds under `quasi_velocities:` instead");
    // null_space with only the quaternions' speeds, and other coordinates left: no completion needed
    const bool quaternion_complete = have_quaternion && (have_qv || s.formulation != Formulation::null_space ||
                                                         static_cast<int>(s.quasi_velocities.size()) == s.n() - s.m());
    if (have_qv || quaternion_complete) {
      const auto& qv = keys["quasi_velocities"];
      s.completion = Completion::quasi_velocities;
      s.completion_loc = have_qv ? key_locs_["quasi_velocities"] : s.bodies[first_quaternion_body_].quaternion->loc;
      if (!have_qv) {
        // the quaternions' speeds complete a alone
      } else if (qv.IsMap()) {
        for (auto it = qv.begin(); it != qv.end(); ++it) {
          QuasiVelocity w;
          w.name = it->first.Scalar();
          SourceLoc l = loc(it->first);
          if (!declare(w.name, l, "quasi-velocity")) continue;
          w.expr = expression(it->second, "quasi-velocity");
          w.sym = GiNaC::symbol(w.name);
          s.quasi_velocities.push_back(w);
        }
      } else {
        d_.error(loc(qv), "quasi_velocities must be a mapping name: expression", "e.g. `{v: \"cos(phi)*x' + sin(phi)*y'\", w: \"phi'\"}`");
      }
    } else if (have_dep && !have_quaternion) {
      const auto& dep = keys["dependent"];
      s.completion = Completion::dependent;
      s.completion_loc = key_locs_["dependent"];
      if (sequence(dep, "dependent")) {
        std::set<int> seen;
        for (const auto& item : dep) {
          if (!scalar(item, "a dependent coordinate")) continue;
          int idx = coordinate_index(s, item.Scalar());
          if (idx < 0) {
            d_.error(loc(item), fmt::format("'{}' is not a coordinate", item.Scalar()),
                     "dependent lists the coordinates whose velocities are solved for (Eq. 36)");
            continue;
          }
          if (!seen.insert(idx).second) {
            d_.error(loc(item), fmt::format("'{}' is listed twice", item.Scalar()));
            continue;
          }
          s.dependent.push_back(idx);
          s.dependent_locs.push_back(loc(item));
        }
      }
    } else if (have_dep) {
      // reported above
    } else if ((s.m() > 0 || !s.wheels.empty() || !s.closures.empty()) && s.formulation != Formulation::null_space) {
      d_.error({path_, 1, 1}, "the model has constraints but neither quasi_velocities nor dependent",
               "add `quasi_velocities:` with n - m completing rows (Eq. 19) or `dependent: [...]` (Eq. 36), "
               "or `formulation: null_space`, which needs no completion");
    } else if (s.formulation != Formulation::null_space) {
      // no constraints: the speeds are the q' themselves, the Hadamard form with nothing dependent
      // (Eq. 36 with m = 0), so a is the identity
      s.completion = Completion::dependent;
      s.completion_loc = {path_, 1, 1};
    } else {
      s.completion = Completion::none;
    }
    if (d_.has_errors()) return std::nullopt;
    // frames, points, joints, wheels and closures into bodies' kinematics, rows and forces
    if (!kinematics::resolve(s, d_)) return std::nullopt;
    specialize(s);
    if (d_.has_errors()) return std::nullopt;
    return s;
  }

 private:
  SourceLoc at(const YAML::Mark& m) const { return {path_, m.line + 1, m.column + 1}; }
  SourceLoc loc(const YAML::Node& n) const { return at(n.Mark()); }

  std::string leading_comment() const {
    std::istringstream in(text_);
    std::string line, out;
    while (std::getline(in, line)) {
      if (line.rfind("#", 0) != 0) break;
      std::string body = line.substr(1);
      if (!body.empty() && body[0] == ' ') body.erase(0, 1);
      out += (out.empty() ? "" : "\n") + body;
    }
    return out;
  }

  bool scalar(const YAML::Node& n, const char* what) {
    if (n.IsScalar()) return true;
    d_.error(loc(n), fmt::format("{} must be a single value", what), "");
    return false;
  }
  bool sequence(const YAML::Node& n, const char* what) {
    if (n.IsSequence()) return true;
    if (n.IsNull()) return false;
    d_.error(loc(n), fmt::format("{} must be a list", what), fmt::format("e.g. `{}: [a, b]`", what));
    return false;
  }

  bool check_identifier(const std::string& name, const SourceLoc& l, const std::string& what) {
    // [A-Za-z][A-Za-z0-9_]*, checked by hand: compiling a std::regex was a sixth of parsing a model.
    auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
    auto digit = [](char c) { return c >= '0' && c <= '9'; };
    bool ident = !name.empty() && letter(name.front());
    for (char c : name) ident = ident && (letter(c) || digit(c) || c == '_');
    if (!ident || name.back() == '_') {
      d_.error(l, fmt::format("{} '{}' is not a valid name", what, name),
               "names are C++ identifiers: a letter, then letters, digits or '_', not ending in '_' "
               "(emitted code keeps trailing '_' for itself)");
      return false;
    }
    if (kReserved.count(name)) {
      d_.error(l, fmt::format("{} '{}' is a reserved word", what, name),
               "t is time, pi the constant; C++ keywords, the expression language's functions and standard "
               "C/C++ macros (M_PI, NAN, INFINITY) would break the emitted header; rename it, e.g. " +
                   name + "_1");
      return false;
    }
    return true;
  }

  // .nan, .inf and values beyond the literal range would be emitted as text no compiler takes.
  bool finite_default(double v, const SourceLoc& l, const std::string& name) {
    const double lim = std::pow(10.0, limits::kMaxDecimalExponent);
    if (std::isfinite(v) && std::abs(v) <= lim && (v == 0 || std::abs(v) >= 1 / lim)) return true;
    d_.error(l, fmt::format("the default value of parameter '{}' is not a finite number in 1e-{} .. 1e{}", name,
                            limits::kMaxDecimalExponent, limits::kMaxDecimalExponent),
             "write a finite decimal number, e.g. `m: 1.5`");
    return false;
  }

  bool declare(const std::string& name, const SourceLoc& l, const std::string& what) {
    if (!check_identifier(name, l, what)) return false;
    auto [it, fresh] = declared_.emplace(name, l);
    if (!fresh) {
      d_.error(l, fmt::format("duplicate name '{}' ({})", name, what),
               fmt::format("'{}' is already declared at line {}, column {}; every name must be unique",
                           name, it->second.line, it->second.col));
      return false;
    }
    return true;
  }

  static int coordinate_index(const ModelSpec& s, const std::string& name) {
    for (size_t i = 0; i < s.coordinates.size(); ++i)
      if (s.coordinates[i].name == name) return static_cast<int>(i);
    return -1;
  }

  // `no_velocity_reason` set: the quantity is configuration-level (positions, angles, V, f(q,t)).
  ExprField expression(const YAML::Node& n, const char* what, const char* no_velocity_reason = nullptr) {
    ExprField f;
    f.loc = loc(n);
    if (!n.IsScalar()) {
      d_.error(f.loc, fmt::format("the {} must be an expression (a string)", what));
      f.value = 0;
      return f;
    }
    f.text = n.Scalar();
    ctx_.allow_velocities = no_velocity_reason == nullptr;
    ctx_.velocities_forbidden_reason = no_velocity_reason ? no_velocity_reason : "";
    auto r = detail::parse_expression(f.text, ctx_);
    ctx_.allow_velocities = true;
    if (auto* e = std::get_if<detail::ExprError>(&r)) {
      // Quoted scalars start one column before their text.
      int shift = n.Tag() == "!" ? 1 : 0;
      SourceLoc l = f.loc;
      l.col += shift + e->offset;
      d_.error(l, fmt::format("in {}: {}", what, e->message), e->hint);
      f.value = 0;
    } else {
      f.value = std::get<GiNaC::ex>(r);
      // which effect (or the always-on model, -1) uses which parameters and inputs; the
      // expression's symbols are gathered once (a has() per parameter made parsing cubic in N
      // for the n-trailer: O(parameters x size of T))
      std::set<GiNaC::ex, GiNaC::ex_is_less> present;
      for (auto it = f.value.preorder_begin(); it != f.value.preorder_end(); ++it)
        if (GiNaC::is_a<GiNaC::symbol>(*it)) present.insert(*it);
      for (const auto& [name, entry] : ctx_.symbols)
        if ((entry.kind == SymbolEntry::Kind::parameter || entry.kind == SymbolEntry::Kind::input) &&
            (GiNaC::is_a<GiNaC::symbol>(entry.value) ? present.count(entry.value) > 0 : f.value.has(entry.value)))
          used_by_[current_effect_].insert(name);
    }
    return f;
  }


  static constexpr const char* kNoVelocity =
      "this is a configuration-level quantity, a function of the coordinates and t only: "
      "velocities are formed from it by differentiation";

  // `[ex, ex, ex]` or `[ex, ex]` (z = 0).
  VectorField vector(const YAML::Node& n, const char* what, const char* no_velocity_reason = kNoVelocity) {
    VectorField v;
    v.loc = loc(n);
    if (!n.IsSequence() || (n.size() != 2 && n.size() != 3)) {
      d_.error(v.loc, fmt::format("the {} must be a vector of 2 or 3 expressions", what),
               "write `[ex, ex, ex]` (space axes) or `[ex, ex]` for a vector in the x-y plane");
      return v;
    }
    for (size_t i = 0; i < n.size(); ++i) {
      ExprField f = expression(n[i], what, no_velocity_reason);
      v.value[i] = f.value;
      v.text.push_back(f.text);
    }
    return v;
  }

  // `frame: space` (default), `frame: body` or `frame: NAME` (a frame of `frames:`, resolved later).
  void frame(const YAML::Node& n, bool& body, std::string& name, SourceLoc& name_loc) {
    body = n.IsScalar() && n.Scalar() == "body";
    if (n.IsScalar() && (body || n.Scalar() == "space")) return;
    if (n.IsScalar() && !n.Scalar().empty()) {
      name = n.Scalar();
      name_loc = loc(n);
      return;
    }
    d_.error(loc(n), "frame must be `space`, `body` or the name of a frame",
             "vector components are in the space axes unless `frame: body` or `frame: F` (a frame of `frames:`)");
  }

  int body_index(const ModelSpec& s, const YAML::Node& n) {
    if (!scalar(n, "a body")) return -1;
    for (size_t i = 0; i < s.bodies.size(); ++i)
      if (s.bodies[i].name == n.Scalar()) return static_cast<int>(i);
    std::string names;
    for (const auto& b : s.bodies) names += (names.empty() ? "" : ", ") + b.name;
    d_.error(loc(n), fmt::format("'{}' is not a body", n.Scalar()),
             names.empty() ? std::string("declare it under `bodies:`") : "declared bodies: " + names);
    return -1;
  }

  // Keys of a mapping item, each once and from `allowed`; returns false after reporting.
  bool item_keys(const YAML::Node& item, const std::set<std::string>& allowed, const char* what, const char* hint,
                 std::map<std::string, YAML::Node>& out) {
    if (!item.IsMap()) {
      d_.error(loc(item), fmt::format("{} must be a mapping", what), hint);
      return false;
    }
    bool ok = true;
    for (auto it = item.begin(); it != item.end(); ++it) {
      std::string k = it->first.Scalar();
      if (!allowed.count(k)) {
        d_.error(loc(it->first), fmt::format("unknown key '{}' in {}", k, what), hint);
        ok = false;
      } else if (out.count(k)) {
        d_.error(loc(it->first), fmt::format("duplicate key '{}' in {}", k, what), "give each key once");
        ok = false;
      } else {
        out[k] = it->second;
        item_locs_[k] = loc(it->first);
      }
    }
    return ok;
  }

  void bodies(const YAML::Node& list, ModelSpec& s) {
    if (!sequence(list, "bodies")) return;
    const char* hint =
        "a body has name, type (particle, planar or rigid), mass, position; planar: inertia (central, about z) "
        "and heading; rigid: inertia ([A, B, C] principal or a 3 x 3 list) and orientation";
    for (const auto& item : list) {
      std::map<std::string, YAML::Node> k;
      if (!item_keys(item,
                     {"name", "type", "mass", "position", "inertia", "heading", "orientation", "frame", "point",
                      "mass_centre", "inertia_frame"},
                     "a body", hint, k))
        continue;
      Body b;
      b.loc = loc(item);
      if (k.count("mass_centre")) {
        if (k.count("point")) {
          d_.error(item_locs_["mass_centre"], "give either `point` or `mass_centre` (the same), not both", hint);
          continue;
        }
        k["point"] = k["mass_centre"];
        item_locs_["point"] = item_locs_["mass_centre"];
      }
      const int placed = static_cast<int>(k.count("position")) + static_cast<int>(k.count("point"));
      if (!k.count("name") || !k.count("type") || !k.count("mass") || placed != 1) {
        d_.error(b.loc,
                 placed == 2 ? "a body takes either `position` or `point` (its mass centre), not both"
                             : "a body needs name, type, mass and position (or `point`, a named point)",
                 hint);
        continue;
      }
      b.name = k["name"].Scalar();
      if (!declare(b.name, loc(k["name"]), "body")) continue;
      std::string type = k["type"].Scalar();
      if (type == "particle") b.kind = BodyKind::particle;
      else if (type == "planar") b.kind = BodyKind::planar;
      else if (type == "rigid") b.kind = BodyKind::rigid;
      else {
        d_.error(loc(k["type"]), fmt::format("unknown body type '{}'", type), "type is particle, planar or rigid");
        continue;
      }
      b.mass = expression(k["mass"], "mass", kNoVelocity);
      if (k.count("position")) b.position = vector(k["position"], "position");
      auto named = [&](const char* key, std::string& name, SourceLoc& l) {
        if (!k.count(key)) return;
        l = loc(k[key]);
        if (scalar(k[key], key)) name = k[key].Scalar();
      };
      named("point", b.point_name, b.point_loc);
      named("frame", b.frame_name, b.frame_loc);
      named("inertia_frame", b.inertia_frame_name, b.inertia_frame_loc);
      auto forbid = [&](const char* key, const char* only) {
        if (k.count(key))
          d_.error(item_locs_[key], fmt::format("'{}' is only for {} bodies", key, only), hint);
      };
      auto require = [&](const char* key) {
        if (k.count(key)) return true;
        d_.error(b.loc, fmt::format("a {} body needs '{}'", type, key), hint);
        return false;
      };
      if (b.kind != BodyKind::rigid) {
        forbid("frame", "rigid");
        forbid("inertia_frame", "rigid");
      }
      if (b.kind == BodyKind::particle) {
        forbid("inertia", "planar and rigid");
        forbid("heading", "planar");
        forbid("orientation", "rigid");
      } else if (b.kind == BodyKind::planar) {
        forbid("orientation", "rigid");
        if (require("inertia")) b.planar_inertia = expression(k["inertia"], "inertia", kNoVelocity);
        if (require("heading")) b.heading = expression(k["heading"], "heading", kNoVelocity);
      } else {
        forbid("heading", "planar");
        if (require("inertia")) rigid_inertia(k["inertia"], b);
        if (k.count("orientation") && k.count("frame"))
          d_.error(item_locs_["frame"], "a body takes either `orientation` or `frame`, not both", hint);
        else if (!k.count("frame") && require("orientation"))
          orientation(k["orientation"], b, s);
      }
      s.bodies.push_back(b);
    }
  }

  void rigid_inertia(const YAML::Node& n, Body& b) {
    b.inertia_loc = loc(n);
    const char* hint = "give the central inertia in body axes: `[A, B, C]` (principal) or `[[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], "
                       "[Ixz, Iyz, Izz]]` (symmetric)";
    if (!n.IsSequence() || n.size() != 3) {
      d_.error(loc(n), "the inertia of a rigid body must be a list of 3 principal moments or a 3 x 3 list", hint);
      return;
    }
    bool full = n[0].IsSequence();
    for (int i = 0; i < 3; ++i) {
      if (!full) {
        b.inertia[i][i] = expression(n[i], "inertia", kNoVelocity).value;
        continue;
      }
      if (!n[i].IsSequence() || n[i].size() != 3) {
        d_.error(loc(n[i]), "each row of a 3 x 3 inertia must be a list of 3 expressions", hint);
        return;
      }
      for (int j = 0; j < 3; ++j) b.inertia[i][j] = expression(n[i][j], "inertia", kNoVelocity).value;
    }
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        if (!(b.inertia[i][j] - b.inertia[j][i]).expand().is_zero()) {
          d_.error(loc(n[i][j]), fmt::format("the inertia tensor is not symmetric: entry ({}, {}) differs from ({}, {})",
                                             i + 1, j + 1, j + 1, i + 1),
                   hint);
          return;
        }
  }

  void orientation(const YAML::Node& n, Body& b, const ModelSpec& s) {
    const char* hint = "orientation is a list of elementary rotations applied in order, e.g. "
                       "`[{body_z: psi}, {body_x: theta}, {body_y: phi}]`; body_x/y/z turn about the body's current "
                       "axes, space_x/y/z about the fixed axes; or `{quaternion: [e0, e1, e2, e3]}`";
    if (n.IsMap()) return quaternion(n, b, s);
    if (!n.IsSequence() || n.size() == 0) {
      d_.error(loc(n), "orientation must be a list of elementary rotations", hint);
      return;
    }
    for (const auto& r : n) {
      if (!r.IsMap() || r.size() != 1) {
        d_.error(loc(r), "each rotation is a single `axis: angle` pair", hint);
        continue;
      }
      auto it = r.begin();
      std::string key = it->first.Scalar();
      static const std::regex axis_re("(body|space)_([xyz])");
      std::smatch mt;
      if (!std::regex_match(key, mt, axis_re)) {
        d_.error(loc(it->first), fmt::format("unknown rotation axis '{}'", key), hint);
        continue;
      }
      ElementaryRotation e;
      e.body_axis = mt[1] == "body";
      e.axis = mt[2].str()[0] - 'x';
      e.angle = expression(it->second, "rotation angle", kNoVelocity);
      b.orientation.push_back(e);
    }
  }

  // `orientation: {quaternion: [e0, e1, e2, e3], speeds: [w1, w2, w3]}` (parse/quaternion.hpp): the
  // coordinates are checked here, the rows they bring are formed by complete_quaternions.
  void quaternion(const YAML::Node& n, Body& b, const ModelSpec& s) {
    const char* hint = "a quaternion orientation is `{quaternion: [e0, e1, e2, e3]}` naming four coordinates (e0 the "
                       "scalar part), with optional `speeds: [w1, w2, w3]` naming the body-axis angular velocity";
    std::map<std::string, YAML::Node> k;
    if (!item_keys(n, {"quaternion", "speeds"}, "a quaternion orientation", hint, k)) return;
    if (!k.count("quaternion")) {
      d_.error(loc(n), "an orientation mapping needs `quaternion:`", hint);
      return;
    }
    QuaternionOrientation qo;
    qo.loc = item_locs_["quaternion"];
    const YAML::Node& list = k["quaternion"];
    if (!list.IsSequence() || list.size() != 4) {
      d_.error(loc(list),
               fmt::format("a quaternion names four coordinates, not {}",
                           list.IsSequence() ? std::to_string(list.size()) : std::string("a single value")),
               hint);
      return;
    }
    bool ok = true;
    for (int j = 0; j < 4; ++j) {
      const YAML::Node& c = list[j];
      if (!scalar(c, "a quaternion component")) {
        ok = false;
        continue;
      }
      const int idx = coordinate_index(s, c.Scalar());
      if (idx < 0) {
        d_.error(loc(c), fmt::format("'{}' is not a coordinate", c.Scalar()),
                 "the quaternion's components are generalized coordinates: declare them under `coordinates:`");
        ok = false;
        continue;
      }
      auto [it, fresh] = quaternion_owner_.emplace(idx, b.name);
      if (!fresh) {
        d_.error(loc(c),
                 fmt::format("coordinate '{}' is already a component of {}", c.Scalar(),
                             it->second == b.name ? "this quaternion" : "the quaternion of body '" + it->second + "'"),
                 "each quaternion needs four coordinates of its own");
        ok = false;
        continue;
      }
      qo.coordinate[j] = idx;
    }
    if (k.count("speeds")) {
      const YAML::Node& sp = k["speeds"];
      if (!sp.IsSequence() || sp.size() != 3) {
        d_.error(loc(sp), "speeds must name the three body-axis angular-velocity components", hint);
        ok = false;
      } else {
        for (int j = 0; j < 3; ++j)
          if (scalar(sp[j], "a speed")) qo.speeds[j] = sp[j].Scalar(), qo.speed_locs[j] = loc(sp[j]);
      }
    } else {
      for (int j = 0; j < 3; ++j) qo.speeds[j] = fmt::format("{}_w{}", b.name, j + 1), qo.speed_locs[j] = qo.loc;
    }
    for (int j = 0; j < 3; ++j)
      if (!qo.speeds[j].empty()) ok = declare(qo.speeds[j], qo.speed_locs[j], "quasi-velocity") && ok;
    if (ok) b.quaternion = qo;
  }

  // Each quaternion body's unit-norm row (a holonomic constraint, BODY_norm) and its three speeds
  // omega_b = 2 G(e) e' (quasi-velocities, ahead of the model's own): the natural Maggi completion,
  // whose block of a is 2 [e^T; G], orthogonal up to the factor 2 on |e| = 1 (parse/quaternion.hpp).
  // True when the model has a quaternion body.
  bool complete_quaternions(ModelSpec& s) {
    bool any = false;
    for (size_t bi = 0; bi < s.bodies.size(); ++bi) {
      Body& b = s.bodies[bi];
      if (!b.quaternion) continue;
      if (!any) first_quaternion_body_ = static_cast<int>(bi);
      any = true;
      QuaternionOrientation& qo = *b.quaternion;
      quaternion::Row4 e, ed;
      std::array<std::string, 4> name;
      for (int j = 0; j < 4; ++j) {
        const Coordinate& c = s.coordinates[qo.coordinate[j]];
        e[j] = c.q, ed[j] = c.qd, name[j] = c.name;
      }
      const GiNaC::ex norm = pow(e[0], 2) + pow(e[1], 2) + pow(e[2], 2) + pow(e[3], 2) - 1;
      // a unit-norm row the model writes itself would be this one twice (dependent rows)
      for (const auto& h : s.holonomic_constraints) {
        const GiNaC::ex ratio = GiNaC::normal(h.expr.value / norm);
        bool constant = !ratio.is_zero();
        for (const auto& c : s.coordinates) constant = constant && !ratio.has(c.q);
        if (constant && !ratio.has(s.t))
          d_.error(h.expr.loc, fmt::format("body '{}' has a quaternion, whose unit-norm row is formed automatically", b.name),
                   fmt::format("remove this constraint: {}_norm, e.e - 1 = 0, is already a holonomic row of the model",
                               b.name));
      }
      HolonomicConstraint h;
      h.name = b.name + "_norm";
      if (!declare(h.name, qo.loc, "constraint")) continue;
      h.expr.value = norm;
      h.expr.text = fmt::format("{0}^2 + {1}^2 + {2}^2 + {3}^2 - 1", name[0], name[1], name[2], name[3]);
      h.expr.loc = qo.loc;
      qo.norm_row = static_cast<int>(s.holonomic_constraints.size());
      s.holonomic_constraints.push_back(h);
      const quaternion::Mat34 G = quaternion::G(e);
      const auto w = quaternion::rate(G, ed);
      qo.first_speed = static_cast<int>(s.quasi_velocities.size());
      for (int i = 0; i < 3; ++i) {
        QuasiVelocity qv;
        qv.name = qo.speeds[i];
        qv.expr.value = w[i];
        std::string text;
        for (int j = 0; j < 4; ++j) {
          const bool minus = GiNaC::is_a<GiNaC::mul>(G[i][j]);  // -e_k
          const std::string ek = minus ? GiNaC::ex_to<GiNaC::symbol>(G[i][j].op(0)).get_name()
                                       : GiNaC::ex_to<GiNaC::symbol>(G[i][j]).get_name();
          text += fmt::format("{}{}*{}'", minus ? (j ? " - " : "-") : (j ? " + " : ""), ek, name[j]);
        }
        qv.expr.text = "2*(" + text + ")";
        qv.expr.loc = qo.speed_locs[i];
        qv.sym = GiNaC::symbol(qv.name);
        s.quasi_velocities.push_back(qv);
      }
    }
    return any;
  }

  void forces(const YAML::Node& list, const ModelSpec& s, std::vector<PointForce>& out) {
    if (!sequence(list, "forces")) return;
    const char* hint = "a force has `force: [Fx, Fy, Fz]` and where it acts: `body` (at its mass centre, or at `offset` "
                       "in body axes, or at `point` in space axes), or `point` alone; `frame: body` for body-axis "
                       "components";
    for (const auto& item : list) {
      std::map<std::string, YAML::Node> k;
      if (!item_keys(item, {"body", "point", "offset", "force", "frame"}, "a force", hint, k)) continue;
      PointForce f;
      f.loc = loc(item);
      if (!k.count("force")) {
        d_.error(f.loc, "a force without `force:`", hint);
        continue;
      }
      if (k.count("body")) f.body = body_index(s, k["body"]);
      if (k.count("point") && k.count("offset")) {
        d_.error(item_locs_["offset"], "give either `point` or `offset`, not both", hint);
        continue;
      }
      if (!k.count("body") && !k.count("point")) {
        d_.error(f.loc, "a force needs a `body` or a `point`", hint);
        continue;
      }
      if (k.count("body") && f.body < 0) continue;
      if (k.count("point")) {
        f.has_point = true;
        if (k["point"].IsScalar()) {  // a named point
          f.point_name = k["point"].Scalar();
          f.point_name_loc = loc(k["point"]);
        } else {
          f.point = vector(k["point"], "point");
        }
      }
      if (k.count("offset")) f.offset = vector(k["offset"], "offset");
      f.force = vector(k["force"], "force", nullptr);  // forces may depend on velocities (damping)
      if (k.count("frame")) frame(k["frame"], f.body_frame, f.frame_name, f.frame_name_loc);
      bool oriented = f.body >= 0 && s.bodies[f.body].kind != BodyKind::particle;
      if ((f.body_frame || k.count("offset")) && !oriented) {
        d_.error(item_locs_[k.count("offset") ? "offset" : "frame"],
                 "body axes need a planar or rigid body (a particle or a bare point has none)", hint);
        continue;
      }
      out.push_back(f);
    }
  }

  void torques(const YAML::Node& list, const ModelSpec& s, std::vector<BodyTorque>& out) {
    if (!sequence(list, "torques")) return;
    const char* hint = "a torque has `body` and `torque: [Mx, My, Mz]` (`frame: body` for body axes); on a planar body "
                       "`torque: M` is about the plane normal z";
    for (const auto& item : list) {
      std::map<std::string, YAML::Node> k;
      if (!item_keys(item, {"body", "torque", "frame"}, "a torque", hint, k)) continue;
      BodyTorque m;
      m.loc = loc(item);
      if (!k.count("body") || !k.count("torque")) {
        d_.error(m.loc, "a torque needs `body` and `torque`", hint);
        continue;
      }
      m.body = body_index(s, k["body"]);
      if (m.body < 0) continue;
      const Body& b = s.bodies[m.body];
      if (b.kind == BodyKind::particle) {
        d_.error(loc(k["body"]), fmt::format("'{}' is a particle: a torque needs a planar or rigid body", b.name), hint);
        continue;
      }
      if (k["torque"].IsScalar()) {
        if (b.kind != BodyKind::planar) {
          d_.error(loc(k["torque"]), "a scalar torque is only for planar bodies", hint);
          continue;
        }
        ExprField e = expression(k["torque"], "torque");
        m.torque.value = {0, 0, e.value};
        m.torque.text = {"0", "0", e.text};
        m.torque.loc = e.loc;
      } else {
        m.torque = vector(k["torque"], "torque", nullptr);
      }
      if (k.count("frame")) frame(k["frame"], m.body_frame, m.frame_name, m.frame_name_loc);
      out.push_back(m);
    }
  }

  void holonomic(const YAML::Node& list, ModelSpec& s) {
    if (!sequence(list, "holonomic_constraints")) return;
    for (const auto& item : list) {
      HolonomicConstraint c;
      if (item.IsMap()) {
        std::map<std::string, YAML::Node> k;
        if (!item_keys(item, {"name", "expression"}, "a holonomic constraint",
                       "a holonomic constraint has `name` (optional) and `expression` f(q,t) (meaning f = 0)", k))
          continue;
        if (!k.count("expression")) {
          d_.error(loc(item), "holonomic constraint without an expression", "add `expression: f(q,t)` (meaning f = 0)");
          continue;
        }
        if (k.count("name")) {
          c.name = k["name"].Scalar();
          if (!declare(c.name, loc(k["name"]), "constraint")) continue;
        }
        c.expr = expression(k["expression"], "holonomic constraint", kNoVelocity);
      } else if (scalar(item, "a holonomic constraint")) {
        c.expr = expression(item, "holonomic constraint", kNoVelocity);
      } else {
        continue;
      }
      s.holonomic_constraints.push_back(c);
    }
  }

  void rolling(const YAML::Node& list, ModelSpec& s) {
    if (!sequence(list, "rolling")) return;
    const char* hint = "rolling has `body`, `contact: [x, y, z]` (the contact point, space axes), `directions: [[..], "
                       "..]` (along which the material point's velocity vanishes), optional `on` (a body whose material "
                       "point there it moves with) and `name` or `names`";
    for (const auto& item : list) {
      std::map<std::string, YAML::Node> k;
      if (!item_keys(item, {"name", "names", "body", "on", "contact", "directions"}, "a rolling constraint", hint, k))
        continue;
      RollingConstraint r;
      r.loc = loc(item);
      if (!k.count("body") || !k.count("contact") || !k.count("directions")) {
        d_.error(r.loc, "a rolling constraint needs body, contact and directions", hint);
        continue;
      }
      r.body = body_index(s, k["body"]);
      if (k.count("on")) r.on = body_index(s, k["on"]);
      if (r.body < 0 || (k.count("on") && r.on < 0)) continue;
      if (k["contact"].IsScalar())
        r.contact_name = k["contact"].Scalar();  // a named point (resolved later)
      else
        r.contact = vector(k["contact"], "contact point");
      r.contact.loc = loc(k["contact"]);
      const auto& dirs = k["directions"];
      if (!dirs.IsSequence() || dirs.size() == 0) {
        d_.error(loc(dirs), "directions must be a list of vectors", hint);
        continue;
      }
      for (const auto& dn : dirs) r.directions.push_back(vector(dn, "direction"));
      if (k.count("name") && k.count("names")) {
        d_.error(item_locs_["names"], "give either `name` or `names`", hint);
        continue;
      }
      if (k.count("names")) {
        const auto& ns = k["names"];
        if (!ns.IsSequence() || ns.size() != r.directions.size()) {
          d_.error(loc(ns), fmt::format("names must list one name per direction ({})", r.directions.size()), hint);
          continue;
        }
        for (const auto& nn : ns)
          if (scalar(nn, "a name") && declare(nn.Scalar(), loc(nn), "constraint")) r.names.push_back(nn.Scalar());
      } else if (k.count("name")) {
        std::string base = k["name"].Scalar();
        for (size_t j = 0; j < r.directions.size(); ++j) {
          std::string nm = r.directions.size() == 1 ? base : fmt::format("{}_{}", base, j + 1);
          if (declare(nm, loc(k["name"]), "constraint")) r.names.push_back(nm);
        }
      }
      s.rolling.push_back(r);
    }
  }

  void generalized_forces(const YAML::Node& gf, const ModelSpec& s, std::vector<ExprField>& out) {
    if (!gf.IsMap()) {
      d_.error(loc(gf), "generalized_forces must be a mapping coordinate: expression", "e.g. `{x: X, phi: M}`");
      return;
    }
    std::set<std::string> seen;
    for (auto it = gf.begin(); it != gf.end(); ++it) {
      std::string qn = it->first.Scalar();
      int idx = coordinate_index(s, qn);
      if (idx < 0) {
        d_.error(loc(it->first), fmt::format("'{}' is not a coordinate", qn),
                 "generalized_forces are given by coordinate name: `{x: X, phi: M}`");
        continue;
      }
      if (!seen.insert(qn).second) {
        d_.error(loc(it->first), fmt::format("duplicate generalized force for '{}'", qn));
        continue;
      }
      out[idx] = expression(it->second, "generalized force");
    }
  }

  // `effects: {name: {generalized_forces, forces, torques, potential_energy, dissipation}}`; every
  // effect is read and checked whatever the scene enables, so a model's errors do not hide
  // behind a scene.
  void effects(const YAML::Node& map, ModelSpec& s) {
    if (!map.IsMap()) {
      d_.error(loc(map), "effects must be a mapping of name: contributions",
               "e.g. `effects: {drag: {forces: [...]}, spring: {potential_energy: \"k/2*phi^2\"}}`");
      return;
    }
    for (auto it = map.begin(); it != map.end(); ++it) {
      Effect e;
      e.name = it->first.Scalar();
      e.loc = loc(it->first);
      bool twice = false;
      for (const auto& o : s.effects) twice = twice || o.name == e.name;
      if (twice) {
        d_.error(e.loc, fmt::format("duplicate effect '{}'", e.name), "give each effect once");
        continue;
      }
      if (!check_identifier(e.name, e.loc, "effect")) continue;
      std::map<std::string, YAML::Node> k;
      if (!item_keys(it->second,
                     {"description", "generalized_forces", "forces", "torques", "potential_energy", "dissipation"},
                     "an effect", kEffectHint, k))
        continue;
      current_effect_ = static_cast<int>(s.effects.size());
      e.generalized_forces.assign(s.coordinates.size(), ExprField{0, "0", {}});
      e.potential_energy = e.dissipation = ExprField{0, "", {}};
      if (k.count("description") && k["description"].IsScalar()) e.description = k["description"].Scalar();
      if (k.count("generalized_forces")) generalized_forces(k["generalized_forces"], s, e.generalized_forces);
      if (k.count("forces")) forces(k["forces"], s, e.forces);
      if (k.count("torques")) torques(k["torques"], s, e.torques);
      if (k.count("potential_energy"))
        e.potential_energy = expression(k["potential_energy"], "potential_energy", kNoVelocity);
      if (k.count("dissipation")) e.dissipation = expression(k["dissipation"], "dissipation");
      current_effect_ = -1;
      s.effects.push_back(e);
    }
  }

  const SceneRequest::Fixed* fixed(const std::string& parameter) const {
    if (!request_) return nullptr;
    for (const auto& f : request_->fixed)
      if (f.name == parameter) return &f;
    return nullptr;
  }

  // The scene's number as an exact rational (the expression language's decimals).
  GiNaC::ex fixed_value(const SceneRequest::Fixed& f) {
    auto r = detail::parse_constant(f.text);
    if (auto* e = std::get_if<GiNaC::ex>(&r)) return *e;
    d_.error(f.at, fmt::format("the fixed value of '{}' is not a constant", f.name), "write e.g. `0`, `0.25` or `pi/10`");
    return 0;
  }

  static void add_to(ExprField& sum, const ExprField& term) {
    if (term.value.is_zero()) return;
    if (sum.value.is_zero()) {
      sum = term;
      return;
    }
    sum.value += term.value;
    sum.text = sum.text + " + (" + term.text + ")";
  }

  // Applies the scene request (or enables everything): see parse.hpp.
  void specialize(ModelSpec& s) {
    Specialization& sp = s.specialization;
    if (request_) {
      sp.scene_file = request_->scene_file;
      sp.outputs = request_->outputs;
      // speeds from velocities: solve against the constraint rows (src/run, bind_scene)
      if (request_->velocities_given && s.m() > 0) sp.outputs.residuals = true;
      check_scene_names(s);
      if (d_.has_errors()) return;
    }
    std::vector<Effect> enabled;
    std::set<std::string> needed = used_by_[-1], only_disabled;
    for (size_t i = 0; i < s.effects.size(); ++i) {
      const Effect& e = s.effects[i];
      bool on = !request_ || request_->all_effects;
      if (request_)
        for (const auto& n : request_->effects) on = on || n.name == e.name;
      const auto& used = used_by_[static_cast<int>(i)];
      if (!on) {
        sp.disabled.push_back(e.name);
        only_disabled.insert(used.begin(), used.end());
        continue;
      }
      sp.enabled.push_back(e.name);
      needed.insert(used.begin(), used.end());
      for (int q = 0; q < s.n(); ++q) add_to(s.generalized_forces[q], e.generalized_forces[q]);
      s.forces.insert(s.forces.end(), e.forces.begin(), e.forces.end());
      s.torques.insert(s.torques.end(), e.torques.begin(), e.torques.end());
      add_to(s.potential_energy, e.potential_energy);
      add_to(s.dissipation, e.dissipation);
      enabled.push_back(e);
    }
    if (request_ && request_->outputs.energy) {
      for (const auto& e : s.effects)
        if (!e.potential_energy.value.is_zero() &&
            std::find(sp.disabled.begin(), sp.disabled.end(), e.name) != sp.disabled.end())
          d_.warning(request_->effects_at,
                     fmt::format("the scene asks for energy but disables '{}': its potential energy is left out",
                                 e.name),
                     fmt::format("enable '{}' under effects:, or drop energy from outputs:", e.name));
    }
    s.effects = std::move(enabled);
    // Parameters and inputs of disabled effects alone would be members nothing reads: drop them.
    auto drop = [&](auto& list, std::vector<std::string>& dropped) {
      for (auto it = list.begin(); it != list.end();) {
        if (only_disabled.count(it->name) && !needed.count(it->name)) {
          dropped.push_back(it->name);
          it = list.erase(it);
        } else {
          ++it;
        }
      }
    };
    drop(s.parameters, sp.dropped_parameters);
    drop(s.inputs, sp.dropped_inputs);
  }

  // Every name the scene gives must exist in the model: a typo must not silently run the full model.
  void check_scene_names(const ModelSpec& s) {
    std::string effect_names;
    for (const auto& e : s.effects) effect_names += (effect_names.empty() ? "" : ", ") + e.name;
    for (const auto& n : request_->effects) {
      bool found = false;
      for (const auto& e : s.effects) found = found || e.name == n.name;
      if (!found)
        d_.error(n.at, fmt::format("unknown effect '{}' for model {}", n.name, s.name),
                 effect_names.empty() ? std::string("the model names no effects: drop effects: from the scene")
                                      : "the model's effects are " + effect_names);
    }
    std::string parameter_names;
    for (const auto& p : declared_parameters_) parameter_names += (parameter_names.empty() ? "" : ", ") + p;
    for (const auto& f : request_->fixed) {
      bool found = false;
      for (const auto& p : s.specialization.folded) found = found || p.name == f.name;
      if (found) continue;
      auto it = ctx_.symbols.find(f.name);
      const bool other = it != ctx_.symbols.end();
      d_.error(f.at,
               other ? fmt::format("'{}' is not a parameter of model {}: only parameters can be fixed", f.name, s.name)
                     : fmt::format("unknown parameter '{}' for model {}", f.name, s.name),
               parameter_names.empty() ? std::string("the model has no parameters")
                                       : "the model's parameters are " + parameter_names);
    }
    if (s.m() == 0 && (request_->outputs.reactions || request_->outputs.residuals))
      d_.error(request_->outputs_at, fmt::format("model {} has no constraints: it has no reactions or residuals", s.name),
               "drop reactions and residuals from outputs:");
  }

  std::string path_;
  const std::string& text_;
  Diagnostics& d_;
  const SceneRequest* request_;
  std::vector<std::string> declared_parameters_;     // in model order, folded ones included
  int current_effect_ = -1;                          // the effect being read; -1: the always-on model
  std::map<int, std::set<std::string>> used_by_;     // parameters and inputs each effect uses
  ExprContext ctx_;
  std::map<std::string, SourceLoc> declared_;
  std::map<std::string, SourceLoc> key_locs_;
  std::map<std::string, SourceLoc> item_locs_;  // keys of the mapping item being read
  std::map<int, std::string> quaternion_owner_;  // coordinate index -> the body whose quaternion it is in
  int first_quaternion_body_ = -1;
};

}  // namespace

std::string namespace_name_problem(const std::string& name) {
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); };
  bool ident = !name.empty() && (letter(name.front()) || name.front() == '_');
  if (ident && name.front() == '_')  // [lex.name]: reserved in the global namespace, where this one is
    return "starts with '_', which C++ reserves to the implementation in the global namespace";
  for (char c : name) ident = ident && (letter(c) || (c >= '0' && c <= '9') || c == '_');
  if (!ident) return "is not a C++ identifier (letters, digits and '_', not starting with a digit)";
  // [lex.name]: reserved for the implementation anywhere (glibc's and GCC's own macros and builtins)
  if (name.find("__") != std::string::npos) return "contains '__', which C++ reserves to the implementation";
  if (name.back() == '_') return "ends in '_', which the emitted code keeps for its own names (detail_)";
  if (kReserved.count(name))
    return "is a C++ keyword, a standard C/C++ macro (M_PI, NAN, INFINITY, ...) or a name the emitted code uses";
  if (kGlobalLibraryNames.count(name))
    return fmt::format("is a function or type of the C library: `namespace {} {{` would collide with ::{}", name,
                       name);
  return {};
}

std::optional<ModelSpec> parse_model_text(const std::string& text, const std::string& path, Diagnostics& diags,
                                          const SceneRequest* request) {
  return ModelParser(path, text, diags, request).run();
}

std::optional<ModelSpec> parse_model(const std::string& path, Diagnostics& diags, const SceneRequest* request) {
  std::ifstream in(path);
  if (!in) {
    diags.error({path, 0, 0}, "cannot open the model file", "check the path");
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_model_text(ss.str(), path, diags, request);
}

}  // namespace maggi

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "parse/detail/expr_parser.hpp"
#include "parse/parse.hpp"

namespace maggi {
namespace {

using detail::ExprContext;
using detail::SymbolEntry;

const std::set<std::string> kTopKeys = {"name",   "description",        "coordinates",      "parameters",
                                        "inputs", "kinetic_energy",     "constraints",      "generalized_forces",
                                        "quasi_velocities", "dependent"};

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
    // ours
    "t", "pi", "sin", "cos", "tan", "exp", "log", "sqrt", "pow", "std", "Eigen", "Scalar", "main", "NULL"};

class ModelParser {
 public:
  ModelParser(std::string path, const std::string& text, Diagnostics& d) : path_(std::move(path)), text_(text), d_(d) {}

  std::optional<ModelSpec> run() {
    YAML::Node root;
    try {
      root = YAML::Load(text_);
    } catch (const YAML::ParserException& e) {
      d_.error(at(e.mark), "YAML syntax error: " + e.msg, "check indentation, colons and quoting near this point");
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
        d_.error(loc(it->first), fmt::format("unknown key '{}'", k),
                 "allowed keys: name, coordinates, parameters, inputs, kinetic_energy, constraints, "
                 "generalized_forces, quasi_velocities, dependent");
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
        check_identifier(s.name, s.name_loc, "model name");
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
          try {
            par.default_value = it->second.as<double>();
            par.default_text = it->second.Scalar();
          } catch (const YAML::Exception&) {
            d_.error(loc(it->second), fmt::format("the default value of parameter '{}' is not a number", par.name),
                     "write `name: value`, e.g. `m: 1.5`");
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
    bool have_qv = keys.count("quasi_velocities"), have_dep = keys.count("dependent");
    if (have_qv && have_dep) {
      d_.error(key_locs_["dependent"], "give either quasi_velocities or dependent, not both",
               "quasi_velocities complete a (Eq. 19); dependent names the velocities to solve for (Eq. 36)");
    }
    if (d_.has_errors()) return std::nullopt;

    if (auto T = need("kinetic_energy", "give T as an expression in the coordinates q, velocities q' and t"))
      s.kinetic_energy = expression(*T, "kinetic_energy");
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
    if (keys.count("generalized_forces")) {
      const auto& gf = keys["generalized_forces"];
      if (gf.IsMap()) {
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
          s.generalized_forces[idx] = expression(it->second, "generalized force");
        }
      } else {
        d_.error(loc(gf), "generalized_forces must be a mapping coordinate: expression", "e.g. `{x: X, phi: M}`");
      }
    }
    if (have_qv) {
      const auto& qv = keys["quasi_velocities"];
      s.completion = Completion::quasi_velocities;
      s.completion_loc = key_locs_["quasi_velocities"];
      if (qv.IsMap()) {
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
    } else if (have_dep) {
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
    } else if (!s.constraints.empty()) {
      d_.error({path_, 1, 1}, "the model has constraints but neither quasi_velocities nor dependent",
               "add `quasi_velocities:` with n - m completing rows (Eq. 19) or `dependent: [...]` (Eq. 36)");
    }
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
    static const std::regex ident("[A-Za-z][A-Za-z0-9_]*");
    if (!std::regex_match(name, ident) || name.back() == '_') {
      d_.error(l, fmt::format("{} '{}' is not a valid name", what, name),
               "names are C++ identifiers: a letter, then letters, digits or '_', not ending in '_' "
               "(emitted code keeps trailing '_' for itself)");
      return false;
    }
    if (kReserved.count(name)) {
      d_.error(l, fmt::format("{} '{}' is a reserved word", what, name),
               "t is time, pi the constant; C++ keywords and function names cannot be used; rename it");
      return false;
    }
    return true;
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

  ExprField expression(const YAML::Node& n, const char* what) {
    ExprField f;
    f.loc = loc(n);
    if (!n.IsScalar()) {
      d_.error(f.loc, fmt::format("the {} must be an expression (a string)", what));
      f.value = 0;
      return f;
    }
    f.text = n.Scalar();
    auto r = detail::parse_expression(f.text, ctx_);
    if (auto* e = std::get_if<detail::ExprError>(&r)) {
      // Quoted scalars start one column before their text.
      int shift = n.Tag() == "!" ? 1 : 0;
      SourceLoc l = f.loc;
      l.col += shift + e->offset;
      d_.error(l, fmt::format("in {}: {}", what, e->message), e->hint);
      f.value = 0;
    } else {
      f.value = std::get<GiNaC::ex>(r);
    }
    return f;
  }

  std::string path_;
  const std::string& text_;
  Diagnostics& d_;
  ExprContext ctx_;
  std::map<std::string, SourceLoc> declared_;
  std::map<std::string, SourceLoc> key_locs_;
};

}  // namespace

std::optional<ModelSpec> parse_model_text(const std::string& text, const std::string& path, Diagnostics& diags) {
  return ModelParser(path, text, diags).run();
}

std::optional<ModelSpec> parse_model(const std::string& path, Diagnostics& diags) {
  std::ifstream in(path);
  if (!in) {
    diags.error({path, 0, 0}, "cannot open the model file", "check the path");
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_model_text(ss.str(), path, diags);
}

}  // namespace maggi

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <regex>

#include "emit/detail/print_common.hpp"
#include "emit/emit.hpp"
#include "emit/printers.hpp"
#include "emit/templates.hpp"

namespace maggi {

using namespace GiNaC;

namespace {

class Tex {
 public:
  // \dot over the base of a subscripted name: \dot{\mathit{yaw}}_{\mathrm{rate}}.
  static std::string accent(const std::string& acc, const std::string& name) {
    const size_t u = name.find("_{");
    if (u == std::string::npos) return acc + "{" + name + "}";
    return acc + "{" + name.substr(0, u) + "}" + name.substr(u);
  }
  Tex(const ModelSpec& spec, const MaggiSystem& sys) {
    names_[sys.t] = "t";
    for (int i = 0; i < sys.n; ++i) {
      std::string b = tex_name(spec.coordinates[i].name);
      names_[sys.q[i]] = b;
      names_[sys.qd[i]] = accent("\\dot", b);
      names_[sys.qdd[i]] = accent("\\ddot", b);
    }
    for (int b = 0; b < sys.k; ++b) {
      if (sys.formulation == Formulation::null_space) break;  // the speeds are the q' themselves, named above
      if (sys.hadamard) {
        // Hadamard speeds are the independent q' themselves
        std::string q = sys.speed_names[b].substr(0, sys.speed_names[b].size() - 4);
        names_[sys.w[b]] = accent("\\dot", tex_name(q));
        names_[sys.wd[b]] = accent("\\ddot", tex_name(q));
      } else {
        names_[sys.w[b]] = tex_name(sys.speed_names[b]);
        names_[sys.wd[b]] = accent("\\dot", tex_name(sys.speed_names[b]));
      }
    }
    for (const auto& p : spec.parameters) names_[p.sym] = tex_name(p.name);
    for (const auto& u : spec.inputs) names_[u.sym] = tex_name(u.name);
  }
  std::string operator()(const ex& e) const {
    LatexPrinter p([this](const symbol& s) {
      auto it = names_.find(s);
      return it == names_.end() ? std::string() : it->second;
    });
    return p.print(e);
  }
  std::string name(const ex& s) const { return names_.at(s); }
  void add(const ex& s, const std::string& tex) { names_[s] = tex; }

 private:
  std::map<ex, std::string, ex_is_less> names_;
};

std::string matrix_tex(const Tex& tex, const matrix& M) {
  std::string s = "\\begin{pmatrix}\n";
  for (unsigned r = 0; r < M.rows(); ++r) {
    for (unsigned c = 0; c < M.cols(); ++c) s += (c ? " & " : "") + tex(M(r, c));
    s += r + 1 < M.rows() ? " \\\\\n" : "\n";
  }
  return s + "\\end{pmatrix}";
}

// About how wide a string of TeX sets, in characters: control words count one, braces none.
size_t visible_width(const std::string& t) {
  size_t w = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] == '\\') {
      while (i + 1 < t.size() && std::isalpha(static_cast<unsigned char>(t[i + 1]))) ++i;
      ++w;
    } else if (t[i] != '{' && t[i] != '}' && t[i] != '^' && t[i] != '_') {
      ++w;
    }
  }
  return w;
}

// A long sum broken over lines of about kLineWidth characters (continuation lines start "&\quad"
// inside an align); a single term too long to set is summarized instead of printed.
// `terms` are the terms of one sum, in the order to print them.
std::string broken_terms(const Tex& tex, std::vector<ex> terms) {
  constexpr size_t kLineWidth = 110, kMaxTermChars = 2500;
  if (terms.empty()) return "0";
  // positive term first, as the printers do for a sum
  auto first_pos = std::find_if(terms.begin(), terms.end(), [](const ex& x) { return !detail::negative_term(x); });
  if (first_pos != terms.end()) std::rotate(terms.begin(), first_pos, first_pos + 1);
  // A term too wide for a line is a product with a sum in it: set its expansion instead, which
  // breaks between terms (the same value), where that is at most 12 terms and twice the operations.
  std::vector<ex> flat;
  for (const auto& t : terms) {
    if (is_a<mul>(t) && visible_width(tex(t)) > kLineWidth) {
      const ex x = t.expand();
      // only where the expansion stays about as long: a product of long sums would multiply out
      if (is_a<add>(x) && x.nops() <= 12 && count_ops(x) <= 2 * count_ops(t)) {
        flat.insert(flat.end(), x.begin(), x.end());
        continue;
      }
    }
    flat.push_back(t);
  }
  terms = flat;
  std::vector<std::string> printed;
  for (const auto& t : terms) {
    printed.push_back(tex(t));
    if (printed.back().size() > kMaxTermChars)
      return fmt::format("\\text{{(an expression of {} operations, too large to typeset; see the emitted code)}}",
                         count_ops(add(terms)));
  }
  if (printed.size() == 1) return printed[0];
  std::string s;
  size_t width = 0;
  for (size_t i = 0; i < printed.size(); ++i) {
    const std::string& t = printed[i];
    const bool neg = !t.empty() && t[0] == '-';
    std::string piece = i == 0 ? t : (neg ? " - " + t.substr(1) : " + " + t);
    const size_t w = visible_width(piece);
    if (i > 0 && width + w > kLineWidth) {
      s += " \\\\\n&\\quad ";
      width = 0;
    }
    s += piece;
    width += w;
  }
  return s;
}

std::vector<ex> terms_of(const ex& e) { return is_a<add>(e) ? std::vector<ex>(e.begin(), e.end()) : std::vector<ex>{e}; }

std::string broken(const Tex& tex, const ex& e) { return broken_terms(tex, terms_of(e)); }

// Which named effects Q is made of, and what a scene left out (names in \texttt, `_` escaped).
std::string effects_paragraph(const Specialization& sp) {
  if (sp.enabled.empty() && sp.disabled.empty() && sp.folded.empty()) return "";
  auto tt = [](const std::vector<std::string>& v) {
    std::string out;
    for (const auto& n : v) {
      std::string e;
      for (char c : n) e += c == '_' ? std::string("\\_") : std::string(1, c);
      out += (out.empty() ? "" : ", ") + std::string("\\texttt{") + e + "}";
    }
    return out.empty() ? std::string("none") : out;
  };
  std::string s = "% effects and scene specialization\n\\noindent $Q$ holds the effects " + tt(sp.enabled);
  if (!sp.disabled.empty()) s += "; compiled out by the scene: " + tt(sp.disabled);
  if (!sp.folded.empty()) {
    std::vector<std::string> f;
    for (const auto& x : sp.folded) f.push_back(x.name + " = " + x.text);
    s += "; parameters fixed by the scene: " + tt(f);
  }
  return s + ".\n\n";
}

// A matrix too wide to set: its nonzero entries a^r_q, one per line.
std::string entries_tex(const Tex& tex, const std::vector<symbol>& q, const matrix& a) {
  std::string s = "\\begin{align*}\n", sep;
  for (unsigned r = 0; r < a.rows(); ++r)
    for (unsigned c = 0; c < a.cols(); ++c)
      if (!a(r, c).is_zero()) {
        s += sep + fmt::format("a^{{{}}}_{{{}}} &= {}", r + 1, tex.name(q[c]), tex(a(r, c)));
        sep = " \\\\\n";
      }
  return s + "\n\\end{align*}\n";
}

// The null-space formulation: the constraint rows as given and how the emitted code solves
// (no completion, no symbolic inverse).
std::string null_space_tex(const Tex& tex, const MaggiSystem& sys) {
  std::string s = "% Eq. (4)\n\\paragraph{Constraint rows, Eq. (4)} $\\mathbf{a}\\,\\dot q + a_{n+1} = 0$ with\n";
  if (sys.m == 0) {
    s += "\\begin{align*}\n&\\text{(no constraints)}\n\\end{align*}\n\n";
  } else if (sys.n > 8) {
    s += entries_tex(tex, sys.q, sys.rows) + "\n";
  } else {
    s += "\\[\n\\mathbf{a} = " + matrix_tex(tex, sys.rows) + "\n\\]\n\n";
  }
  s += "\\paragraph{Null-space formulation} State $(q, \\dot q)$: $M \\ddot q + h = \\mathbf{a}^T \\lambda$ "
       "(Eqs. 11, 16) with $M_{ij} = \\partial^2 T / \\partial \\dot q_i \\partial \\dot q_j$, $h = E(T)|_{\\ddot q = 0} - Q$, "
       "and $\\mathbf{a}\\,\\ddot q = \\gamma$, the rows differentiated once more and only then enforced (remark 3). "
       "The emitted code factors $\\mathbf{a}^T = [Y\\; Z]\\,[R; 0]$ (Householder QR) at each evaluation: "
       "$R^T p = \\gamma$, $(Z^T M Z)\\, z = -Z^T (h + M Y p)$ (Maggi's equations (35b) in the orthonormal basis $Z$ "
       "of the admissible velocities), $\\ddot q = Y p + Z z$, and $R \\lambda = Y^T (M \\ddot q + h)$ (Eq. 50). "
       "Nothing divides by a function of the configuration except where $\\mathbf{a}$ loses rank.\n\n";
  return s;
}

}  // namespace

std::string emit_latex(const ModelSpec& spec, const MaggiSystem& sys, bool document) {
  Tex tex(spec, sys);
  std::string s;
  // One display per group, cut every kRowsPerDisplay rows: an align* must fit TeX's largest
  // dimension (about 5.7 m). Each line is "LHS &= RHS" and carries the paper's equation number.
  constexpr size_t kRowsPerDisplay = 60;
  struct Line {
    std::string text, tag;
  };
  auto display = [&](const std::vector<Line>& lines) {
    size_t rows = 0;
    s += "\\begin{align*}\n";
    for (size_t i = 0; i < lines.size(); ++i) {
      const size_t r = 1 + static_cast<size_t>(std::count(lines[i].text.begin(), lines[i].text.end(), '\n'));
      if (rows > 0 && rows + r > kRowsPerDisplay) {
        s += "\n\\end{align*}\n\\begin{align*}\n";
        rows = 0;
      } else if (i > 0) {
        s += " \\\\\n";
      }
      s += lines[i].text + (lines[i].tag.empty() ? "" : " \\tag{" + lines[i].tag + "}");
      rows += r;
    }
    s += "\n\\end{align*}\n\n";
  };
  auto section = [&](const std::string& title, const std::string& intro = "") {
    s += fmt::format("% {}\n\\section*{{{}}}\n{}", title, title, intro.empty() ? "" : intro + "\n");
  };
  section("Kinetic energy and impressed forces");
  {
    std::vector<Line> l{{"T &= " + broken(tex, sys.T), ""}};
    for (int i = 0; i < sys.n; ++i)
      if (!sys.Q[i].is_zero())
        l.push_back({fmt::format("Q_{{{}}} &= {}", tex.name(sys.q[i]), broken(tex, simplify_for_reading(sys.Q[i]))), "12"});
    display(l);
    if (l.size() < static_cast<size_t>(sys.n) + 1) s += "The other $Q_i$ are zero.\n\n";
  }
  s += effects_paragraph(spec.specialization);
  section("Euler--Lagrange terms, Eq. (11)");
  {
    std::vector<Line> l;
    for (int i = 0; i < sys.n; ++i) {
      ex expanded = sys.E[i].expand();
      const ex shown = count_ops(expanded) <= 300 ? simplify_for_reading(expanded) : sys.E[i];
      l.push_back({fmt::format("E_{{{}}}(T) &= {}", tex.name(sys.q[i]), broken(tex, shown)), "11"});
    }
    display(l);
  }
  if (sys.formulation == Formulation::null_space) {
    s += null_space_tex(tex, sys);
  } else {
    section("Constraint matrix completed with quasi-velocities, Eq. (19)",
            "Rows $1..m$ are the constraints ($\\omega^k = 0$), the others the independent speeds.");
    if (sys.n > 8) {
      s += entries_tex(tex, sys.q, sys.a);
    } else {
      s += "\\[\n\\mathbf{a} = " + matrix_tex(tex, sys.a);
      bool any_t = false;
      for (const auto& x : sys.a_t) any_t = any_t || !x.is_zero();
      if (any_t) {
        matrix at(sys.n, 1);
        for (int i = 0; i < sys.n; ++i) at(i, 0) = sys.a_t[i];
        s += ",\\qquad a_{n+1} = " + matrix_tex(tex, at);
      }
      s += "\n\\]\n\n";
    }
    if (sys.A_closed_form)
      s += "% Eq. (21)\nIts inverse (Eq. 21):\n\\[\n\\mathbf{A} = \\mathbf{a}^{-1} = " + matrix_tex(tex, sys.A) + "\n\\]\n\n";
    else
      s += "Its inverse $\\mathbf{A}$ (Eq. 21) is applied by " + sys.strategy + ".\n\n";
  }
  if (sys.formulation != Formulation::null_space) {
    // Closed forms where the model is small enough to have them (everything inlined); otherwise the
    // kernels' steps with the long ones named z_j. Both are what the emitted header computes.
    const bool closed = !sys.maggi_closed.empty();
    ReadableEquations R;
    if (closed) {
      R.qd = sys.qd_closed;
      R.maggi = sys.maggi_closed;
      R.reactions = sys.reaction_closed;
    } else {
      R = readable_equations(sys);
      for (size_t j = 0; j < R.defs.size(); ++j) tex.add(R.defs[j].lhs, fmt::format("z_{{{}}}", j + 1));
    }
    section("Kinematic equations, Eq. (20)");
    {
      std::vector<Line> l;
      for (int i = 0; i < sys.n; ++i) l.push_back({fmt::format("{} &= {}", tex.name(sys.qd[i]), broken(tex, R.qd[i])), "20"});
      display(l);
    }
    if (!R.defs.empty()) {
      section("Named intermediate quantities",
              fmt::format("The equations below are written with these {} quantities, each in the model's symbols, "
                          "the rates $\\dot q$ of Eq. (20) and the ones before it (the same steps the emitted code "
                          "evaluates).",
                          R.defs.size()));
      std::vector<Line> l;
      for (const auto& d : R.defs) l.push_back({tex.name(d.lhs) + " &= " + broken(tex, d.rhs), ""});
      display(l);
    }
    // Maggi's equations as the paper writes them (Eqs. 82-86): inertia and velocity terms on the
    // left, the impressed forces (the terms with inputs) on the right; the acceleration terms first.
    auto has_any = [](const ex& e, const std::vector<ex>& syms) {
      for (const auto& x : syms)
        if (e.has(x)) return true;
      return false;
    };
    std::vector<ex> inputs, accelerations(sys.wd.begin(), sys.wd.end());
    for (const auto& u : spec.inputs) inputs.push_back(u.sym);
    section("Maggi's equations, Eq. (35b)",
            "$I_k - \\Theta_k = 0$ for $k = m+1..n$, i.e.\\ $\\bar M\\,\\dot w = f$: one equation per independent speed.");
    {
      std::vector<Line> l;
      for (const auto& e : R.maggi) {
        std::vector<ex> left, right, rest;
        for (const auto& t : terms_of(e)) {
          if (has_any(t, inputs)) right.push_back(-t);
          else if (has_any(t, accelerations)) left.push_back(t);
          else rest.push_back(t);
        }
        left.insert(left.end(), rest.begin(), rest.end());
        const std::string lhs = broken_terms(tex, left), rhs = broken_terms(tex, right);
        // a left side over several lines is set from the alignment point, the "=" on a line of its own
        if (lhs.find('\n') == std::string::npos) l.push_back({lhs + " &= " + rhs, "35b"});
        else l.push_back({"&" + lhs + " \\\\\n&= " + rhs, "35b"});
      }
      display(l);
    }
    if (sys.m > 0) {
      section("Constraint reactions, Eq. (50)",
              "$\\lambda_k = I_k - \\Theta_k$ for $k = 1..m$, the multipliers of the model's rows: $Q^{(r)}_i = "
              "\\sum_k \\lambda_k a^k_i$ (Eq. 16).");
      std::vector<Line> l;
      for (int j = 0; j < sys.m; ++j) {
        std::vector<ex> terms = terms_of(R.reactions[j]), acc, rest;
        for (const auto& t : terms) (has_any(t, accelerations) ? acc : rest).push_back(t);
        acc.insert(acc.end(), rest.begin(), rest.end());
        l.push_back({fmt::format("{} &= {}", tex_name(reaction_name(sys, j)), broken_terms(tex, acc)), "50"});
      }
      display(l);
    }
  }
  if (!document) return s;
  return templates::render("latex_doc.tex.in", {{"TITLE", fmt::format("Maggi's equations for \\texttt{{{}}}",
                                                                       std::regex_replace(spec.name, std::regex("_"), "\\_"))},
                                                {"VERSION", kVersion},
                                                {"BODY", s}});
}

}  // namespace maggi

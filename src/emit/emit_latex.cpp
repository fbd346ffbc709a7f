#include <fmt/format.h>

#include <regex>

#include "emit/emit.hpp"
#include "emit/printers.hpp"
#include "emit/templates.hpp"

namespace maggi {

using namespace GiNaC;

namespace {

class Tex {
 public:
  Tex(const ModelSpec& spec, const MaggiSystem& sys) {
    names_[sys.t] = "t";
    for (int i = 0; i < sys.n; ++i) {
      std::string b = tex_name(spec.coordinates[i].name);
      names_[sys.q[i]] = b;
      names_[sys.qd[i]] = "\\dot{" + b + "}";
      names_[sys.qdd[i]] = "\\ddot{" + b + "}";
    }
    for (int b = 0; b < sys.k; ++b) {
      if (sys.formulation == Formulation::null_space) break;  // the speeds are the q' themselves, named above
      if (sys.hadamard) {
        // Hadamard speeds are the independent q' themselves
        std::string q = sys.speed_names[b].substr(0, sys.speed_names[b].size() - 4);
        names_[sys.w[b]] = "\\dot{" + tex_name(q) + "}";
        names_[sys.wd[b]] = "\\ddot{" + tex_name(q) + "}";
      } else {
        names_[sys.w[b]] = tex_name(sys.speed_names[b]);
        names_[sys.wd[b]] = "\\dot{" + tex_name(sys.speed_names[b]) + "}";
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

// A long sum broken over lines of a few terms each (pdflatex cannot set a line wider than ~5 m);
// a single term too long to set is summarized instead of printed.
std::string broken(const Tex& tex, const ex& e) {
  constexpr size_t kTermsPerLine = 4, kMaxTermChars = 2500;
  for (size_t i = 0; i < (is_a<add>(e) ? e.nops() : 1); ++i) {
    if (tex(is_a<add>(e) ? e.op(i) : e).size() > kMaxTermChars)
      return fmt::format("\\text{{(an expression of {} operations, too large to typeset; see the emitted code)}}",
                         count_ops(e));
  }
  if (!is_a<add>(e) || e.nops() <= kTermsPerLine) return tex(e);
  std::string s;
  for (size_t i = 0; i < e.nops(); ++i) {
    std::string t = tex(e.op(i));
    bool neg = !t.empty() && t[0] == '-';
    if (i > 0 && i % kTermsPerLine == 0) s += " \\\\\n&\\quad ";
    if (i == 0) s += t;
    else s += neg ? " - " + t.substr(1) : " + " + t;
  }
  return s;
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
  auto eqs = [&](const std::string& title, const std::vector<std::string>& lines) {
    s += fmt::format("% {}\n\\paragraph{{{}}}\n\\begin{{align*}}\n", title, title);
    for (size_t i = 0; i < lines.size(); ++i) s += lines[i] + (i + 1 < lines.size() ? " \\\\\n" : "\n");
    s += "\\end{align*}\n\n";
  };
  eqs("Kinetic energy and impressed forces", [&] {
    std::vector<std::string> l{"T &= " + broken(tex, sys.T)};
    for (int i = 0; i < sys.n; ++i) l.push_back(fmt::format("Q_{{{}}} &= {}", tex.name(sys.q[i]), tex(sys.Q[i])));
    return l;
  }());
  // One display per E_i: a single align* must fit TeX's largest dimension (about 5.7 m).
  s += "% Eq. (11)\n\\paragraph{Euler--Lagrange terms, Eq. (11)}\n";
  for (int i = 0; i < sys.n; ++i) {
    ex expanded = sys.E[i].expand();
    const ex& shown = count_ops(expanded) <= 300 ? expanded : sys.E[i];
    s += fmt::format("\\begin{{align*}}\nE_{{{}}}(T) &= {}\n\\end{{align*}}\n", tex.name(sys.q[i]), broken(tex, shown));
  }
  s += "\n";
  if (sys.formulation == Formulation::null_space) {
    s += null_space_tex(tex, sys);
  } else {
    s += "% Eq. (19)\n\\paragraph{Constraint matrix completed with quasi-velocities, Eq. (19)}\n";
    s += "Rows $1..m$ are the constraints ($\\omega^k = 0$), the others the independent speeds.\n";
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
  }
  if (sys.formulation == Formulation::null_space) {
    // no completion and no inverse: the emitted code solves numerically (null_space_tex)
  } else if (sys.A_closed_form) s += "% Eq. (21)\n\\paragraph{Its inverse, Eq. (21)}\n\\[\n\\mathbf{A} = \\mathbf{a}^{-1} = " +
                              matrix_tex(tex, sys.A) + "\n\\]\n\n";
  else s += "\\paragraph{Its inverse} is applied by " + sys.strategy + ".\n\n";
  if (sys.formulation == Formulation::null_space) {
    // the equations are the ones above, solved numerically
  } else if (!sys.qd_closed.empty()) {
    eqs("Kinematic equations, Eq. (20)", [&] {
      std::vector<std::string> l;
      for (int i = 0; i < sys.n; ++i) l.push_back(fmt::format("{} &= {}", tex.name(sys.qd[i]), broken(tex, sys.qd_closed[i])));
      return l;
    }());
    eqs("Maggi's equations, Eq. (35b): $I_k - \\Theta_k = 0$, $k = m+1..n$", [&] {
      std::vector<std::string> l;
      for (const auto& e : sys.maggi_closed) l.push_back(broken(tex, e) + " &= 0");
      return l;
    }());
    if (sys.m > 0)
      eqs("Constraint reactions, Eq. (50): $\\lambda_k = I_k - \\Theta_k$, $k = 1..m$", [&] {
        std::vector<std::string> l;
        for (int j = 0; j < sys.m; ++j) l.push_back(fmt::format("\\lambda_{{{}}} &= {}", j + 1, broken(tex, sys.reaction_closed[j])));
        l.push_back("Q^{(r)}_i &= \\textstyle\\sum_k \\lambda_k a^k_i \\quad\\text{(Eq. 16)}");
        return l;
      }());
  } else {
    s += "\\paragraph{Maggi's equations, Eq. (35b)} $\\bar{M}\\,\\dot{w} = f$ with $\\bar M = A_{ind}^T M A_{ind}$ and "
         "$f = -A_{ind}^T(E(T)|_{\\dot w = 0} - Q)$, and the reactions $\\lambda = A_{dep}^T(E(T) - Q)$ (Eq. 50), are "
         "emitted as straight-line code; the model is too large for closed forms to be readable.\n\n";
  }
  if (!document) return s;
  return templates::render("latex_doc.tex.in", {{"TITLE", fmt::format("Maggi's equations for \\texttt{{{}}}",
                                                                       std::regex_replace(spec.name, std::regex("_"), "\\_"))},
                                                {"VERSION", kVersion},
                                                {"BODY", s}});
}

}  // namespace maggi

#include <fmt/format.h>

#include <algorithm>
#include <functional>

#include "derive/detail/block_solve.hpp"
#include "derive/detail/calculus.hpp"

namespace maggi::detail {

using namespace GiNaC;

namespace {

// Maximum bipartite matching rows -> columns by augmenting paths (n is at most a few hundred).
bool augment(int r, const std::vector<std::vector<int>>& adj, std::vector<int>& col_of_row,
             std::vector<int>& row_of_col, std::vector<char>& seen) {
  for (int c : adj[r]) {
    if (seen[c]) continue;
    seen[c] = 1;
    if (row_of_col[c] < 0 || augment(row_of_col[c], adj, col_of_row, row_of_col, seen)) {
      row_of_col[c] = r;
      col_of_row[r] = c;
      return true;
    }
  }
  return false;
}

struct Tarjan {
  const std::vector<std::vector<int>>& g;
  std::vector<int> index, low, stack;
  std::vector<char> on;
  std::vector<std::vector<int>> comps;  // emitted dependencies-first
  int counter = 0;
  explicit Tarjan(const std::vector<std::vector<int>>& graph)
      : g(graph), index(graph.size(), -1), low(graph.size(), 0), on(graph.size(), 0) {}
  void visit(int v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on[v] = 1;
    for (int w : g[v]) {
      if (index[w] < 0) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      std::vector<int> comp;
      int w;
      do {
        w = stack.back();
        stack.pop_back();
        on[w] = 0;
        comp.push_back(w);
      } while (w != v);
      std::sort(comp.begin(), comp.end());
      comps.push_back(comp);
    }
  }
};

ex cofactor(const matrix& B, unsigned i, unsigned j) {
  unsigned s = B.rows();
  if (s == 1) return 1;
  matrix minor(s - 1, s - 1);
  for (unsigned r = 0, rr = 0; r < s; ++r) {
    if (r == i) continue;
    for (unsigned c = 0, cc = 0; c < s; ++c) {
      if (c == j) continue;
      minor(rr, cc++) = B(r, c);
    }
    ++rr;
  }
  ex d = minor.determinant();
  return ((i + j) % 2 ? -d : d);
}

}  // namespace

namespace {

// The inverse and determinant of one diagonal block B of a, or why there is none.
struct BlockInverse {
  matrix inv;  // inv(col, row) in the block's local indices: z_col = sum_row inv(col, row) r_row
  ex det;
  int eliminated = 0;
  std::vector<ex> config_pivots;
  bool singular = false;
};

// Closed form: the adjugate over the trig-normalized determinant (Cramer).
BlockInverse closed_form_inverse(const matrix& B, const Define& define) {
  BlockInverse out;
  const unsigned s = B.rows();
  // The determinant is where the model's identities matter: for a rotation block
  // -sin^2 - cos^2 normalizes to -1, so the emitted code divides by nothing.
  out.det = trig_normalize(B.determinant());
  if (out.det.is_zero()) {
    out.singular = true;
    return out;
  }
  ex inv_det = is_a<numeric>(out.det) ? ex(1 / ex_to<numeric>(out.det)) : define("inv_det", 1 / out.det);
  out.inv = matrix(s, s);
  for (unsigned i = 0; i < s; ++i)
    for (unsigned j = 0; j < s; ++j) out.inv(i, j) = cofactor(B, j, i) * inv_det;
  return out;
}

// Structured elimination of a block too large for the closed form: one pivot b = B(i,j) at a time,
// B z = r splits into z_j = (r_i - sum_c B(i,c) z_c) / b and the Schur complement
// S z_c = r_rest - B(rest,j) r_i / b, with det B = (-1)^(i+j) b det S. The pivot is the cheapest
// of, in order: a number, an entry free of q and t (a parameter), anything else (a singular set of
// its own, kept unnamed so that later pivots and the determinant still show their dependence on q).
// The entries of the inverse are named as they are formed, so the emitted code evaluates the
// elimination at run time and nothing is expanded beyond one Schur step.
// Once a block is being eliminated, every pivot free of q and t is taken (the Schur complement
// left for the closed form is then the part that really depends on q, e.g. the 2 x 2 in the angles
// of a four-bar's coupler and rocker); the closed form takes what is left at kMaxClosedFormBlock
// rows or fewer.
BlockInverse eliminate(const matrix& B, const Define& define, const lst& config_syms, bool started = false) {
  const unsigned s = B.rows();
  const bool small = s <= static_cast<unsigned>(kMaxClosedFormBlock);
  if (small && !started) return closed_form_inverse(B, define);
  int best_class = 3, best_ops = 0;
  unsigned pi = 0, pj = 0;
  for (unsigned i = 0; i < s; ++i)
    for (unsigned j = 0; j < s; ++j) {
      const ex& e = B(i, j);
      if (e.is_zero()) continue;
      const int cls = is_a<numeric>(e) ? 0 : free_of(e, config_syms) ? 1 : 2;
      const int ops = count_ops(e);
      if (cls < best_class || (cls == best_class && ops < best_ops)) {
        best_class = cls;
        best_ops = ops;
        pi = i;
        pj = j;
      }
    }
  BlockInverse out;
  if (small && (best_class >= 2 || s == 1)) return closed_form_inverse(B, define);
  if (best_class == 3) {
    out.singular = true;
    return out;
  }
  const ex b = B(pi, pj);
  const bool config_pivot = best_class == 2;
  std::vector<unsigned> rest_r, rest_c;
  for (unsigned i = 0; i < s; ++i)
    if (i != pi) rest_r.push_back(i);
  for (unsigned j = 0; j < s; ++j)
    if (j != pj) rest_c.push_back(j);
  matrix S(s - 1, s - 1);
  for (unsigned l = 0; l + 1 < s; ++l)
    for (unsigned k = 0; k + 1 < s; ++k) {
      const ex &u = B(rest_r[l], pj), &v = B(pi, rest_c[k]);
      ex e = B(rest_r[l], rest_c[k]);
      if (!u.is_zero() && !v.is_zero()) e = config_pivot ? normal(e - u * v / b) : (e - u * v / b).expand();
      S(l, k) = e;
    }
  BlockInverse sub = eliminate(S, define, config_syms, true);
  if (sub.singular) return sub;
  out.eliminated = sub.eliminated + 1;
  out.config_pivots = sub.config_pivots;
  if (config_pivot) out.config_pivots.insert(out.config_pivots.begin(), b);
  const ex inv_b = is_a<numeric>(b) ? ex(1 / ex_to<numeric>(b)) : define("inv_piv", 1 / b);
  out.inv = matrix(s, s);
  for (unsigned k = 0; k + 1 < s; ++k)
    for (unsigned l = 0; l + 1 < s; ++l) out.inv(rest_c[k], rest_r[l]) = sub.inv(k, l);
  // z_c = S^{-1}(r_rest - B(rest,j) r_i / b): the column of r_i
  for (unsigned k = 0; k + 1 < s; ++k) {
    ex e = 0;
    for (unsigned l = 0; l + 1 < s; ++l)
      if (!B(rest_r[l], pj).is_zero()) e -= sub.inv(k, l) * B(rest_r[l], pj);
    out.inv(rest_c[k], pi) = define("blk_inv", e * inv_b);
  }
  // z_j = (r_i - sum_c B(i,c) z_c) / b
  for (unsigned l = 0; l <= s - 1; ++l) {
    const unsigned row = l < s - 1 ? rest_r[l] : pi;
    ex e = row == pi ? ex(1) : ex(0);
    for (unsigned k = 0; k + 1 < s; ++k)
      if (!B(pi, rest_c[k]).is_zero()) e -= B(pi, rest_c[k]) * out.inv(rest_c[k], row);
    out.inv(pj, row) = define("blk_inv", e * inv_b);
  }
  const ex sign = (pi + pj) % 2 ? -1 : 1;
  out.det = sign * b * sub.det;
  if (config_pivot) out.det = trig_normalize(normal(out.det));
  return out;
}

}  // namespace

PlanResult plan_blocks(const matrix& a, const Define& define, const lst& config_syms,
                       const std::vector<KnownBlock>& known) {
  const int n = static_cast<int>(a.rows());
  std::vector<std::vector<int>> adj(n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if (!a(r, c).is_zero()) adj[r].push_back(c);
  std::vector<int> col_of_row(n, -1), row_of_col(n, -1);
  for (int r = 0; r < n; ++r) {
    std::vector<char> seen(n, 0);
    if (!augment(r, adj, col_of_row, row_of_col, seen)) {
      PlanResult res;
      res.failure = PlanFailure::structurally_singular;
      res.bad_rows.push_back(r);
      return res;
    }
  }
  // Column graph: solving row r for its matched column needs the other columns of row r.
  std::vector<std::vector<int>> g(n);
  for (int r = 0; r < n; ++r)
    for (int c : adj[r])
      if (c != col_of_row[r]) g[col_of_row[r]].push_back(c);
  Tarjan tj(g);
  for (int v = 0; v < n; ++v)
    if (tj.index[v] < 0) tj.visit(v);

  BlockPlan plan;
  for (const auto& cols : tj.comps) {
    std::vector<int> rows;
    for (int c : cols) rows.push_back(row_of_col[c]);
    std::sort(rows.begin(), rows.end());
    const unsigned s = static_cast<unsigned>(cols.size());
    matrix B(s, s);
    for (unsigned i = 0; i < s; ++i)
      for (unsigned j = 0; j < s; ++j) B(i, j) = a(rows[i], cols[j]);
    // a known block: its inverse permuted to this block's order
    const KnownBlock* kb = nullptr;
    for (const auto& k : known) {
      std::vector<int> kr = k.rows, kc = k.cols;
      std::sort(kr.begin(), kr.end());
      std::sort(kc.begin(), kc.end());
      if (kr == rows && kc == cols) kb = &k;
    }
    BlockInverse bi;
    if (kb) {
      auto at = [](const std::vector<int>& v, int x) {
        return static_cast<unsigned>(std::find(v.begin(), v.end(), x) - v.begin());
      };
      bi.inv = matrix(s, s);
      for (unsigned i = 0; i < s; ++i)
        for (unsigned j = 0; j < s; ++j) bi.inv(i, j) = kb->inverse(at(kb->cols, cols[i]), at(kb->rows, rows[j]));
      bi.det = kb->det;
    } else {
      bi = eliminate(B, define, config_syms);
    }
    if (bi.singular) {
      PlanResult res;
      res.failure = PlanFailure::singular_block;
      res.bad_rows = rows;
      return res;
    }
    plan.rows.push_back(rows);
    plan.cols.push_back(cols);
    plan.inverse.push_back(bi.inv);
    plan.det.push_back(bi.det);
    plan.eliminated.push_back(bi.eliminated);
    plan.config_pivots.push_back(bi.config_pivots);
    plan.known.push_back(kb ? kb->what : std::string());
  }
  PlanResult res;
  res.plan = std::move(plan);
  return res;
}

std::vector<ex> solve(const matrix& a, const BlockPlan& plan, const std::vector<ex>& r, const std::string& prefix,
                      const Define& define) {
  const int n = static_cast<int>(a.rows());
  std::vector<ex> z(n, 0);
  std::vector<char> done(n, 0);
  for (size_t b = 0; b < plan.rows.size(); ++b) {
    const auto &rows = plan.rows[b], &cols = plan.cols[b];
    std::vector<ex> rhs;
    for (int row : rows) {
      ex v = r[row];
      for (int c = 0; c < n; ++c)
        if (done[c] && !a(row, c).is_zero()) v -= a(row, c) * z[c];
      rhs.push_back(v);
    }
    for (size_t i = 0; i < cols.size(); ++i) {
      ex v = 0;
      for (size_t j = 0; j < rows.size(); ++j) v += plan.inverse[b](i, j) * rhs[j];
      z[cols[i]] = define(fmt::format("{}{}", prefix, cols[i]), v);
    }
    for (int c : cols) done[c] = 1;
  }
  return z;
}

std::vector<ex> solve_transposed(const matrix& a, const BlockPlan& plan, const std::vector<ex>& v,
                                 const std::string& prefix, const Define& define) {
  const int n = static_cast<int>(a.rows());
  std::vector<ex> y(n, 0);
  std::vector<char> done(n, 0);  // by row
  for (size_t bb = plan.rows.size(); bb-- > 0;) {
    const auto &rows = plan.rows[bb], &cols = plan.cols[bb];
    std::vector<ex> rhs;
    for (int c : cols) {
      ex s = v[c];
      for (int r = 0; r < n; ++r)
        if (done[r] && !a(r, c).is_zero()) s -= a(r, c) * y[r];
      rhs.push_back(s);
    }
    for (size_t i = 0; i < rows.size(); ++i) {
      ex s = 0;
      for (size_t j = 0; j < cols.size(); ++j) s += plan.inverse[bb](j, i) * rhs[j];
      y[rows[i]] = define(fmt::format("{}{}", prefix, rows[i]), s);
    }
    for (int r : rows) done[r] = 1;
  }
  return y;
}

std::string describe(const BlockPlan& plan, const GiNaC::lst& config_syms) {
  std::vector<int> sizes;
  for (const auto& c : plan.cols) sizes.push_back(static_cast<int>(c.size()));
  // no constraints and no completion: the speeds are the q' (a = 1), there is nothing to invert
  if (sizes.empty()) return "none needed (no constraints: a is the identity)";
  int divisions = 0, config_pivots = 0;
  for (const auto& d : plan.det)
    if (!free_of(d, config_syms)) ++divisions;
  std::string eliminated;
  for (size_t b = 0; b < plan.cols.size(); ++b) {
    if (plan.eliminated[b] == 0) continue;
    config_pivots += static_cast<int>(plan.config_pivots[b].size());
    eliminated += fmt::format(
        "{}{} rows by structured elimination at run time ({} pivots, {} of them free of q and t, then a closed-form "
        "{}x{} Schur complement)",
        eliminated.empty() ? "" : ", ", sizes[b], plan.eliminated[b],
        plan.eliminated[b] - static_cast<int>(plan.config_pivots[b].size()), sizes[b] - plan.eliminated[b],
        sizes[b] - plan.eliminated[b]);
  }
  std::string s = eliminated.empty()
                      ? fmt::format("block-triangular, {} diagonal blocks (largest {}) inverted in closed form; ",
                                    plan.cols.size(), *std::max_element(sizes.begin(), sizes.end()))
                      : fmt::format("block-triangular, {} diagonal blocks (largest {}), those of at most {} rows "
                                    "inverted in closed form, the coupled block of {}; ",
                                    plan.cols.size(), *std::max_element(sizes.begin(), sizes.end()),
                                    kMaxClosedFormBlock, eliminated);
  std::string known;
  for (const auto& k : plan.known)
    if (!k.empty()) known += (known.empty() ? "" : ", ") + k;
  if (!known.empty())
    // plain words: the strategy is also printed into the LaTeX document
    s += fmt::format("the 4x4 block{} of {} inverted as the transpose over 4 (twice an orthogonal matrix at "
                     "unit norm); ",
                     known.find(',') == std::string::npos ? "" : "s", known);
  if (divisions == 0 && config_pivots == 0)
    s += "no pivot depends on q or t (no division by a function of the configuration)";
  else if (config_pivots == 0)
    s += fmt::format("{} pivot determinant{} depend{} on q (see singular sets)", divisions, divisions == 1 ? "" : "s",
                     divisions == 1 ? "s" : "");
  else
    s += fmt::format("{} pivot determinant{} and {} elimination pivot{} depend on q (see singular sets)", divisions,
                     divisions == 1 ? "" : "s", config_pivots, config_pivots == 1 ? "" : "s");
  return s;
}

}  // namespace maggi::detail

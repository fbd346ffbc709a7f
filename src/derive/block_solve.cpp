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

PlanResult plan_blocks(const matrix& a, const Define& define) {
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
    if (s > static_cast<unsigned>(kMaxClosedFormBlock)) {
      PlanResult res;
      res.failure = PlanFailure::block_too_large;
      res.bad_rows = rows;
      return res;
    }
    matrix B(s, s);
    for (unsigned i = 0; i < s; ++i)
      for (unsigned j = 0; j < s; ++j) B(i, j) = a(rows[i], cols[j]);
    // The determinant is where the model's identities matter: for a rotation block
    // -sin^2 - cos^2 normalizes to -1, so the emitted code divides by nothing.
    ex det = trig_normalize(B.determinant());
    if (det.is_zero()) {
      PlanResult res;
      res.failure = PlanFailure::singular_block;
      res.bad_rows = rows;
      return res;
    }
    ex inv_det = is_a<numeric>(det) ? ex(1 / ex_to<numeric>(det)) : define("inv_det", 1 / det);
    matrix inv(s, s);
    for (unsigned i = 0; i < s; ++i)
      for (unsigned j = 0; j < s; ++j) inv(i, j) = cofactor(B, j, i) * inv_det;
    plan.rows.push_back(rows);
    plan.cols.push_back(cols);
    plan.inverse.push_back(inv);
    plan.det.push_back(det);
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
  int divisions = 0;
  for (const auto& d : plan.det)
    if (!free_of(d, config_syms)) ++divisions;
  std::string s = fmt::format("block-triangular, {} diagonal blocks (largest {}) inverted in closed form; ",
                              plan.cols.size(), *std::max_element(sizes.begin(), sizes.end()));
  s += divisions == 0 ? "no pivot depends on q or t (no division by a function of the configuration)"
                      : fmt::format("{} pivot determinants depend on q (see singular sets)", divisions);
  return s;
}

}  // namespace maggi::detail

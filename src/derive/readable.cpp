// The equations a person reads, for any number of coordinates (issue 14): the kernels' named steps,
// written out where they are short and named z_j where they are not, the way MotionGenesis's
// z-variables read.
#include <fmt/format.h>

#include <unordered_map>
#include <unordered_set>

#include "derive/derive.hpp"
#include "derive/detail/expr_utils.hpp"
#include "derive/detail/simplify.hpp"

namespace maggi {

using namespace GiNaC;

namespace {

// A step this short is written out wherever it is used; up to kInlineOnce when it is used once.
constexpr int kInline = 6, kInlineOnce = 24;

using ExSet = std::unordered_set<ex, std::hash<ex>, ex_is_equal>;
using Count = std::unordered_map<ex, int, std::hash<ex>, ex_is_equal>;

// The step symbols e reads, each once (shared nodes visited once).
void step_refs(const ex& e, const ExSet& steps, ExSet& seen, ExSet& out) {
  if (detail::node_kind(e) == detail::Node::symbol) {
    if (steps.count(e)) out.insert(e);
    return;
  }
  if (detail::is_leaf(e) || !seen.insert(e).second) return;
  for (size_t i = 0; i < e.nops(); ++i) step_refs(e.op(i), steps, seen, out);
}

}  // namespace

ReadableEquations readable_equations(const MaggiSystem& S) {
  ReadableEquations R;
  if (S.formulation == Formulation::null_space) return R;
  // The expressions to show, in step symbols.
  std::vector<ex> targets;
  for (int i = 0; i < S.n; ++i) targets.push_back(ex(S.qd[i]).subs(S.qd_alias));
  for (int a = 0; a < S.k; ++a) {
    ex e = -S.f[a];
    for (int b = 0; b < S.k; ++b) e += S.Mbar(a, b) * S.wd[b];
    targets.push_back(e);
  }
  for (int j = 0; j < S.m; ++j) {
    ex e = S.lambda0[j];
    for (int b = 0; b < S.k; ++b) e += S.lambda_w(j, b) * S.wd[b];
    targets.push_back(e);
  }
  ExSet step_syms, qd_syms(S.qd.begin(), S.qd.end());
  std::unordered_map<ex, size_t, std::hash<ex>, ex_is_equal> index;
  for (size_t i = 0; i < S.steps.size(); ++i) {
    step_syms.insert(S.steps[i].lhs);
    index[S.steps[i].lhs] = i;
  }
  // Which steps the targets reach, and by how many expressions each is read.
  std::vector<char> needed(S.steps.size(), 0);
  Count uses;
  std::vector<ExSet> refs(S.steps.size());
  std::vector<ex> stack;
  auto visit = [&](const ex& e, ExSet& out) {
    ExSet seen;
    step_refs(e, step_syms, seen, out);
    for (const auto& r : out) {
      ++uses[r];
      if (!needed[index[r]]) {
        needed[index[r]] = 1;
        stack.push_back(r);
      }
    }
  };
  std::vector<ExSet> target_refs(targets.size());
  for (size_t t = 0; t < targets.size(); ++t) visit(targets[t], target_refs[t]);
  while (!stack.empty()) {
    const size_t i = index[stack.back()];
    stack.pop_back();
    visit(S.steps[i].rhs, refs[i]);
  }
  // In step order: write out or name. q' keeps its own name (the kinematics define it).
  exmap written;
  std::vector<ex> qd_value(S.n);
  int z = 0;
  for (size_t i = 0; i < S.steps.size(); ++i) {
    if (!needed[i]) continue;
    const ex& lhs = S.steps[i].lhs;
    const ex e = simplify_for_reading(S.steps[i].rhs.subs(written, subs_options::no_pattern));
    if (qd_syms.count(lhs)) {
      for (int q = 0; q < S.n; ++q)
        if (lhs.is_equal(S.qd[q])) qd_value[q] = e;
      continue;
    }
    const int ops = detail::tree_ops(e);
    if (ops <= kInline || (uses[lhs] <= 1 && ops <= kInlineOnce)) {
      written[lhs] = e;
      continue;
    }
    symbol zj(fmt::format("z_{}", ++z));
    R.defs.push_back({zj, e});
    written[lhs] = zj;
  }
  size_t t = 0;
  for (int i = 0; i < S.n; ++i, ++t) {
    const ex alias = targets[t];
    R.qd.push_back(qd_syms.count(alias)
                       ? qd_value[i]
                       : simplify_for_reading(alias.subs(written, subs_options::no_pattern)));
  }
  for (int a = 0; a < S.k; ++a, ++t)
    R.maggi.push_back(
        simplify_for_reading(targets[t].subs(written, subs_options::no_pattern).expand(), true));
  for (int j = 0; j < S.m; ++j, ++t)
    R.reactions.push_back(
        simplify_for_reading(targets[t].subs(written, subs_options::no_pattern).expand(), true));
  return R;
}

}  // namespace maggi

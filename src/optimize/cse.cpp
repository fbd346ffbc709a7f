#include <fmt/format.h>

#include <unordered_map>
#include <unordered_set>

#include "derive/detail/expr_utils.hpp"
#include "optimize/kernel.hpp"

namespace maggi {

using namespace GiNaC;

namespace {

using detail::is_leaf;
using detail::split_coeff;

using ExCount = std::unordered_map<ex, int, std::hash<ex>, ex_is_equal>;
using ExMap = std::unordered_map<ex, ex, std::hash<ex>, ex_is_equal>;
using ExSet = std::unordered_set<ex, std::hash<ex>, ex_is_equal>;



template <class F>
void for_children(const ex& e, F&& f) {
  numeric c;
  ex rest;
  if (split_coeff(e, c, rest)) {
    f(rest);
    return;
  }
  for (size_t i = 0; i < e.nops(); ++i) f(e.op(i));
}

class Cse {
 public:
  void count(const ex& e) {
    if (is_leaf(e)) return;
    if (++count_[e] > 1) return;
    for_children(e, [&](const ex& ch) { count(ch); });
  }
  // Post-order: temporaries for shared nodes, emitted before their first use.
  void emit_needed(const ex& e, std::vector<Assignment>& body) {
    if (is_leaf(e) || visited_.count(e)) return;
    visited_.insert(e);
    for_children(e, [&](const ex& ch) { emit_needed(ch, body); });
    if (count_[e] >= 2 && !worth_inlining(e)) {
      ex rhs = rebuild(e, true);
      symbol s(fmt::format("s{}_", counter_++));
      body.push_back({s, rhs});
      temp_[e] = s;
    }
  }
  ex rebuild(const ex& e, bool root = false) {
    if (is_leaf(e)) return e;
    if (!root) {
      if (auto it = temp_.find(e); it != temp_.end()) return it->second;
      if (auto it = done_.find(e); it != done_.end()) return it->second;
    }
    ex r;
    numeric c;
    ex rest;
    if (split_coeff(e, c, rest)) {
      r = c * rebuild(rest);
    } else if (is_a<add>(e)) {
      exvector v;
      for (size_t i = 0; i < e.nops(); ++i) v.push_back(rebuild(e.op(i)));
      r = add(v);
    } else if (is_a<mul>(e)) {
      exvector v;
      for (size_t i = 0; i < e.nops(); ++i) v.push_back(rebuild(e.op(i)));
      r = mul(v);
    } else if (is_a<power>(e)) {
      r = pow(rebuild(e.op(0)), rebuild(e.op(1)));
    } else {
      struct Child : map_function {
        Cse* self;
        explicit Child(Cse* s) : self(s) {}
        ex operator()(const ex& x) override { return self->rebuild(x); }
      } child(this);
      r = e.map(child);
    }
    if (!root) done_[e] = r;
    return r;
  }

 private:
  // x^-1 of a leaf and -x are as cheap as reading a temporary.
  static bool worth_inlining(const ex& e) {
    numeric c;
    ex rest;
    if (split_coeff(e, c, rest) && is_leaf(rest) && (c == -1)) return true;
    return false;
  }
  ExCount count_;
  ExSet visited_;
  ExMap temp_, done_;
  int counter_ = 0;
};

void collect_symbols(const ex& e, ExSet& seen, std::unordered_set<std::string>& names, ExSet& syms) {
  if (is_a<symbol>(e)) {
    syms.insert(e);
    return;
  }
  if (is_leaf(e) || seen.count(e)) return;
  seen.insert(e);
  for (size_t i = 0; i < e.nops(); ++i) collect_symbols(e.op(i), seen, names, syms);
}

void dag_nodes(const ex& e, ExSet& seen) {
  if (!seen.insert(e).second) return;
  for (size_t i = 0; i < e.nops(); ++i) dag_nodes(e.op(i), seen);
}

}  // namespace

size_t dag_size(const std::vector<ex>& exprs) {
  ExSet seen;
  for (const auto& e : exprs) dag_nodes(e, seen);
  return seen.size();
}

Kernel build_kernel(const std::string& name, const std::vector<ex>& outputs, const std::vector<Assignment>& steps) {
  // Dead-step elimination: keep the steps the outputs reach.
  ExSet needed, seen;
  std::unordered_set<std::string> names;
  for (const auto& o : outputs) collect_symbols(o, seen, names, needed);
  std::vector<const Assignment*> live;
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    if (!needed.count(it->lhs)) continue;
    live.push_back(&*it);
    collect_symbols(it->rhs, seen, names, needed);
  }
  std::reverse(live.begin(), live.end());

  Cse cse;
  for (const auto* st : live) cse.count(st->rhs);
  for (const auto& o : outputs) cse.count(o);
  Kernel k;
  k.name = name;
  for (const auto* st : live) {
    cse.emit_needed(st->rhs, k.body);
    k.body.push_back({st->lhs, cse.rebuild(st->rhs)});
  }
  for (const auto& o : outputs) cse.emit_needed(o, k.body);
  for (const auto& o : outputs) k.outputs.push_back(cse.rebuild(o));
  for (const auto& a : k.body) k.ops += count_ops(a.rhs);
  for (const auto& o : k.outputs) k.ops += count_ops(o);
  return k;
}

}  // namespace maggi

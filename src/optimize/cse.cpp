#include <fmt/format.h>

#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "derive/detail/expr_utils.hpp"
#include "optimize/kernel.hpp"

namespace maggi {

using namespace GiNaC;

namespace {

using detail::is_leaf;
using detail::Node;
using detail::node_kind;
using detail::split_coeff;

using ExMap = std::unordered_map<ex, ex, std::hash<ex>, ex_is_equal>;
using ExSet = std::unordered_set<ex, std::hash<ex>, ex_is_equal>;

// e with its operands replaced by `ops` (in order): a sum, product, power or function call.
ex with_operands(const ex& e, const exvector& ops) {
  if (node_kind(e) == Node::add) return add(ops);
  if (node_kind(e) == Node::mul) return mul(ops);
  if (node_kind(e) == Node::power) return pow(ops[0], ops[1]);
  struct Args : map_function {
    const exvector& v;
    size_t i = 0;
    explicit Args(const exvector& x) : v(x) {}
    ex operator()(const ex&) override { return v[i++]; }
  } args(ops);
  return e.map(args);
}

// Node-level elimination in three walks over the DAG (count uses, emit temporaries post-order,
// rebuild in terms of them), each distinct node once. Everything known about a node sits in one
// entry (found by value: one hash lookup per visit instead of one per map), and a product's
// coefficient split is made once per node, not once per walk (each split builds a new product).
class Cse {
 public:
  explicit Cse(std::string prefix = "") : prefix_(std::move(prefix)) {}
  void count(const ex& e) {
    if (is_leaf(e)) return;
    Info& in = info(e);
    if (++in.uses > 1) return;
    for_children(e, in, [&](const ex& ch) { count(ch); });
  }
  // Post-order: temporaries for shared nodes, emitted before their first use.
  void emit_needed(const ex& e, std::vector<Assignment>& body) {
    if (is_leaf(e)) return;
    Info& in = info(e);
    if (in.visited) return;
    in.visited = true;
    for_children(e, in, [&](const ex& ch) { emit_needed(ch, body); });
    if (in.uses >= 2 && !worth_inlining(e, in)) {
      ex rhs = rebuild(e, true);
      symbol s(fmt::format("{}s{}_", prefix_, counter_++));
      body.push_back({s, rhs});
      in.temp = s;
      in.has_temp = true;
    }
  }
  ex rebuild(const ex& e, bool root = false) {
    if (is_leaf(e)) return e;
    Info& in = info(e);
    if (!root) {
      if (in.has_temp) return in.temp;
      if (in.has_rebuilt) return in.rebuilt;
    }
    ex r;
    if (split(e, in)) {
      ex rest = rebuild(in.rest);
      r = rest.is_equal(in.rest) ? e : in.coeff * rest;
    } else {
      // unchanged operands: e itself (rebuilding it would give an equal node, slowly)
      exvector v;
      v.reserve(e.nops());
      bool same = true;
      for (size_t i = 0; i < e.nops(); ++i) {
        v.push_back(rebuild(e.op(i)));
        same = same && v.back().is_equal(e.op(i));
      }
      r = same ? e : with_operands(e, v);
    }
    if (!root) {
      in.rebuilt = r;
      in.has_rebuilt = true;
    }
    return r;
  }

 private:
  struct Info {
    int uses = 0;
    bool visited = false, has_temp = false, has_rebuilt = false;
    signed char split = -1;  // -1 not yet known; 1: e = coeff * rest (split_coeff)
    numeric coeff;
    ex rest, temp, rebuilt;
  };
  // unordered_map keeps references valid while it grows, so an Info& survives the recursion
  Info& info(const ex& e) { return info_[e]; }
  static bool split(const ex& e, Info& in) {
    if (in.split < 0) in.split = split_coeff(e, in.coeff, in.rest) ? 1 : 0;
    return in.split == 1;
  }
  template <class F>
  static void for_children(const ex& e, Info& in, F&& f) {
    if (split(e, in)) {
      f(in.rest);
      return;
    }
    for (size_t i = 0; i < e.nops(); ++i) f(e.op(i));
  }
  // x^-1 of a leaf and -x are as cheap as reading a temporary.
  static bool worth_inlining(const ex& e, Info& in) { return split(e, in) && is_leaf(in.rest) && in.coeff == -1; }

  std::unordered_map<ex, Info, std::hash<ex>, ex_is_equal> info_;
  std::string prefix_;  // of the temporaries' names
  int counter_ = 0;
};

void collect_symbols(const ex& e, ExSet& seen, std::unordered_set<std::string>& names, ExSet& syms) {
  if (node_kind(e) == Node::symbol) {
    syms.insert(e);
    return;
  }
  if (is_leaf(e) || seen.count(e)) return;
  seen.insert(e);
  for (size_t i = 0; i < e.nops(); ++i) collect_symbols(e.op(i), seen, names, syms);
}

// The names of the symbols in e, each distinct node visited once.
void symbol_names(const ex& e, ExSet& seen, std::unordered_set<std::string>& names) {
  if (node_kind(e) == Node::symbol) {
    names.insert(ex_to<symbol>(e).get_name());
    return;
  }
  if (is_leaf(e) || !seen.insert(e).second) return;
  for (size_t i = 0; i < e.nops(); ++i) symbol_names(e.op(i), seen, names);
}

void dag_nodes(const ex& e, ExSet& seen) {
  if (!seen.insert(e).second) return;
  for (size_t i = 0; i < e.nops(); ++i) dag_nodes(e.op(i), seen);
}


// Common pairs of factors (terms) across products (sums): GiNaC's flat n-ary nodes hide a*b
// shared by a*b*c and a*b*d, which node-level CSE cannot see. Greedy, in rounds: the pairs that
// occur in at least two distinct nodes become temporaries, each saving (occurrences - 1)
// operations; the operation count decides, so a round that saves nothing ends the pass.
class PairFactoring {
 public:
  explicit PairFactoring(Kernel& k, std::string prefix = "") : k_(k), prefix_(std::move(prefix)) {}

  void run(int max_rounds) {
    for (int round = 0; round < max_rounds; ++round) {
      if (!one_round(true) & !one_round(false)) break;
    }
  }

 private:
  using Pair = std::pair<ex, ex>;
  struct PairHash {
    size_t operator()(const Pair& p) const { return p.first.gethash() * 31u + p.second.gethash(); }
  };
  struct PairEq {
    bool operator()(const Pair& a, const Pair& b) const {
      return a.first.is_equal(b.first) && a.second.is_equal(b.second);
    }
  };

  static std::vector<ex> parts(const ex& e, bool products) {
    std::vector<ex> v;
    for (size_t i = 0; i < e.nops(); ++i)
      if (!(products && node_kind(e.op(i)) == Node::numeric)) v.push_back(e.op(i));
    if (!products && node_kind(v.back()) == Node::numeric) v.pop_back();  // the constant of a sum
    return v;
  }

  void collect(const ex& e, bool products, ExSet& seen, std::unordered_map<Pair, int, PairHash, PairEq>& count) {
    if (is_leaf(e) || !seen.insert(e).second) return;
    for (size_t i = 0; i < e.nops(); ++i) collect(e.op(i), products, seen, count);
    if (products ? node_kind(e) != Node::mul : node_kind(e) != Node::add) return;
    auto v = parts(e, products);
    if (v.size() > 12) return;  // pairs of long nodes cost more to count than they save
    std::sort(v.begin(), v.end(), ex_is_less());
    for (size_t i = 0; i < v.size(); ++i)
      for (size_t j = i + 1; j < v.size(); ++j) ++count[{v[i], v[j]}];
  }

  ex replace(const ex& e, bool products, ExMap& memo) {
    if (is_leaf(e)) return e;
    if (auto it = memo.find(e); it != memo.end()) return it->second;
    exvector ops;
    ops.reserve(e.nops());
    bool same = true;  // no operand rewritten: e itself (rebuilding it would give an equal node, slowly)
    for (size_t i = 0; i < e.nops(); ++i) {
      ops.push_back(replace(e.op(i), products, memo));
      same = same && ops.back().is_equal(e.op(i));  // by value: a sum's terms are rebuilt by op()
    }
    ex r = same ? e : with_operands(e, ops);
    if (products ? node_kind(r) == Node::mul : node_kind(r) == Node::add) r = apply_chosen(r, products);
    memo.emplace(e, r);
    return r;
  }

  // The chosen pairs are disjoint, so each operand belongs to at most one: a pair applies to a
  // node when both its operands are among the node's (looked up by operand, not by scanning the
  // chosen pairs, which would make the pass quadratic in the kernel).
  ex apply_chosen(const ex& r, bool products) {
    std::vector<std::pair<size_t, size_t>> hit;  // (chosen pair, operand index of r)
    for (size_t i = 0; i < r.nops(); ++i)
      if (auto it = member_.find(r.op(i)); it != member_.end()) hit.push_back({it->second, i});
    if (hit.size() < 2) return r;
    std::sort(hit.begin(), hit.end());
    std::vector<bool> drop(r.nops(), false);
    exvector rest;
    for (size_t h = 0; h + 1 < hit.size(); ++h) {
      if (hit[h].first != hit[h + 1].first) continue;
      drop[hit[h].second] = drop[hit[h + 1].second] = true;
      rest.push_back(chosen_[hit[h].first].second);
      ++h;
    }
    if (rest.empty()) return r;
    for (size_t i = 0; i < r.nops(); ++i)
      if (!drop[i]) rest.push_back(r.op(i));
    return products ? ex(mul(rest)) : ex(add(rest));
  }

  // 1 + the index in the body of the last temporary e reads (0: none), memoized over the DAG.
  size_t last_use(const ex& e, const std::unordered_map<ex, size_t, std::hash<ex>, ex_is_equal>& position,
                  std::unordered_map<ex, size_t, std::hash<ex>, ex_is_equal>& memo) {
    if (node_kind(e) == Node::symbol) {
      auto it = position.find(e);
      return it == position.end() ? 0 : it->second;
    }
    if (is_leaf(e)) return 0;
    if (auto it = memo.find(e); it != memo.end()) return it->second;
    size_t at = 0;
    for (size_t i = 0; i < e.nops(); ++i) at = std::max(at, last_use(e.op(i), position, memo));
    memo.emplace(e, at);
    return at;
  }

  bool one_round(bool products) {
    std::unordered_map<Pair, int, PairHash, PairEq> count;
    ExSet seen;
    for (const auto& a : k_.body) collect(a.rhs, products, seen, count);
    for (const auto& o : k_.outputs) collect(o, products, seen, count);
    std::vector<std::pair<int, Pair>> best;
    for (const auto& [p, c] : count)
      if (c >= 2) best.push_back({c, p});
    if (best.empty()) return false;
    std::sort(best.begin(), best.end(), [](const auto& x, const auto& y) {
      if (x.first != y.first) return x.first > y.first;
      return ex_is_less()(x.second.first, y.second.first) ||
             (x.second.first.is_equal(y.second.first) && ex_is_less()(x.second.second, y.second.second));
    });
    // Disjoint pairs only in one round, so each node is rewritten consistently.
    ExSet taken;
    chosen_.clear();
    member_.clear();
    // where each temporary is defined (1 + its index in the body), and last_use's memo
    std::unordered_map<ex, size_t, std::hash<ex>, ex_is_equal> position, last;
    for (size_t i = 0; i < k_.body.size(); ++i) position[k_.body[i].lhs] = i + 1;
    std::vector<std::pair<size_t, Assignment>> inserts;
    for (const auto& [c, p] : best) {
      if (taken.count(p.first) || taken.count(p.second)) continue;
      taken.insert(p.first);
      taken.insert(p.second);
      symbol t(fmt::format("{}p{}_", prefix_, counter_++));
      member_.emplace(p.first, chosen_.size());
      member_.emplace(p.second, chosen_.size());
      chosen_.push_back({p, t});
      size_t at = std::max(last_use(p.first, position, last), last_use(p.second, position, last));
      inserts.push_back({at, {t, products ? p.first * p.second : p.first + p.second}});
    }
    ExMap memo;
    // The operation count decides; only the rewritten expressions are counted again.
    std::vector<Assignment> body;
    std::vector<int> body_ops;
    std::stable_sort(inserts.begin(), inserts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    size_t next = 0;
    for (size_t i = 0; i <= k_.body.size(); ++i) {
      for (; next < inserts.size() && inserts[next].first == i; ++next) {
        body_ops.push_back(count_ops(inserts[next].second.rhs));
        body.push_back(std::move(inserts[next].second));
      }
      if (i == k_.body.size()) break;
      ex r = replace(k_.body[i].rhs, products, memo);
      body_ops.push_back(r.is_equal(k_.body[i].rhs) ? body_ops_[i] : count_ops(r));
      body.push_back({k_.body[i].lhs, r});
    }
    std::vector<ex> outputs;
    std::vector<int> out_ops;
    for (size_t i = 0; i < k_.outputs.size(); ++i) {
      outputs.push_back(replace(k_.outputs[i], products, memo));
      out_ops.push_back(outputs.back().is_equal(k_.outputs[i]) ? out_ops_[i] : count_ops(outputs.back()));
    }
    int after = 0;
    for (int c : body_ops) after += c;
    for (int c : out_ops) after += c;
    if (after >= k_.ops) return false;  // no saving: the kernel stays as it was
    k_.body = std::move(body);
    k_.outputs = std::move(outputs);
    body_ops_ = std::move(body_ops);
    out_ops_ = std::move(out_ops);
    k_.ops = after;
    return true;
  }

 public:
  void start() {
    body_ops_.clear();
    out_ops_.clear();
    for (const auto& a : k_.body) body_ops_.push_back(count_ops(a.rhs));
    for (const auto& o : k_.outputs) out_ops_.push_back(count_ops(o));
  }

 private:
  Kernel& k_;
  std::vector<std::pair<Pair, symbol>> chosen_;
  std::unordered_map<ex, size_t, std::hash<ex>, ex_is_equal> member_;  // operand -> its chosen pair
  std::vector<int> body_ops_, out_ops_;  // count_ops of each assignment and output
  std::string prefix_;
  int counter_ = 0;
};

}  // namespace

size_t dag_size(const std::vector<ex>& exprs) {
  ExSet seen;
  for (const auto& e : exprs) dag_nodes(e, seen);
  return seen.size();
}

namespace {
// The kernel of `outputs` in which the symbols of `computed` are inputs (defined before it):
// dead-step elimination stops at them, and the temporaries are named prefix + s0_, ...
Kernel cse_kernel(const std::string& name, const std::vector<ex>& outputs,
                  const std::vector<Assignment>& steps, bool factor_pairs, const ExSet& computed,
                  const std::string& prefix) {
  // Dead-step elimination: keep the steps the outputs reach.
  ExSet needed, seen;
  std::unordered_set<std::string> names;
  for (const auto& o : outputs) collect_symbols(o, seen, names, needed);
  std::vector<const Assignment*> live;
  for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
    if (!needed.count(it->lhs) || computed.count(it->lhs)) continue;
    live.push_back(&*it);
    collect_symbols(it->rhs, seen, names, needed);
  }
  std::reverse(live.begin(), live.end());

  Cse cse(prefix);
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
  if (factor_pairs) {
    PairFactoring pf(k, prefix);
    pf.start();
    pf.run(k.ops < 20000 ? 8 : 3);
  }
  return k;
}
}  // namespace

Kernel build_kernel(const std::string& name, const std::vector<ex>& outputs,
                    const std::vector<Assignment>& steps, bool factor_pairs) {
  return cse_kernel(name, outputs, steps, factor_pairs, {}, "");
}

Kernel extend_kernel(const std::string& name, const Kernel& base, const std::vector<ex>& base_outputs,
                     const std::vector<ex>& outputs, const std::vector<Assignment>& steps,
                     bool factor_pairs) {
  ExSet computed;
  for (const auto& a : base.body) computed.insert(a.lhs);
  Kernel own = cse_kernel(name, outputs, steps, factor_pairs, computed, name.substr(0, 1) + "_");
  Kernel k;
  k.name = name;
  k.outputs = base_outputs;
  k.outputs.insert(k.outputs.end(), own.outputs.begin(), own.outputs.end());
  // base's temporaries that these outputs reach (the rest would be dead code here), in base's order;
  // by name (a kernel's temporaries, steps and leaves have distinct names)
  std::unordered_set<std::string> needed;
  ExSet seen;
  const auto reach = [&](const ex& e) { symbol_names(e, seen, needed); };
  for (const auto& o : k.outputs) reach(o);
  for (auto it = own.body.rbegin(); it != own.body.rend(); ++it)
    if (needed.count(it->lhs.get_name())) reach(it->rhs);
  std::vector<bool> live(base.body.size(), false);
  for (size_t i = base.body.size(); i-- > 0;)
    if (needed.count(base.body[i].lhs.get_name())) {
      live[i] = true;
      reach(base.body[i].rhs);
    }
  for (size_t i = 0; i < base.body.size(); ++i)
    if (live[i]) k.body.push_back(base.body[i]);
  k.base = base.name;
  k.base_body = k.body.size();
  k.body.insert(k.body.end(), own.body.begin(), own.body.end());
  for (const auto& a : k.body) k.ops += count_ops(a.rhs);
  for (const auto& o : k.outputs) k.ops += count_ops(o);
  return k;
}

}  // namespace maggi

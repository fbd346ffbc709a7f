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


// Common pairs of factors (terms) across products (sums): GiNaC's flat n-ary nodes hide a*b
// shared by a*b*c and a*b*d, which node-level CSE cannot see. Greedy, in rounds: the pairs that
// occur in at least two distinct nodes become temporaries, each saving (occurrences - 1)
// operations; the operation count decides, so a round that saves nothing ends the pass.
class PairFactoring {
 public:
  explicit PairFactoring(Kernel& k) : k_(k) {}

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
      if (!(products && is_a<numeric>(e.op(i)))) v.push_back(e.op(i));
    if (!products && is_a<numeric>(v.back())) v.pop_back();  // the constant of a sum
    return v;
  }

  void collect(const ex& e, bool products, ExSet& seen, std::unordered_map<Pair, int, PairHash, PairEq>& count) {
    if (is_leaf(e) || !seen.insert(e).second) return;
    for (size_t i = 0; i < e.nops(); ++i) collect(e.op(i), products, seen, count);
    if (products ? !is_a<mul>(e) : !is_a<add>(e)) return;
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
    for (size_t i = 0; i < e.nops(); ++i) ops.push_back(replace(e.op(i), products, memo));
    ex r;
    if (is_a<add>(e)) r = add(ops);
    else if (is_a<mul>(e)) r = mul(ops);
    else if (is_a<GiNaC::power>(e)) r = pow(ops[0], ops[1]);
    else {
      struct Same : map_function {
        ex operator()(const ex& x) override { return x; }
      } same;
      r = e.nops() == 1 ? e.subs(e.op(0) == ops[0]) : e.map(same);
    }
    if (products ? is_a<mul>(r) : is_a<add>(r)) {
      for (const auto& [pair, sym] : chosen_) {
        ExSet have;
        for (size_t i = 0; i < r.nops(); ++i) have.insert(r.op(i));
        if (!have.count(pair.first) || !have.count(pair.second)) continue;
        exvector rest;
        bool used_a = false, used_b = false;
        for (size_t i = 0; i < r.nops(); ++i) {
          const ex& x = r.op(i);
          if (!used_a && x.is_equal(pair.first)) used_a = true;
          else if (!used_b && x.is_equal(pair.second)) used_b = true;
          else rest.push_back(x);
        }
        rest.push_back(sym);
        r = products ? ex(mul(rest)) : ex(add(rest));
        if (products ? !is_a<mul>(r) : !is_a<add>(r)) break;
      }
    }
    memo.emplace(e, r);
    return r;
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
    std::unordered_map<ex, size_t, std::hash<ex>, ex_is_equal> position;  // where each temporary is defined
    for (size_t i = 0; i < k_.body.size(); ++i) position[k_.body[i].lhs] = i + 1;
    std::vector<std::pair<size_t, Assignment>> inserts;
    for (const auto& [c, p] : best) {
      if (taken.count(p.first) || taken.count(p.second)) continue;
      taken.insert(p.first);
      taken.insert(p.second);
      symbol t(fmt::format("p{}_", counter_++));
      chosen_.push_back({p, t});
      size_t at = 0;
      ExSet syms, seen2;
      for (const ex& side : {p.first, p.second}) gather(side, seen2, syms);
      for (const auto& sy : syms)
        if (auto it = position.find(sy); it != position.end()) at = std::max(at, it->second);
      inserts.push_back({at, {t, products ? p.first * p.second : p.first + p.second}});
    }
    ExMap memo;
    std::vector<Assignment> body;
    std::stable_sort(inserts.begin(), inserts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    size_t next = 0;
    for (size_t i = 0; i <= k_.body.size(); ++i) {
      while (next < inserts.size() && inserts[next].first == i) body.push_back(inserts[next++].second);
      if (i < k_.body.size()) body.push_back({k_.body[i].lhs, replace(k_.body[i].rhs, products, memo)});
    }
    for (auto& o : k_.outputs) o = replace(o, products, memo);
    int before = k_.ops, after = 0;
    for (const auto& a : body) after += count_ops(a.rhs);
    for (const auto& o : k_.outputs) after += count_ops(o);
    if (after >= before) {
      // no saving: undo (the outputs were rewritten in place)
      k_.outputs = saved_outputs_;
      return false;
    }
    k_.body = std::move(body);
    k_.ops = after;
    saved_outputs_ = k_.outputs;
    return true;
  }

  static void gather(const ex& e, ExSet& seen, ExSet& out) {
    if (is_a<symbol>(e)) {
      out.insert(e);
      return;
    }
    if (is_leaf(e) || !seen.insert(e).second) return;
    for (size_t i = 0; i < e.nops(); ++i) gather(e.op(i), seen, out);
  }

 public:
  void start() { saved_outputs_ = k_.outputs; }

 private:
  Kernel& k_;
  std::vector<std::pair<Pair, symbol>> chosen_;
  std::vector<ex> saved_outputs_;
  int counter_ = 0;
};

}  // namespace

size_t dag_size(const std::vector<ex>& exprs) {
  ExSet seen;
  for (const auto& e : exprs) dag_nodes(e, seen);
  return seen.size();
}

Kernel build_kernel(const std::string& name, const std::vector<ex>& outputs, const std::vector<Assignment>& steps,
                    bool factor_pairs) {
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
  if (factor_pairs) {
    PairFactoring pf(k);
    pf.start();
    pf.run(k.ops < 20000 ? 8 : 3);
  }
  return k;
}

}  // namespace maggi

// The tape printer: a visitor over the kernels' GiNaC expressions like CppPrinter, writing
// instructions instead of text. It follows CppPrinter's shapes (term order of sums, numerator and
// denominator of products, x*x*x for small powers of names, std::pow otherwise) so that the
// evaluator rounds where the compiled header rounds, up to the compiler's own choices.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "emit/detail/print_common.hpp"
#include "emit/emit.hpp"
#include "emit/printers.hpp"
#include "emit/tape.hpp"

namespace maggi {

using namespace GiNaC;

namespace {

using ExMap = std::unordered_map<ex, std::int32_t, std::hash<ex>, ex_is_equal>;

class Lowering {
 public:
  Lowering(tape::Program& pr, const ExMap& leaves) : pr_(pr), leaves_(leaves) {}

  void body(const std::vector<Assignment>& body) {
    for (const auto& a : body) temps_[a.lhs] = lower(a.rhs);
  }
  std::int32_t lower(const ex& e) {
    if (auto it = memo_.find(e); it != memo_.end()) return it->second;
    const std::int32_t r = build(e);
    memo_.emplace(e, r);
    return r;
  }

 private:
  std::int32_t emit(tape::Op op, std::int32_t a = 0, std::int32_t b = 0) {
    pr_.code.push_back({op, a, b});
    if (op > tape::Op::constant) ++pr_.ops;
    return std::int32_t(pr_.code.size() - 1);
  }
  std::int32_t constant(long double v) {
    pr_.constants.push_back(v);
    return emit(tape::Op::constant, std::int32_t(pr_.constants.size() - 1));
  }
  std::int32_t integer(const numeric& x) {
    if (abs(x) > numeric("9007199254740992"))
      throw std::invalid_argument("integer too large to evaluate exactly");
    return constant(static_cast<long double>(x.to_double()));
  }
  std::int32_t number(const numeric& x) {
    if (x.is_integer()) return integer(x);
    if (x.is_rational()) return emit(tape::Op::div, integer(x.numer()), integer(x.denom()));
    if (x.is_real()) return constant(static_cast<long double>(x.to_double()));
    throw std::invalid_argument("cannot evaluate a complex number");
  }
  std::int32_t power(const ex& base, const numeric& expo) {
    if (expo.is_integer() && expo.is_positive()) {
      const int n = expo.to_int();
      if (n == 1) return lower(base);
      const std::int32_t b = lower(base);
      if (is_a<symbol>(base) && n <= 4) {
        std::int32_t r = b;
        for (int i = 1; i < n; ++i) r = emit(tape::Op::mul, r, b);
        return r;
      }
      return emit(tape::Op::powi, b, n);
    }
    if (expo == numeric(1, 2)) return emit(tape::Op::sqrt, lower(base));
    if (expo.is_negative()) return emit(tape::Op::div, integer(1), power(base, -expo));
    return emit(tape::Op::pow, lower(base), number(expo));
  }
  std::int32_t product(const ex& e) {
    numeric coeff = 1;
    std::vector<std::int32_t> num, den;
    for (size_t i = 0; i < e.nops(); ++i) {
      const ex& f = e.op(i);
      if (is_a<numeric>(f))
        coeff *= ex_to<numeric>(f);
      else if (is_a<GiNaC::power>(f) && is_a<numeric>(f.op(1)) && ex_to<numeric>(f.op(1)).is_negative())
        den.push_back(power(f.op(0), -ex_to<numeric>(f.op(1))));
      else
        num.push_back(lower(f));
    }
    const bool neg = coeff.is_negative();
    const numeric c = abs(coeff);
    if (c.numer() != 1 || num.empty()) num.insert(num.begin(), integer(c.numer()));
    std::int32_t r = num[0];
    for (size_t i = 1; i < num.size(); ++i) r = emit(tape::Op::mul, r, num[i]);
    if (c.denom() != 1) den.insert(den.begin(), integer(c.denom()));
    if (!den.empty()) {
      std::int32_t d = den[0];
      for (size_t i = 1; i < den.size(); ++i) d = emit(tape::Op::mul, d, den[i]);
      r = emit(tape::Op::div, r, d);
    }
    return neg ? emit(tape::Op::neg, r) : r;
  }
  std::int32_t sum(const ex& e) {
    // the printer's order: the first positive term first (detail::print_sum)
    std::vector<ex> terms(e.begin(), e.end());
    auto first =
        std::find_if(terms.begin(), terms.end(), [](const ex& x) { return !detail::negative_term(x); });
    if (first != terms.end()) std::rotate(terms.begin(), first, first + 1);
    std::int32_t r = -1;
    for (const auto& term : terms) {
      const bool minus = detail::negative_term(term);
      const std::int32_t v = lower(minus ? -term : term);
      if (r < 0)
        r = minus ? emit(tape::Op::neg, v) : v;
      else
        r = emit(minus ? tape::Op::sub : tape::Op::add, r, v);
    }
    return r;
  }
  std::int32_t build(const ex& e) {
    if (is_a<numeric>(e)) return number(ex_to<numeric>(e));
    if (is_a<symbol>(e)) {
      if (auto it = temps_.find(e); it != temps_.end()) return it->second;
      auto it = leaves_.find(e);
      if (it == leaves_.end())
        throw std::invalid_argument("no tape slot for symbol " + ex_to<symbol>(e).get_name());
      // leaves_ encodes (op << 24) | index
      return emit(tape::Op(it->second >> 24), it->second & 0xffffff);
    }
    if (is_a<GiNaC::constant>(e)) {
      if (e.is_equal(Pi)) return constant(3.141592653589793238462643383279502884L);
      throw std::invalid_argument("cannot evaluate constant");
    }
    if (is_a<add>(e)) return sum(e);
    if (is_a<mul>(e)) return product(e);
    if (is_a<GiNaC::power>(e)) {
      if (!is_a<numeric>(e.op(1))) throw std::invalid_argument("symbolic exponents are not supported");
      return power(e.op(0), ex_to<numeric>(e.op(1)));
    }
    if (is_a<function>(e) && e.nops() == 1) {
      static const std::map<std::string, tape::Op> fns = {{"sin", tape::Op::sin},
                                                          {"cos", tape::Op::cos},
                                                          {"tan", tape::Op::tan},
                                                          {"exp", tape::Op::exp},
                                                          {"log", tape::Op::log}};
      auto it = fns.find(ex_to<function>(e).get_name());
      if (it != fns.end()) return emit(it->second, lower(e.op(0)));
      throw std::invalid_argument("cannot evaluate function " + ex_to<function>(e).get_name());
    }
    throw std::invalid_argument("cannot evaluate expression node");
  }

  tape::Program& pr_;
  const ExMap& leaves_;
  ExMap memo_, temps_;
};

tape::Program lower_kernel(const Kernel& k, bool present, const ExMap& leaves) {
  tape::Program pr;
  pr.present = present;
  if (!present) return pr;
  Lowering low(pr, leaves);
  low.body(k.body);
  for (const auto& o : k.outputs) pr.outputs.push_back(low.lower(o));
  return pr;
}

bool off_diagonal_zero(const Kernel& k, int kk) {
  size_t idx = 0;
  for (int a = 0; a < kk; ++a)
    for (int b = 0; b <= a; ++b, ++idx)
      if (a != b && !k.outputs.at(idx).is_zero()) return false;
  return true;
}

// The leaves a tape loads: (op << 24) | index for x (q, then the speeds), p, u and t.
ExMap tape_leaves(const ModelSpec& spec, const MaggiSystem& sys) {
  ExMap leaves;
  const auto slot = [](tape::Op op, int i) { return std::int32_t((int(op) << 24) | i); };
  for (int i = 0; i < sys.n; ++i) leaves[sys.q[i]] = slot(tape::Op::x, i);
  for (int b = 0; b < sys.k; ++b) leaves[sys.w[b]] = slot(tape::Op::x, sys.n + b);
  for (size_t i = 0; i < spec.parameters.size(); ++i)
    leaves[spec.parameters[i].sym] = slot(tape::Op::p, int(i));
  for (size_t i = 0; i < spec.inputs.size(); ++i) leaves[spec.inputs[i].sym] = slot(tape::Op::u, int(i));
  leaves[sys.t] = slot(tape::Op::t, 0);
  return leaves;
}

}  // namespace

tape::Tape emit_tape(const ModelSpec& spec, const MaggiSystem& sys, const KernelSet& ks) {
  tape::Tape tp;
  tp.name = spec.name;
  tp.formulation_kind = sys.formulation == Formulation::null_space ? "null_space"
                        : sys.hadamard                             ? "hadamard"
                                                                   : "maggi";
  tp.n = sys.n, tp.m = sys.m, tp.k = sys.k;
  for (const auto& c : spec.coordinates) tp.state_names.push_back(c.name);
  for (const auto& w : sys.speed_names) tp.state_names.push_back(w);
  for (const auto& p : spec.parameters) {
    tp.parameter_names.push_back(p.name);
    tp.parameter_defaults.push_back(p.default_value);
  }
  for (const auto& u : spec.inputs) tp.input_names.push_back(u.name);
  for (int j = 0; j < sys.m; ++j) tp.reaction_names.push_back(reaction_name(sys, j));
  tp.holonomic_rows = sys.holonomic_rows;
  const CppPrinter cpp([](const symbol& s) { return s.get_name(); });
  for (const auto& p : sys.singular)
    tp.pivot_names.push_back(fmt::format("{} ({})", cpp.print(p.expression), p.what));

  const ExMap leaves = tape_leaves(spec, sys);
  const bool maggi = sys.formulation != Formulation::null_space;
  tp.rhs = lower_kernel(ks.rhs, true, leaves);
  if (maggi && sys.k > 0) {
    Kernel mass = ks.rhs;
    mass.outputs.erase(mass.outputs.begin(), mass.outputs.begin() + sys.n);
    tp.rhs.diagonal_mass = off_diagonal_zero(mass, sys.k);
  }
  tp.reactions = lower_kernel(ks.reactions, ks.outputs.reactions, leaves);
  if (maggi && sys.k > 0 && ks.outputs.reactions && sys.m > 0)
    tp.reactions.diagonal_mass = off_diagonal_zero(ks.reactions, sys.k);
  tp.kinematics = lower_kernel(ks.kinematics, true, leaves);
  tp.kinetic_energy = lower_kernel(ks.kinetic_energy, ks.outputs.energy, leaves);
  tp.potential_energy = lower_kernel(ks.potential_energy, ks.outputs.energy, leaves);
  tp.constraint_residuals = lower_kernel(ks.constraint_residuals, ks.outputs.residuals, leaves);
  tp.position_residuals = lower_kernel(ks.position_residuals, ks.outputs.residuals, leaves);
  tp.constraint_matrix = lower_kernel(ks.constraint_matrix, true, leaves);
  tp.pivots = lower_kernel(ks.pivots, true, leaves);
  return tp;
}

tape::Program emit_rhs_program(const ModelSpec& spec, const MaggiSystem& sys, const KernelSet& ks) {
  return lower_kernel(ks.rhs, true, tape_leaves(spec, sys));
}

}  // namespace maggi

namespace maggi::tape {

namespace {

const char* const kPrograms[] = {"rhs",
                                 "reactions",
                                 "kinematics",
                                 "kinetic_energy",
                                 "potential_energy",
                                 "constraint_residuals",
                                 "position_residuals",
                                 "constraint_matrix",
                                 "pivots"};

template <class T>
auto programs(T& tp) {
  return std::array{&tp.rhs,
                    &tp.reactions,
                    &tp.kinematics,
                    &tp.kinetic_energy,
                    &tp.potential_energy,
                    &tp.constraint_residuals,
                    &tp.position_residuals,
                    &tp.constraint_matrix,
                    &tp.pivots};
}

void put_list(std::string& s, const char* key, const std::vector<std::string>& v) {
  s += fmt::format("{} {}\n", key, v.size());
  for (const auto& x : v) s += x + "\n";
}

std::string hexfloat(long double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%La", v);
  return buf;
}

}  // namespace

Slots allocate_slots(const Program& pr) {
  const std::int32_t size = std::int32_t(pr.code.size());
  // the last instruction that reads each register (outputs: past the end, so they survive the run)
  std::vector<std::int32_t> last(pr.code.size(), -1);
  for (std::int32_t i = 0; i < size; ++i) {
    const Instr& in = pr.code[std::size_t(i)];
    const int k = register_operands(in.op);
    if (k >= 1) last[std::size_t(in.a)] = i;
    if (k == 2) last[std::size_t(in.b)] = i;
  }
  for (std::int32_t o : pr.outputs) last[std::size_t(o)] = size;
  Slots s;
  s.slot.assign(pr.code.size(), -1);
  std::vector<std::int32_t> free;  // LIFO: a slot just freed is the one most likely still in cache
  for (std::int32_t i = 0; i < size; ++i) {
    const Instr& in = pr.code[std::size_t(i)];
    const int k = register_operands(in.op);
    // operands whose last reader is this instruction free their slots before it writes: the
    // evaluator reads r[a], r[b] before it stores r[dst], so dst may be one of them
    if (k >= 1 && last[std::size_t(in.a)] == i) free.push_back(s.slot[std::size_t(in.a)]);
    if (k == 2 && in.b != in.a && last[std::size_t(in.b)] == i) free.push_back(s.slot[std::size_t(in.b)]);
    std::int32_t r;
    if (free.empty()) {
      r = s.count++;
    } else {
      r = free.back();
      free.pop_back();
    }
    s.slot[std::size_t(i)] = r;
    if (last[std::size_t(i)] < 0) free.push_back(r);  // never read (an unused load): free again at once
  }
  return s;
}

std::string serialize(const Tape& tp) {
  std::string s = fmt::format("maggi-tape {}\nname {}\nformulation {}\nsizes {} {} {}\n", kTapeVersion,
                              tp.name, tp.formulation_kind, tp.n, tp.m, tp.k);
  put_list(s, "state_names", tp.state_names);
  put_list(s, "parameter_names", tp.parameter_names);
  put_list(s, "input_names", tp.input_names);
  put_list(s, "reaction_names", tp.reaction_names);
  put_list(s, "pivot_names", tp.pivot_names);
  s += fmt::format("parameter_defaults {}\n", tp.parameter_defaults.size());
  for (double d : tp.parameter_defaults) s += hexfloat(d) + "\n";
  s += fmt::format("holonomic_rows {}\n", tp.holonomic_rows.size());
  for (int r : tp.holonomic_rows) s += std::to_string(r) + "\n";
  const auto ps = programs(tp);
  for (size_t i = 0; i < ps.size(); ++i) {
    const Program& p = *ps[i];
    s += fmt::format("program {} {} {} {} {} {}\n", kPrograms[i], int(p.present), int(p.diagonal_mass),
                     p.code.size(), p.constants.size(), p.outputs.size());
    for (const auto& in : p.code) s += fmt::format("{} {} {}\n", int(in.op), in.a, in.b);
    for (long double c : p.constants) s += hexfloat(c) + "\n";
    for (auto o : p.outputs) s += std::to_string(o) + "\n";
  }
  s += "end\n";
  return s;
}

std::optional<Tape> parse_tape(const std::string& text, std::string* error) {
  std::istringstream in(text);
  Tape tp;
  const auto fail = [&](const std::string& why) -> std::optional<Tape> {
    if (error) *error = "not a maggi-gen tape (" + why + ")";
    return std::nullopt;
  };
  std::string key;
  int version = 0;
  if (!(in >> key >> version) || key != "maggi-tape") return fail("no maggi-tape header line");
  if (version != kTapeVersion) return fail(fmt::format("version {}, expected {}", version, kTapeVersion));
  if (!(in >> key >> tp.name) || key != "name") return fail("no name");
  if (!(in >> key >> tp.formulation_kind) || key != "formulation") return fail("no formulation");
  if (!(in >> key >> tp.n >> tp.m >> tp.k) || key != "sizes" || tp.n < 0 || tp.m < 0 || tp.k < 0 ||
      tp.n > 100000 || tp.k > 100000)
    return fail("no sizes");
  const auto list = [&](const char* want, std::vector<std::string>& out) {
    size_t count = 0;
    if (!(in >> key >> count) || key != want || count > 1000000) return false;
    std::string line;
    std::getline(in, line);
    for (size_t i = 0; i < count; ++i) {
      if (!std::getline(in, line)) return false;
      out.push_back(line);
    }
    return true;
  };
  if (!list("state_names", tp.state_names) || !list("parameter_names", tp.parameter_names) ||
      !list("input_names", tp.input_names) || !list("reaction_names", tp.reaction_names) ||
      !list("pivot_names", tp.pivot_names))
    return fail("bad name lists");
  std::vector<std::string> words;
  if (!list("parameter_defaults", words) || words.size() != tp.parameter_names.size())
    return fail("bad defaults");
  for (const auto& w : words) tp.parameter_defaults.push_back(double(std::strtold(w.c_str(), nullptr)));
  words.clear();
  if (!list("holonomic_rows", words)) return fail("bad holonomic rows");
  for (const auto& w : words) tp.holonomic_rows.push_back(std::atoi(w.c_str()));
  if (int(tp.state_names.size()) != tp.n_state() || int(tp.reaction_names.size()) != tp.m)
    return fail("names do not match the sizes");
  const auto ps = programs(tp);
  for (size_t i = 0; i < ps.size(); ++i) {
    Program& p = *ps[i];
    int present = 0, diagonal = 0;
    size_t nc = 0, nk = 0, no = 0;
    std::string pname;
    if (!(in >> key >> pname >> present >> diagonal >> nc >> nk >> no) || key != "program" ||
        pname != kPrograms[i] || nc > 100000000 || nk > nc || no > 100000000)
      return fail(fmt::format("bad program header for {}", kPrograms[i]));
    p.present = present != 0, p.diagonal_mass = diagonal != 0;
    p.code.resize(nc);
    p.constants.resize(nk);
    p.outputs.resize(no);
    const long ns = tp.n_state(), np = long(tp.parameter_names.size()), nu = long(tp.input_names.size());
    for (size_t r = 0; r < nc; ++r) {
      int op = 0;
      long a = 0, b = 0;
      if (!(in >> op >> a >> b) || op < 0 || op > int(Op::log)) return fail("bad instruction");
      const Op o = Op(op);
      const long reg = long(r);
      bool ok = true;
      switch (o) {
        case Op::x:
          ok = a >= 0 && a < ns;
          break;
        case Op::p:
          ok = a >= 0 && a < np;
          break;
        case Op::u:
          ok = a >= 0 && a < nu;
          break;
        case Op::t:
          break;
        case Op::constant:
          ok = a >= 0 && a < long(nk);
          break;
        default:  // the operations: their registers written before them
          ok = a >= 0 && a < reg && (register_operands(o) < 2 || (b >= 0 && b < reg));
          break;
      }
      if (!ok) return fail(fmt::format("instruction {} of {} refers outside the tape", r, kPrograms[i]));
      p.code[r] = {o, std::int32_t(a), std::int32_t(b)};
      if (o > Op::constant) ++p.ops;
    }
    for (auto& c : p.constants) {
      std::string w;
      if (!(in >> w)) return fail("bad constant");
      char* end = nullptr;
      c = std::strtold(w.c_str(), &end);
      if (end == w.c_str()) return fail("bad constant");
    }
    for (auto& o : p.outputs) {
      long r = 0;
      if (!(in >> r) || r < 0 || r >= long(nc)) return fail("bad output register");
      o = std::int32_t(r);
    }
  }
  if (!(in >> key) || key != "end") return fail("truncated (no end line)");
  return tp;
}

}  // namespace maggi::tape

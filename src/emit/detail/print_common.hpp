// Pieces both printers share: precedence levels, sign of a term, numbers as text.
#pragma once
#include <ginac/ginac.h>

#include <algorithm>
#include <sstream>
#include <vector>
#include <string>

namespace maggi::detail {

// Precedence of what a printed string is: 0 sum, 1 product, 2 atom.
inline constexpr int kSum = 0, kProduct = 1, kAtom = 2;

inline bool negative_term(const GiNaC::ex& e) {
  using namespace GiNaC;
  if (is_a<numeric>(e)) return ex_to<numeric>(e).is_negative();
  if (is_a<mul>(e)) {
    const ex& c = e.op(e.nops() - 1);
    return is_a<numeric>(c) && ex_to<numeric>(c).is_negative();
  }
  return false;
}

inline std::string num_str(const GiNaC::numeric& x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

// A sum, positive term first (x - y rather than -y + x), otherwise in GiNaC's order;
// print(term, precedence) prints one term.
template <class Print>
std::string print_sum(const GiNaC::ex& e, Print&& print) {
  std::vector<GiNaC::ex> terms(e.begin(), e.end());
  auto first_pos = std::find_if(terms.begin(), terms.end(), [](const GiNaC::ex& x) { return !negative_term(x); });
  if (first_pos != terms.end()) std::rotate(terms.begin(), first_pos, first_pos + 1);
  std::string s;
  for (size_t i = 0; i < terms.size(); ++i) {
    if (negative_term(terms[i])) s += (i ? " - " : "-") + print(-terms[i], kProduct);
    else s += (i ? " + " : "") + print(terms[i], kSum);
  }
  return s;
}

}  // namespace maggi::detail

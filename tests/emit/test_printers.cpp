// Printers node by node, with exact strings; both printers side by side.
#include <catch2/catch.hpp>

#include "emit/printers.hpp"
#include "emit/templates.hpp"

using namespace GiNaC;

namespace {
// Symbols in a fixed creation order so GiNaC's term order is reproducible.
struct Syms {
  symbol x{"x"}, y{"y"}, z{"z"}, phi{"phi"}, unnamed{"unnamed"};
};
Syms& S() {
  static Syms s;
  return s;
}
std::string cpp(const ex& e) {
  maggi::CppPrinter p([](const symbol& s) { return s.get_name() == "unnamed" ? std::string() : s.get_name(); });
  return p.print(e);
}
std::string tex(const ex& e) {
  maggi::LatexPrinter p([](const symbol& s) { return maggi::tex_name(s.get_name()); });
  return p.print(e);
}
}  // namespace

TEST_CASE("C++ printer: leaves", "[emit][printer]") {
  auto& s = S();
  CHECK(cpp(s.x) == "x");
  CHECK(cpp(3) == "Scalar(3)");
  CHECK(cpp(-3) == "Scalar(-3)");
  CHECK(cpp(numeric(1, 3)) == "Scalar(1)/Scalar(3)");
  CHECK(cpp(Pi) == "Scalar(3.141592653589793238462643383279502884L)");
}

// [term_order]: the expected strings are in GiNaC's canonical order, which follows the addresses of
// type_info objects; the test main fixes the layout (ASLR off), but an ASan build lays memory out
// differently, so scripts/sanitize.sh leaves these cases to the normal build.
TEST_CASE("C++ printer: sums, products, quotients", "[emit][printer][term_order]") {
  auto& s = S();
  CHECK(cpp(s.x + s.y) == "x + y");
  CHECK(cpp(s.x - s.y) == "x - y");
  CHECK(cpp(s.x * s.y) == "x*y");
  CHECK(cpp(2 * s.x) == "Scalar(2)*x");
  CHECK(cpp(s.x / 2) == "x/Scalar(2)");
  CHECK(cpp(-s.x * s.y) == "-x*y");
  CHECK(cpp(s.x / s.y) == "x/y");
  CHECK(cpp(s.x / (s.y * s.z)) == "x/(y*z)");
  CHECK(cpp((s.x + s.y) * s.z) == "(x + y)*z");
  CHECK(cpp(s.z * (s.x - 1) + 1) == "(x - Scalar(1))*z + Scalar(1)");
  CHECK(cpp(-s.x / s.y) == "-x/y");
}

TEST_CASE("C++ printer: powers and functions", "[emit][printer][term_order]") {
  auto& s = S();
  CHECK(cpp(pow(s.x, 2)) == "x*x");
  CHECK(cpp(pow(s.x, 3)) == "x*x*x");
  CHECK(cpp(pow(s.x, 5)) == "pow(x, 5)");
  CHECK(cpp(pow(s.x + s.y, 2)) == "pow(x + y, 2)");
  CHECK(cpp(pow(s.x, -1)) == "Scalar(1)/x");
  CHECK(cpp(pow(s.x, -2)) == "Scalar(1)/(x*x)");
  CHECK(cpp(sqrt(s.x)) == "sqrt(x)");
  CHECK(cpp(pow(s.x, numeric(3, 2))) == "pow(x, Scalar(3)/Scalar(2))");
  CHECK(cpp(sin(s.phi)) == "sin(phi)");
  CHECK(cpp(cos(s.phi + s.x)) == "cos(x + phi)");
  CHECK(cpp(exp(s.x)) == "exp(x)");
  CHECK(cpp(log(s.x)) == "log(x)");
  CHECK(cpp(tan(s.x)) == "tan(x)");
}

TEST_CASE("C++ printer refuses what it cannot print", "[emit][printer]") {
  auto& s = S();
  CHECK_THROWS_AS(cpp(s.unnamed), std::invalid_argument);
  CHECK_THROWS_AS(cpp(atan(s.x)), std::invalid_argument);
  CHECK_THROWS_AS(cpp(pow(s.x, s.y)), std::invalid_argument);
  // beyond double's range: no literal would hold it (issue 13: a located range error upstream)
  CHECK_THROWS_AS(cpp(pow(numeric(10), 400)), std::range_error);
}

TEST_CASE("C++ printer: constants beyond 2^53 as their nearest double", "[emit][printer]") {
  // they were refused ("a bug in maggi-gen"); expected texts are Python's '%.21g' % float(value)
  CHECK(cpp(numeric("123456789012345678901234567890")) == "Scalar(1.23456789012345677878e+29L)");
  CHECK(cpp(numeric(1, 1000000) * numeric(1, 1000000) * numeric(1, 1000000)) == "Scalar(1.00000000000000007154e-18L)");
  CHECK(cpp(numeric(9007199254740993) * S().x) == "Scalar(9007199254740992L)*x");
}

TEST_CASE("LaTeX printer: nodes", "[emit][printer][term_order]") {
  auto& s = S();
  CHECK(tex(s.phi) == "\\phi");
  CHECK(tex(s.x * s.y) == "x y");
  CHECK(tex(s.x / s.y) == "\\frac{x}{y}");
  CHECK(tex(s.x / 2) == "\\frac{x}{2}");
  CHECK(tex(numeric(-1, 2)) == "-\\frac{1}{2}");
  CHECK(tex(pow(s.x, 2)) == "x^{2}");
  CHECK(tex(pow(sin(s.phi), 2)) == "\\sin^{2} \\phi");
  CHECK(tex(sin(s.phi)) == "\\sin \\phi");
  CHECK(tex(cos(s.x + s.y)) == "\\cos\\left(x + y\\right)");
  CHECK(tex(sqrt(s.x)) == "\\sqrt{x}");
  CHECK(tex(s.x - s.y) == "x - y");
  CHECK(tex((s.x + s.y) * s.z) == "\\left(x + y\\right) z");
  CHECK_THROWS_AS(tex(atan(s.x)), std::invalid_argument);
}

TEST_CASE("TeX names", "[emit][printer]") {
  CHECK(maggi::tex_name("phi") == "\\phi");
  CHECK(maggi::tex_name("m") == "m");
  CHECK(maggi::tex_name("w_1") == "w_{1}");
  CHECK(maggi::tex_name("th0") == "\\mathit{th}_{0}");
  CHECK(maggi::tex_name("theta2") == "\\theta_{2}");
  CHECK(maggi::tex_name("m0") == "m_{0}");
}

TEST_CASE("every template renders, and rendering refuses missing or extra values", "[emit][templates]") {
  const auto& all = maggi::templates::all();
  REQUIRE(all.count("model.hpp.in"));
  REQUIRE(all.count("latex_doc.tex.in"));
  std::map<std::string, std::string> model = {
      {"TITLE", "t"}, {"VERSION", "v"}, {"SOURCE", "s"}, {"DESCRIPTION", ""}, {"FORMULATION", "f"},
      {"STRATEGY", "st"}, {"SINGULAR", "none"}, {"N", "1"}, {"M", "0"}, {"K", "1"}, {"STATE", "x"},
      {"OPS", "0"}, {"NAMESPACE", "ns"}, {"DECLARATIONS", "// d"}, {"FUNCTIONS", "// f"},
      {"SPEEDS", "w"}, {"NUMERIC_HELPERS", ""}, {"SPECIALIZATION", ""}};
  std::string out = maggi::templates::render("model.hpp.in", model);
  CHECK(out.find("namespace ns {") != std::string::npos);
  CHECK(out.find('@') == std::string::npos);
  std::string doc = maggi::templates::render("latex_doc.tex.in", {{"TITLE", "T"}, {"VERSION", "1"}, {"BODY", "B"}});
  CHECK(doc.find("\\begin{document}") != std::string::npos);
  std::string ns = maggi::templates::render("null_space_solve.hpp.in", {});
  CHECK(ns.find("null_space_solve") != std::string::npos);
  CHECK(ns.find('@') == std::string::npos);
  auto missing = model;
  missing.erase("OPS");
  CHECK_THROWS_AS(maggi::templates::render("model.hpp.in", missing), std::invalid_argument);
  auto extra = model;
  extra["EXTRA"] = "x";
  CHECK_THROWS_AS(maggi::templates::render("model.hpp.in", extra), std::invalid_argument);
}

// Names typeset as a reader expects (issue 14). The sled's LaTeX against its golden file is a CLI
// test (tests/cli/latex_golden.sh): GiNaC's term order depends on the symbols created before, so
// the text is compared from a fresh maggi-gen process.
#include <catch2/catch.hpp>

#include "emit/printers.hpp"

TEST_CASE("LaTeX names: Greek letters and subscripts", "[emit][latex][names]") {
  CHECK(maggi::tex_name("tau_psi") == "\\tau_{\\psi}");
  CHECK(maggi::tex_name("theta_1") == "\\theta_{1}");
  CHECK(maggi::tex_name("omega_z") == "\\omega_{z}");
  CHECK(maggi::tex_name("phiR") == "\\phi_{R}");
  CHECK(maggi::tex_name("lambda_front") == "\\lambda_{\\mathrm{front}}");
  CHECK(maggi::tex_name("lambda_roll_x") == "\\lambda_{\\mathrm{roll},x}");
  CHECK(maggi::tex_name("L1") == "L_{1}");
  CHECK(maggi::tex_name("yaw_rate") == "\\mathit{yaw}_{\\mathrm{rate}}");
  CHECK(maggi::tex_name("Ic") == "\\mathit{Ic}");
}

TEST_CASE("LaTeX printer: functions after the other factors of a product", "[emit][latex][printer]") {
  GiNaC::symbol x("x"), phi("phi");
  maggi::LatexPrinter p([](const GiNaC::symbol& s) { return maggi::tex_name(s.get_name()); });
  // x sin(phi) as "x \sin \phi": "\sin \phi x" would read as the sine of phi x
  CHECK(p.print(GiNaC::sin(phi) * x) == "x \\sin \\phi");
  CHECK(p.print(GiNaC::pow(GiNaC::cos(phi), 2) * x * 3) == "3 x \\cos^{2} \\phi");
}

// work-precision (issue 18 items 3-5): the repeats' spread in the CSV and the SVG, the ordering
// stated only where the spread allows it, one SVG panel per error measure, --compare variants.
// Short scenes (tests/run/fixtures/wp_*.yaml: two tolerances, one method) and the tape evaluator
// (--backend interpreted: no compiler), so each run takes well under a second; timings are not
// checked, only what is written.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run/commands.hpp"
#include "run/work_precision.hpp"
#include "support.hpp"

using namespace maggi::run;
using namespace maggi::run::test;
namespace fs = std::filesystem;

namespace {

int run(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return work_precision_main(int(args.size()), argv.data());
}

fs::path out_dir(const std::string& name) {
  const fs::path d = fs::path(MAGGI_TEST_CACHE_DIR).parent_path() / "command-output" / name;
  fs::remove_all(d);
  return d;
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// the CSV's rows as column name -> text (the first line, the comment, is skipped)
std::vector<std::map<std::string, std::string>> csv_rows(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  const auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
    if (!s.empty() && s.back() == ',') out.emplace_back();
    return out;
  };
  const auto names = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    REQUIRE(cells.size() == names.size());
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < names.size(); ++i) row[names[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

double num(const std::map<std::string, std::string>& row, const std::string& column) {
  return std::stod(row.at(column));  // "nan" and "inf" parse too
}

WorkPrecisionRow timed(std::string line, double err, double median, double lo, double hi) {
  WorkPrecisionRow r;
  r.line = std::move(line);
  r.acc.max_error = err;
  r.wall_s = median, r.wall_min_s = lo, r.wall_max_s = hi;
  return r;
}

}  // namespace

TEST_CASE("work-precision: the order of two lines is stated only where their repeats do not overlap",
          "[work_precision]") {
  // A's range 0.9 .. 1.1 ms lies below B's 1.8 .. 2.2 ms: ordered. C's 1.0 .. 1.3 ms overlaps A's:
  // not ordered, though its median is slower. D reaches only 1e-6; E's best point is at the
  // reference floor, which is not accuracy, and is left out.
  std::vector<WorkPrecisionRow> rows{
      timed("A", 1e-9, 1.0e-3, 0.9e-3, 1.1e-3), timed("B", 1e-9, 2.0e-3, 1.8e-3, 2.2e-3),
      timed("C", 1e-9, 1.05e-3, 1.0e-3, 1.3e-3), timed("D", 1e-6, 0.1e-3, 0.09e-3, 0.11e-3),
      timed("E", 1e-14, 0.05e-3, 0.04e-3, 0.06e-3)};
  rows.back().max_at_floor = true;
  const auto s = ordering_statements(rows, {1e-4, 1e-8});
  std::string all;
  for (const auto& line : s) all += line + "\n";
  INFO(all);
  // at 1e-4: D, A, C, B (fastest median first): D < A ordered, A ~ C not, C vs B: 1.3 < 1.8 ordered
  CHECK(all.find("at max error <= 1e-04: D is faster than A") != std::string::npos);
  CHECK(all.find("at max error <= 1e-04: A and C are not ordered: their repeats overlap") !=
        std::string::npos);
  CHECK(all.find("at max error <= 1e-04: C is faster than B") != std::string::npos);
  // at 1e-8 D does not reach the level, E is at the floor
  CHECK(all.find("at max error <= 1e-08: A and C are not ordered") != std::string::npos);
  CHECK(all.find("at max error <= 1e-08: D") == std::string::npos);
  CHECK(all.find("E ") == std::string::npos);
  CHECK(all.find("A is faster than C") == std::string::npos);
  CHECK(all.find("C is faster than A") == std::string::npos);
  CHECK(s.size() == 3 + 2);
}

TEST_CASE("work-precision: the repeats' spread in the CSV and as bars, one SVG panel per measure",
          "[work_precision]") {
  const fs::path dir = out_dir("wp-panels");
  REQUIRE(run({"work-precision", source_path("tests/run/fixtures/wp_pendulum_short.yaml"), "-o", dir.string(),
               "--backend", "interpreted", "--repeats", "3"}) == 0);
  const std::string csv = text_of(dir / "work-precision.csv");
  CHECK(csv.rfind("# maggi-gen work-precision ", 0) == 0);
  CHECK(csv.substr(0, csv.find('\n')).find("; repeats 3; load average ") != std::string::npos);
  const auto rows = csv_rows(dir / "work-precision.csv");
  REQUIRE(rows.size() == 2);  // dopri5 at 1e-4 and 1e-7
  for (const auto& r : rows) {
    CHECK(r.at("status") == "ok");
    CHECK(num(r, "wall_min_s") <= num(r, "wall_s"));
    CHECK(num(r, "wall_s") <= num(r, "wall_max_s"));
    CHECK(num(r, "wall_min_s") > 0);
    // every measure has a value on this scene (energy, position constraint, reactions)
    for (const char* m : kMeasures) CHECK(std::isfinite(num(r, m)));
  }
  // the tighter tolerance is more accurate in every measure but the velocity-level residual,
  // which the maggi layout holds by construction (rounding at both)
  CHECK(num(rows[1], "max_error") < num(rows[0], "max_error") / 10);
  CHECK(num(rows[1], "reaction_error") < num(rows[0], "reaction_error") / 10);

  const std::string svg = text_of(dir / "work-precision.svg");
  // the default: a panel for each measure, titled, on one x axis
  CHECK(count(svg, "class=\"panel-title\"") == 5);
  for (const char* title : {">max error over the grid", ">error at t_end", ">energy error",
                            ">constraint residual", ">reaction error"})
    CHECK(svg.find(title) != std::string::npos);
  // per panel: one bar per point (2) and the dashed rhs-only limit (1)
  CHECK(count(svg, "class=\"spread\"") == 5 * 2);
  CHECK(count(svg, "stroke-dasharray=\"4,3\"") == 5);

  // --measure picks the panels
  const fs::path two = out_dir("wp-measure");
  REQUIRE(run({"work-precision", source_path("tests/run/fixtures/wp_pendulum_short.yaml"), "-o", two.string(),
               "--backend", "interpreted", "--repeats", "1", "--measure", "final_error,residual"}) == 0);
  const std::string svg2 = text_of(two / "work-precision.svg");
  CHECK(count(svg2, "class=\"panel-title\"") == 2);
  CHECK(svg2.find(">error at t_end") != std::string::npos);
  CHECK(svg2.find(">constraint residual") != std::string::npos);
  CHECK(svg2.find(">max error over the grid") == std::string::npos);
  CHECK(run({"work-precision", source_path("tests/run/fixtures/wp_pendulum_short.yaml"), "--measure",
             "speed"}) == 2);
}

TEST_CASE(
    "work-precision --compare stabilization: one line per drift control, projection holds the constraint",
    "[work_precision]") {
  const fs::path dir = out_dir("wp-stabilization");
  REQUIRE(run({"work-precision", source_path("tests/run/fixtures/wp_pendulum_short.yaml"), "-o", dir.string(),
               "--backend", "interpreted", "--repeats", "1", "--compare", "stabilization"}) == 0);
  const auto rows = csv_rows(dir / "work-precision.csv");
  REQUIRE(rows.size() == 3 * 2);
  std::map<std::string, std::vector<double>> residual;
  for (const auto& r : rows) residual[r.at("variant")].push_back(num(r, "residual"));
  CHECK(residual.size() == 3);
  REQUIRE(residual.count("none"));
  REQUIRE(residual.count("baumgarte"));
  REQUIRE(residual.count("projection"));
  // at rtol 1e-4 the unstabilized run leaves |x^2 + y^2 - l^2| well above rounding; the projection
  // (Gauss-Newton to rounding level, src/run/stabilization.hpp) brings it within 1e-12
  INFO("residuals at rtol 1e-4: none " << residual["none"][0] << ", projection "
                                       << residual["projection"][0]);
  CHECK(residual["none"][0] > 1e-8);
  CHECK(residual["projection"][0] < 1e-12);
  const std::string svg = text_of(dir / "work-precision.svg");
  for (const char* name : {">none<", ">baumgarte<", ">projection<"})
    CHECK(count(svg, name) == 5);  // a legend row per panel
  CHECK(svg.find("--compare stabilization") != std::string::npos);
  CHECK(run({"work-precision", source_path("tests/run/fixtures/wp_pendulum_short.yaml"), "--compare",
             "speed"}) == 2);
}

TEST_CASE("work-precision --compare precision and formulations: a line per variant", "[work_precision]") {
  const fs::path dir = out_dir("wp-precision");
  REQUIRE(run({"work-precision", source_path("tests/run/fixtures/wp_pendulum_short.yaml"), "-o", dir.string(),
               "--backend", "interpreted", "--repeats", "1", "--compare", "precision"}) == 0);
  auto rows = csv_rows(dir / "work-precision.csv");
  REQUIRE(rows.size() == 2 * 2);
  std::set<std::string> variants;
  for (const auto& r : rows) variants.insert(r.at("variant"));
  CHECK(variants == std::set<std::string>{"double", "long double"});
  // at the same tolerance the error is the method's, not the arithmetic's: both within 10x
  CHECK(num(rows[0], "max_error") / num(rows[2], "max_error") == Approx(1).margin(9));

  const fs::path f = out_dir("wp-formulations");
  REQUIRE(run({"work-precision", source_path("tests/run/fixtures/wp_pendulum_short.yaml"), "-o", f.string(),
               "--backend", "interpreted", "--repeats", "1", "--compare", "formulations"}) == 0);
  rows = csv_rows(f / "work-precision.csv");
  REQUIRE(rows.size() == 2 * 2);
  variants.clear();
  for (const auto& r : rows) variants.insert(r.at("variant"));
  CHECK(variants == std::set<std::string>{"maggi", "null_space"});
  // each formulation against its own reference: both references are printed in the header
  const std::string head =
      text_of(f / "work-precision.csv").substr(0, text_of(f / "work-precision.csv").find('\n'));
  CHECK(head.find("reference (maggi): ") != std::string::npos);
  CHECK(head.find("reference (null_space): ") != std::string::npos);
  // the null space integrates q'' and lets the velocity constraint drift; the maggi layout holds
  // it by construction, so at rtol 1e-4 the null space's residual is the larger
  CHECK(num(rows[2], "residual") > num(rows[0], "residual"));
  const std::string svg = text_of(f / "work-precision.svg");
  CHECK(svg.find(">maggi<") != std::string::npos);
  CHECK(svg.find(">null_space<") != std::string::npos);
}

TEST_CASE("work-precision --compare specialization: the scene's header beside the full model",
          "[work_precision]") {
  const fs::path dir = out_dir("wp-specialization");
  REQUIRE(run({"work-precision", source_path("tests/run/fixtures/wp_diff_drive_short.yaml"), "-o",
               dir.string(), "--backend", "interpreted", "--repeats", "1", "--compare", "specialization"}) ==
          0);
  const auto rows = csv_rows(dir / "work-precision.csv");
  REQUIRE(rows.size() == 2 * 2);
  CHECK(rows[0].at("variant") == "specialized");
  CHECK(rows[2].at("variant") == "full model");
  // the same physics (d = 0 folded in, or passed at run time): the same errors at the same
  // tolerance, to within the rounding of a different operation order (1e-9 of errors ~1e-5)
  CHECK(num(rows[0], "max_error") == Approx(num(rows[2], "max_error")).epsilon(1e-6));
  // the specialized header has no reactions kernel (outputs: [state]); the full model has
  CHECK(std::isnan(num(rows[0], "reaction_error")));
  CHECK(std::isfinite(num(rows[2], "reaction_error")));
  const std::string svg = text_of(dir / "work-precision.svg");
  CHECK(svg.find(">specialized<") != std::string::npos);
  CHECK(svg.find(">full model<") != std::string::npos);
}

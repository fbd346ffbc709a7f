#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "run/commands.hpp"
#include "support.hpp"

using namespace maggi::run::test;
namespace fs = std::filesystem;

namespace {
int run(int (*main_fn)(int, char**), std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return main_fn(int(args.size()), argv.data());
}
std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}
fs::path out_dir() {
  const fs::path d = fs::path(MAGGI_TEST_CACHE_DIR).parent_path() / "command-output";
  fs::create_directories(d);
  return d;
}
}  // namespace

TEST_CASE("simulate writes CSV named after the model's symbols and an SVG plot", "[commands]") {
  const fs::path csv = out_dir() / "free.csv", svg = out_dir() / "free.svg";
  fs::remove(csv), fs::remove(svg);
  CHECK(run(maggi::run::simulate_main, {"simulate", source_path("models/scenes/sled_free.yaml"), "-o",
                                        csv.string(), "--plot", svg.string(), "-q"}) == 0);
  CHECK(first_line(csv).rfind("# maggi-gen ", 0) == 0);  // comment lines: the command, formulation, method
  std::ifstream in(csv);
  std::size_t rows = 0, comments = 0;
  std::string header;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# ", 0) == 0) ++comments;
    else if (header.empty()) header = line;
    else ++rows;
  }
  CHECK(header == "t,x,y,phi,v,w,lambda_w_1,energy,residual_w_1");
  CHECK(comments == 3);
  CHECK(rows == 201);  // t = 0, 0.1, ..., 20
  CHECK(first_line(svg).rfind("<svg", 0) == 0);
}

TEST_CASE("simulate exits nonzero on bad scenes and bad options", "[commands]") {
  CHECK(run(maggi::run::simulate_main, {"simulate", source_path("models/scenes/invalid/unknown_parameter.yaml")}) == 1);
  CHECK(run(maggi::run::simulate_main, {"simulate", source_path("models/scenes/invalid/malformed_yaml.yaml")}) == 1);
  CHECK(run(maggi::run::simulate_main, {"simulate", "/no/such/scene.yaml"}) == 1);
  CHECK(run(maggi::run::simulate_main, {"simulate"}) == 2);
  CHECK(run(maggi::run::simulate_main,
            {"simulate", source_path("models/scenes/sled_free.yaml"), "--method", "euler"}) == 2);
  // rk4 beyond its stability limit on the stiff scene: integration failure
  CHECK(run(maggi::run::simulate_main, {"simulate", source_path("models/scenes/stiff.yaml"), "--method",
                                        "rk4", "--step", "0.01", "-q"}) == 4);
}

TEST_CASE("work-precision writes its table and plot", "[commands]") {
  const fs::path dir = out_dir() / "wp";
  fs::remove_all(dir);
  CHECK(run(maggi::run::work_precision_main, {"work-precision", source_path("models/scenes/sled_free.yaml"), "-o",
                                              dir.string(), "--repeats", "1", "--methods", "rk4,dopri5"}) == 0);
  CHECK(first_line(dir / "work-precision.csv").find("; load average ") != std::string::npos);
  CHECK(first_line(dir / "work-precision.svg").rfind("<svg", 0) == 0);
  // one row per setting: rk4's free steps of 16 .. 1/512 output intervals, dopri5's rtols
  std::ifstream csv(dir / "work-precision.csv");
  std::string line;
  int rows = 0;
  std::getline(csv, line);  // the comment with the load
  std::getline(csv, line);
  CHECK(line.rfind("method,rtol,atol,step,max_error,final_error,wall_s", 0) == 0);
  CHECK(line.find(",max_at_floor,final_at_floor,ref_error_max,ref_error_final,wall_min_s,wall_max_s,rhs_cost_s,reaction_error") !=
        std::string::npos);
  while (std::getline(csv, line)) ++rows;
  CHECK(rows == 14 + 12);
  // the limit line "rhs evaluations x cost of one rhs call", one dashed line per method
  std::ifstream svg(dir / "work-precision.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  // one panel per error measure (at least the grid's and t_end's), each with the two methods'
  // dashed limits: rk4 at 16 .. 1/512 output intervals, dopri5 at 1e-3 .. 1e-14
  CHECK(count("class=\"panel-title\"") >= 2);
  CHECK(count("stroke-dasharray=\"4,3\"") == 2 * count("class=\"panel-title\""));
}

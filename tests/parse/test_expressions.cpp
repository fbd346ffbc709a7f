#include <catch2/catch.hpp>

#include "parse/parse.hpp"
#include "support/symbolic.hpp"

using namespace GiNaC;

TEST_CASE("model expressions parse to exact GiNaC expressions", "[parse]") {
  const std::string text = R"(name: demo
coordinates: [x, phi]
parameters: {m: 2.5, k: 1e3}
inputs: [F]
kinetic_energy: "m/2*x'^2 + 0.1*phi'**2"
generalized_forces: {x: "F - k*x", phi: "-sin(phi)*2^-1"}
)";
  maggi::Diagnostics d;
  auto s = maggi::parse_model_text(text, "demo.yaml", d);
  INFO(maggi::format(d));
  REQUIRE(s);
  CHECK(s->name == "demo");
  REQUIRE(s->n() == 2);
  CHECK(s->parameters[1].default_value == 1000.0);
  const auto& c = s->coordinates;
  ex m = s->parameters[0].sym, k = s->parameters[1].sym, F = s->inputs[0].sym;
  // decimals are exact rationals: 0.1 is 1/10, not a float
  MAGGI_CHECK_SYMBOLIC_EQUAL(s->kinetic_energy.value, m / 2 * pow(c[0].qd, 2) + numeric(1, 10) * pow(c[1].qd, 2));
  MAGGI_CHECK_SYMBOLIC_EQUAL(s->generalized_forces[0].value, F - k * c[0].q);
  MAGGI_CHECK_SYMBOLIC_EQUAL(s->generalized_forces[1].value, -sin(c[1].q) / 2);
}

TEST_CASE("velocities are q' of coordinates only, and accelerations are refused", "[parse][diagnostics]") {
  auto one_error = [](const std::string& T) {
    std::string text = "name: demo\ncoordinates: [x]\nparameters: {m: 1}\nkinetic_energy: \"" + T + "\"\n";
    maggi::Diagnostics d;
    auto s = maggi::parse_model_text(text, "demo.yaml", d);
    CHECK_FALSE(s);
    REQUIRE(d.all().size() == 1);
    return d.all()[0];
  };
  auto e1 = one_error("m*x''");
  CHECK(e1.message.find("acceleration") != std::string::npos);
  CHECK(e1.loc.col == 20);  // the x of x'' (after `kinetic_energy: "m*`)
  auto e2 = one_error("m'*x'");
  CHECK(e2.message.find("not a coordinate") != std::string::npos);
  auto e3 = one_error("atan(x)");
  CHECK(e3.message.find("unknown function 'atan'") != std::string::npos);
  auto e4 = one_error("mx*x'^2");
  CHECK(e4.hint.find("did you mean 'm'") != std::string::npos);
}

// The sled (knife edge) of the paper, Sec. V: every formula is checked by deriving it and letting
// the difference normalize to zero. (74) is garbled in the text extraction; it reads
// I_n = m (y'' cos(phi) - x'' sin(phi)) + m s phi'', consistent with (81).
#include <catch2/catch.hpp>

#include "derive/derive.hpp"
#include "parse/parse.hpp"
#include "support/symbolic.hpp"

using namespace GiNaC;

namespace {
struct Sled {
  maggi::ModelSpec spec;
  maggi::MaggiSystem sys;
  ex x, y, phi, xd, yd, phid, xdd, ydd, phidd, m, I, s, X, Y, M;
};

Sled load(const std::string& file) {
  maggi::Diagnostics d;
  auto spec = maggi::parse_model(std::string(MAGGI_SOURCE_DIR) + "/models/" + file, d);
  INFO(maggi::format(d));
  REQUIRE(spec);
  auto sys = maggi::derive(*spec, d);
  INFO(maggi::format(d));
  REQUIRE(sys);
  Sled r{*spec, *sys, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  const auto& c = spec->coordinates;
  r.x = c[0].q, r.y = c[1].q, r.phi = c[2].q;
  r.xd = c[0].qd, r.yd = c[1].qd, r.phid = c[2].qd;
  r.xdd = c[0].qdd, r.ydd = c[1].qdd, r.phidd = c[2].qdd;
  r.m = spec->parameters[0].sym, r.I = spec->parameters[1].sym, r.s = spec->parameters[2].sym;
  r.X = spec->inputs[0].sym, r.Y = spec->inputs[1].sym, r.M = spec->inputs[2].sym;
  return r;
}
}  // namespace

TEST_CASE("sled: E_i(T) are the paper's (61)-(63)", "[derive][sled]") {
  auto S = load("sled.yaml");
  const auto& E = S.sys.E;
  REQUIRE(E.size() == 3);
  MAGGI_CHECK_SYMBOLIC_EQUAL(E[0], S.m * S.xdd - S.m * S.s * pow(S.phid, 2) * cos(S.phi) - S.m * S.s * S.phidd * sin(S.phi));
  MAGGI_CHECK_SYMBOLIC_EQUAL(E[1], S.m * S.ydd - S.m * S.s * pow(S.phid, 2) * sin(S.phi) + S.m * S.s * S.phidd * cos(S.phi));
  MAGGI_CHECK_SYMBOLIC_EQUAL(E[2], S.I * S.phidd + S.m * S.s * (S.ydd * cos(S.phi) - S.xdd * sin(S.phi)));
}

TEST_CASE("sled: a = A as in (56)", "[derive][sled]") {
  auto S = load("sled.yaml");
  matrix expected = {{-sin(S.phi), cos(S.phi), 0}, {cos(S.phi), sin(S.phi), 0}, {0, 0, 1}};
  REQUIRE(S.sys.A_closed_form);
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) {
      MAGGI_CHECK_SYMBOLIC_EQUAL(S.sys.a(i, j), expected(i, j));
      MAGGI_CHECK_SYMBOLIC_EQUAL(S.sys.A(i, j), expected(i, j));
    }
  CHECK(S.sys.singular.empty());  // det a = -1 once sin^2 + cos^2 = 1: no spurious singularity
}

TEST_CASE("sled: nonholonomic components I_n, I_t, I_phi are (74)-(76)", "[derive][sled]") {
  auto S = load("sled.yaml");
  const auto& In = S.sys.I_closed;
  REQUIRE(In.size() == 3);
  MAGGI_CHECK_SYMBOLIC_EQUAL(In[0], S.m * (S.ydd * cos(S.phi) - S.xdd * sin(S.phi)) + S.m * S.s * S.phidd);
  MAGGI_CHECK_SYMBOLIC_EQUAL(In[1], S.m * S.xdd * cos(S.phi) + S.m * S.ydd * sin(S.phi) - S.m * S.s * pow(S.phid, 2));
  MAGGI_CHECK_SYMBOLIC_EQUAL(In[2], S.m * S.s * (-S.xdd * sin(S.phi) + S.ydd * cos(S.phi)) + S.I * S.phidd);
}

TEST_CASE("sled: Maggi's equations are (85)-(86) and the reaction is (84)", "[derive][sled]") {
  auto S = load("sled.yaml");
  const auto& sys = S.sys;
  REQUIRE(sys.k == 2);
  ex v = sys.w[0], w = sys.w[1], vd = sys.wd[0], wd = sys.wd[1];
  ex K = cos(S.phi) * S.X + sin(S.phi) * S.Y, N = -sin(S.phi) * S.X + cos(S.phi) * S.Y;
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.maggi_closed[0], S.m * vd - S.m * S.s * pow(w, 2) - K);   // (85)
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.maggi_closed[1], S.m * S.s * v * w + S.I * wd - S.M);    // (86)
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.reaction_closed[0], S.m * v * w + S.m * S.s * wd - N);   // (84): N^(r)
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.qd_closed[0], cos(S.phi) * v);                            // (68)
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.qd_closed[1], sin(S.phi) * v);
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.qd_closed[2], w);
}

TEST_CASE("sled, Hadamard form: (43) with b = tan(phi), reaction (54), singular set cos(phi) = 0", "[derive][sled]") {
  auto S = load("sled_dependent.yaml");
  const auto& sys = S.sys;
  REQUIRE(sys.hadamard);
  ex xd = sys.w[0], phid = sys.w[1], xdd = sys.wd[0], phidd = sys.wd[1];
  ex c = cos(S.phi), sn = sin(S.phi);
  // E_x + b E_y = X + b Y (43), b = tan(phi) = sin/cos, with y' = b x' and y'' = d/dt(b x')
  ex yd = sn / c * xd, ydd = sn / c * xdd + xd * phid / (c * c);
  exmap kin = {{S.xd, xd}, {S.yd, yd}, {S.phid, phid}, {S.xdd, xdd}, {S.ydd, ydd}, {S.phidd, phidd}};
  ex Ex = sys.E[0].subs(kin), Ey = sys.E[1].subs(kin), Ephi = sys.E[2].subs(kin);
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.maggi_closed[0], Ex + sn / c * Ey - (S.X + sn / c * S.Y));
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.maggi_closed[1], Ephi - S.M);
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.reaction_closed[0], Ey - S.Y);  // (54): lambda = E_y - Q_y
  REQUIRE(sys.singular.size() == 1);
  MAGGI_CHECK_SYMBOLIC_EQUAL(sys.singular[0].expression, c);
}

TEST_CASE("the directional derivative agrees with GiNaC's diff", "[derive]") {
  symbol a("a"), b("b"), da("da"), db("db");
  ex e = sin(a * b) * pow(a + b, 3) / (1 + exp(a)) + sqrt(b) * log(a);
  ex jvp = maggi::directional_derivative(e, {{a, da}, {b, db}});
  ex ref = e.diff(a) * da + e.diff(b) * db;
  CHECK(normal(jvp - ref).is_zero());
}

#include <catch2/catch.hpp>

#include <cmath>

#include "run/time_function.hpp"

using maggi::run::TimeFunction;

namespace {
TimeFunction parse_ok(const char* text) {
  TimeFunction::ParseError err;
  auto f = TimeFunction::parse(text, err);
  INFO(text << ": " << err.message);
  REQUIRE(f);
  return *f;
}
}  // namespace

TEST_CASE("input expressions evaluate like C++", "[time_function]") {
  // exact in double for these (no rounding beyond the library functions themselves)
  CHECK(parse_ok("2 + 3*4")(0.0) == 14.0);
  CHECK(parse_ok("-2^2")(0.0) == -4.0);
  CHECK(parse_ok("2**3**2")(0.0) == 512.0);  // right-associative
  CHECK(parse_ok("(1 - step(t - 5))*0.4")(4.0) == 0.4);
  CHECK(parse_ok("(1 - step(t - 5))*0.4")(5.0) == 0.0);
  CHECK(parse_ok("0.5*cos(2*t) + sqrt(abs(-4))")(0.3) == 0.5 * std::cos(0.6) + 2.0);
  CHECK(parse_ok("sin(pi/2)")(0.0) == 1.0);
  CHECK(parse_ok("1e-3*t")(2.0) == 2e-3);
  // long double: literals parsed in long double, so 0.1 is 0.1L, not the double 0.1
  CHECK(parse_ok("0.1")(0.0L) == 0.1L);
}

TEST_CASE("constant inputs are recognised", "[time_function]") {
  CHECK_FALSE(parse_ok("3*pi")(0.0) != 3 * M_PI);
  CHECK_FALSE(parse_ok("3*pi").depends_on_time());
  CHECK(parse_ok("sin(t)").depends_on_time());
}

TEST_CASE("bad input expressions name the place", "[time_function]") {
  TimeFunction::ParseError err;
  CHECK_FALSE(TimeFunction::parse("2*foo(t)", err));
  CHECK(err.message.find("unknown name 'foo'") != std::string::npos);
  CHECK(err.offset == 2);
  CHECK_FALSE(TimeFunction::parse("(1 + t", err));
  CHECK(err.message == "expected ')'");
  CHECK_FALSE(TimeFunction::parse("1 +", err));
  CHECK(err.message == "expression ends too early");
  CHECK_FALSE(TimeFunction::parse("1 $ 2", err));
  CHECK(err.offset == 2);
}

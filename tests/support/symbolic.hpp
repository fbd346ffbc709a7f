// Symbolic equality means the difference normalizes to zero; a failure prints both sides.
#pragma once
#include <catch2/catch.hpp>
#include <ginac/ginac.h>

#include <sstream>

#include "derive/derive.hpp"

#define MAGGI_CHECK_SYMBOLIC_EQUAL(actual, expected)                                    \
  do {                                                                                 \
    GiNaC::ex a_ = (actual), e_ = (expected);                                          \
    std::ostringstream os_;                                                            \
    os_ << "actual:   " << a_ << "\nexpected: " << e_ << "\ndifference: " << maggi::trig_normalize(a_ - e_); \
    INFO(os_.str());                                                                   \
    CHECK(maggi::trig_normalize(a_ - e_).is_zero());                                   \
  } while (0)

// Reproducible uniform draws for tests: a fixed seed per test file, so failures replay.
#pragma once
#include <random>

namespace maggi::test {

struct Draw {
  explicit Draw(unsigned seed) : rng(seed) {}
  std::mt19937 rng;
  double operator()(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
};

}  // namespace maggi::test

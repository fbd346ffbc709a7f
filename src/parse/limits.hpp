// Resource limits on what a model or scene file may ask for (README "Hostile input"). Each is a
// located error when exceeded, so a hostile or mistaken file cannot crash the tool (stack depth),
// run unbounded (huge exponents, expansion), or yield constants the emitted code cannot hold.
#pragma once

namespace maggi::limits {

// Nesting of parentheses, function calls, signs and powers in one expression (recursion depth).
inline constexpr int kMaxNesting = 64;
// Largest |p| or |q| of a rational exponent p/q: x^64 is allowed, x^65 is not.
inline constexpr long kMaxExponent = 64;
// Estimated number of terms of one expression once expanded (products of sums, powers of sums
// by the multinomial count): a budget on symbolic growth, not a timeout.
inline constexpr double kMaxExpandedTerms = 1e6;  // ntrailer_N32's T: ~4.5e4, ntrailer_N64's: ~1e5
// Digits of one numeric literal, and the decimal range of every constant (|c| in [1e-300, 1e300]).
inline constexpr int kMaxLiteralDigits = 40;
inline constexpr int kMaxDecimalExponent = 300;
// Length of one expression text.
inline constexpr long kMaxExpressionLength = 1'000'000;

// Simulation: output rows of one run, and fixed steps of one run (t_end - t_start) / step.
inline constexpr long kMaxOutputRows = 10'000'000;

}  // namespace maggi::limits

// Euler parameters (a unit quaternion e = (e0, e1, e2, e3), e0 the scalar part) as a rigid body's
// orientation: the one convention shared by parse (the completing rows it forms) and derive (the
// body kinematics). With the vector part e_v = (e1, e2, e3), the rotation (body axes -> space axes)
// is Euler-Rodrigues',
//   R(e) = (e0^2 - e_v.e_v) 1 + 2 e_v e_v^T + 2 e0 [e_v]x  =  E(e) G(e)^T,
// with the 3 x 4 matrices (Nikravesh, "Computer-Aided Analysis of Mechanical Systems", 1988, Sec. 6.3)
//   E = [-e1  e0 -e3  e2;        G = [-e1  e0  e3 -e2;
//        -e2  e3  e0 -e1;             -e2 -e3  e0  e1;
//        -e3 -e2  e1  e0],            -e3  e2 -e1  e0].
// Both are linear in e, E e = G e = 0 and E E^T = G G^T = |e|^2 1 for every e, and E' G^T = E G'^T
// (each entry is the same bilinear form), so R' = 2 E G'^T and, on |e| = 1 with e.e' = 0,
//   [omega]x = R' R^T = 2 E G'^T G E^T  ->  omega = 2 E(e) e'     (space axes),
//   [omega_b]x = R^T R'                 ->  omega_b = 2 G(e) e'   (body axes).
// A turn by angle a about the unit axis n is e = (cos(a/2), sin(a/2) n); e and -e are the same R.
// tests/derive/test_assemble.cpp checks R' R^T = [omega]x and R^T R' = [omega_b]x numerically.
//
// The completion this gives (Eq. 19): the norm row in velocity form, 2 e^T e' = 0, and the three
// rows omega_b = 2 G e' together are a = 2 [e^T; G], and [e^T; G] is orthogonal when |e| = 1, so
// A = a^{-1} = [e, G^T] / 2 there: a closed form that divides by nothing (no singular set).
#pragma once
#include <ginac/ginac.h>

#include <array>

namespace maggi::quaternion {

using Row4 = std::array<GiNaC::ex, 4>;
using Mat34 = std::array<Row4, 3>;

inline Mat34 E(const Row4& e) {
  return {Row4{-e[1], e[0], -e[3], e[2]}, Row4{-e[2], e[3], e[0], -e[1]}, Row4{-e[3], -e[2], e[1], e[0]}};
}

inline Mat34 G(const Row4& e) {
  return {Row4{-e[1], e[0], e[3], -e[2]}, Row4{-e[2], -e[3], e[0], e[1]}, Row4{-e[3], e[2], -e[1], e[0]}};
}

// R(e) = E G^T, written out (each entry a quadratic form in e; a rotation times |e|^2).
inline std::array<std::array<GiNaC::ex, 3>, 3> R(const Row4& e) {
  using GiNaC::pow;
  const GiNaC::ex &e0 = e[0], &e1 = e[1], &e2 = e[2], &e3 = e[3];
  return {std::array<GiNaC::ex, 3>{pow(e0, 2) + pow(e1, 2) - pow(e2, 2) - pow(e3, 2), 2 * (e1 * e2 - e0 * e3),
                                   2 * (e1 * e3 + e0 * e2)},
          std::array<GiNaC::ex, 3>{2 * (e1 * e2 + e0 * e3), pow(e0, 2) - pow(e1, 2) + pow(e2, 2) - pow(e3, 2),
                                   2 * (e2 * e3 - e0 * e1)},
          std::array<GiNaC::ex, 3>{2 * (e1 * e3 - e0 * e2), 2 * (e2 * e3 + e0 * e1),
                                   pow(e0, 2) - pow(e1, 2) - pow(e2, 2) + pow(e3, 2)}};
}

// 2 M(e) ed for M = E or G: an angular velocity from the rates ed.
inline std::array<GiNaC::ex, 3> rate(const Mat34& M, const Row4& ed) {
  std::array<GiNaC::ex, 3> w;
  for (int i = 0; i < 3; ++i)
    w[i] = 2 * (M[i][0] * ed[0] + M[i][1] * ed[1] + M[i][2] * ed[2] + M[i][3] * ed[3]);
  return w;
}

}  // namespace maggi::quaternion

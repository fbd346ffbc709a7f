// The emitted header's numeric helpers (templates/model.hpp.in: ldlt_factor, ldlt_solve, poison;
// templates/null_space_solve.hpp.in: null_space_solve) for sizes known only at run time, for the
// tape evaluator. The same operations in the same order: the header's are fixed-size arrays so
// that g++ unrolls them; these take row-major pointers and a caller's workspace (no allocation).
// tests/run/test_evaluator.cpp checks the two against each other on every library model.
#pragma once
#include <cmath>
#include <limits>

namespace maggi::run::detail {

// The real type under a scalar (double under a forward-mode dual number).
template <class S>
struct RealOf {
  using type = S;
};
template <class S>
using real_t = typename RealOf<S>::type;

template <class S>
S quiet_nan() {
  return S(std::numeric_limits<real_t<S>>::quiet_NaN());
}

// LDL^T of a symmetric positive definite K x K matrix (row-major, lower triangle used) in place,
// without pivoting; false on a pivot that is not positive to working precision (below 2 K eps M_jj,
// its rounding error: see templates/model.hpp.in).
template <class S>
bool ldlt_factor(S* M, int K) {
  for (int j = 0; j < K; ++j) {
    S d = M[j * K + j];
    for (int k = 0; k < j; ++k) d -= M[j * K + k] * M[j * K + k] * M[k * K + k];
    if (!(d > S(real_t<S>(2 * K) * std::numeric_limits<real_t<S>>::epsilon()) * M[j * K + j])) return false;
    M[j * K + j] = d;
    for (int i = j + 1; i < K; ++i) {
      S s = M[i * K + j];
      for (int k = 0; k < j; ++k) s -= M[i * K + k] * M[j * K + k] * M[k * K + k];
      M[i * K + j] = s / d;
    }
  }
  return true;
}

template <class S>
void ldlt_solve(const S* M, int K, S* b) {
  for (int i = 0; i < K; ++i)
    for (int k = 0; k < i; ++k) b[i] -= M[i * K + k] * b[k];
  for (int i = 0; i < K; ++i) b[i] /= M[i * K + i];
  for (int i = K - 1; i >= 0; --i)
    for (int k = i + 1; k < K; ++k) b[i] -= M[k * K + i] * b[k];
}

template <class S>
void poison(S* b, int K) {
  for (int i = 0; i < K; ++i) b[i] = quiet_nan<S>();
}

// Workspace of null_space_solve for N coordinates and C rows, in scalars.
inline int null_space_workspace(int N, int C) {
  const int K = N - C;
  return N * C + C * N + N * N + C + N * K + K * K + K + N + N + N * N + N + C * N;
}

// templates/null_space_solve.hpp.in, null_space_solve_scaled: M (N x N, full), h (N), a (C x N),
// gamma (C) -> qdd (N), lambda (C, when not null).
template <class S>
bool null_space_solve_scaled(const S* M, const S* h, const S* a, const S* gamma, S* qdd, S* lambda, int N,
                             int C, S* ws) {
  using R = real_t<S>;
  const int K = N - C;
  S* W = ws;           // N x C
  S* V = W + N * C;    // C x N
  S* Q = V + C * N;    // N x N
  S* p = Q + N * N;    // C
  S* MZ = p + C;       // N x K
  S* Mr = MZ + N * K;  // K x K
  S* z = Mr + K * K;   // K
  S* r = z + K;        // N
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < C; ++j) W[i * C + j] = a[j * N + i];
  bool ok = true;
  for (int j = 0; j < C; ++j) {
    S row = 0, rest = 0;
    for (int i = 0; i < N; ++i) row += a[j * N + i] * a[j * N + i];
    for (int i = j; i < N; ++i) rest += W[i * C + j] * W[i * C + j];
    using std::sqrt;
    rest = sqrt(rest);
    if (!(rest > S(R(16 * N) * std::numeric_limits<R>::epsilon()) * sqrt(row))) ok = false;
    const S alpha = W[j * C + j] > S(0) ? -rest : rest;
    S vv = 0;
    for (int i = 0; i < N; ++i) {
      V[j * N + i] = i < j ? S(0) : W[i * C + j];
      if (i == j) V[j * N + i] -= alpha;
      vv += V[j * N + i] * V[j * N + i];
    }
    const S inv = vv > S(0) ? S(1) / sqrt(vv) : S(0);
    for (int i = 0; i < N; ++i) V[j * N + i] *= inv;
    for (int c = j; c < C; ++c) {
      S s = 0;
      for (int i = j; i < N; ++i) s += V[j * N + i] * W[i * C + c];
      for (int i = j; i < N; ++i) W[i * C + c] -= S(2) * s * V[j * N + i];
    }
  }
  for (int i = 0; i < N; ++i)
    for (int c = 0; c < N; ++c) Q[i * N + c] = i == c ? S(1) : S(0);
  for (int j = C - 1; j >= 0; --j)
    for (int c = 0; c < N; ++c) {
      S s = 0;
      for (int i = j; i < N; ++i) s += V[j * N + i] * Q[i * N + c];
      for (int i = j; i < N; ++i) Q[i * N + c] -= S(2) * s * V[j * N + i];
    }
  for (int i = 0; i < C; ++i) {
    S s = gamma[i];
    for (int k = 0; k < i; ++k) s -= W[k * C + i] * p[k];
    p[i] = s / W[i * C + i];
  }
  for (int i = 0; i < N; ++i) {
    qdd[i] = 0;
    for (int k = 0; k < C; ++k) qdd[i] += Q[i * N + k] * p[k];
  }
  for (int i = 0; i < N; ++i) {
    r[i] = h[i];
    for (int l = 0; l < N; ++l) r[i] += M[i * N + l] * qdd[l];
    for (int b = 0; b < K; ++b) {
      S s = 0;
      for (int l = 0; l < N; ++l) s += M[i * N + l] * Q[l * N + C + b];
      MZ[i * K + b] = s;
    }
  }
  for (int b = 0; b < K; ++b) {
    S s = 0;
    for (int i = 0; i < N; ++i) s -= Q[i * N + C + b] * r[i];
    z[b] = s;
    for (int c = 0; c <= b; ++c) {
      S e = 0;
      for (int i = 0; i < N; ++i) e += Q[i * N + C + b] * MZ[i * K + c];
      Mr[b * K + c] = e;
    }
  }
  if (!ldlt_factor(Mr, K)) ok = false;
  if (ok) ldlt_solve(Mr, K, z);
  for (int i = 0; i < N; ++i)
    for (int b = 0; b < K; ++b) qdd[i] += Q[i * N + C + b] * z[b];
  if (!ok) poison(qdd, N);
  if (lambda) {
    for (int i = 0; i < N; ++i) {
      r[i] = h[i];
      for (int l = 0; l < N; ++l) r[i] += M[i * N + l] * qdd[l];
    }
    for (int i = C - 1; i >= 0; --i) {
      S s = 0;
      for (int l = 0; l < N; ++l) s += Q[l * N + i] * r[l];
      for (int k = i + 1; k < C; ++k) s -= W[i * C + k] * lambda[k];
      lambda[i] = ok ? s / W[i * C + i] : quiet_nan<S>();
    }
  }
  return ok;
}

// templates/null_space_solve.hpp.in, null_space_solve: the solve in the coordinates scaled by
// d_i = sqrt(M_ii) (unit-invariant basis).
template <class S>
bool null_space_solve(const S* M, const S* h, const S* a, const S* gamma, S* qdd, S* lambda, int N, int C,
                      S* ws) {
  const int K = N - C;
  S* scaled = ws + (N * C + C * N + N * N + C + N * K + K * K + K + N);
  S* inv_d = scaled;   // N
  S* Ms = inv_d + N;   // N x N
  S* hs = Ms + N * N;  // N
  S* as = hs + N;      // C x N
  using std::sqrt;
  for (int i = 0; i < N; ++i) inv_d[i] = M[i * N + i] > S(0) ? S(1) / sqrt(M[i * N + i]) : S(1);
  for (int i = 0; i < N; ++i) {
    hs[i] = h[i] * inv_d[i];
    for (int l = 0; l < N; ++l) Ms[i * N + l] = M[i * N + l] * inv_d[i] * inv_d[l];
  }
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < N; ++i) as[j * N + i] = a[j * N + i] * inv_d[i];
  const bool ok = null_space_solve_scaled(Ms, hs, as, gamma, qdd, lambda, N, C, ws);
  for (int i = 0; i < N; ++i) qdd[i] *= inv_d[i];
  return ok;
}

}  // namespace maggi::run::detail

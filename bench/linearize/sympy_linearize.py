#!/usr/bin/python3
"""SymPy's constrained Linearizer on the n-trailer of the SymPy anchors (the same model as
models/ntrailer/ntrailer_N{N}.yaml), for bench/linearize/run.sh: KanesMethod with the lateral
wheel velocities as dependent speeds (the anchors' derive_kane, /work/shared/anchors/sympy/
ntrailer.py), then KanesMethod.linearize(A_and_B=True) at straight motion u1 = v = 1, all
headings 0, F = tau = 0, evaluated with the model file's parameter values; eigenvalues by NumPy.
Prints one line: times and the eigenvalues' largest real part (or what failed)."""
import math
import os
import re
import sys
import time

import numpy as np
import sympy as sm
import sympy.physics.mechanics as me

sys.path.insert(0, os.environ.get("MAGGI_SYMPY_ANCHORS", "/work/shared/anchors/sympy"))
import ntrailer as anchor  # noqa: E402  (Sys: the symbols of the anchors' model)

N = int(sys.argv[1])
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
values = {}
in_params = False
for line in open(os.path.join(root, f"models/ntrailer/ntrailer_N{N}.yaml")):
    if line.startswith("parameters:"):
        in_params = True
        continue
    if in_params:
        m = re.match(r"\s+(\w+):\s*([-0-9.eE]+)\s*$", line)
        if not m:
            break
        values[m.group(1)] = float(m.group(2))

t0 = time.perf_counter()
S = anchor.Sys(N)
q, th, L, s = S.q, S.th, S.L, S.s
qd = [qi.diff(anchor.t) for qi in q]
Nf = me.ReferenceFrame('N')
B = [Nf.orientnew(f'B{j}', 'Axis', [th[j], Nf.z]) for j in range(N + 1)]
O = me.Point('O')
O.set_vel(Nf, 0)
P = [O.locatenew('P0', q[0] * Nf.x + q[1] * Nf.y)]
P[0].set_vel(Nf, qd[0] * Nf.x + qd[1] * Nf.y)
for j in range(1, N + 1):
    Pj = P[j - 1].locatenew(f'P{j}', -L[j] * B[j].x)
    Pj.v2pt_theory(P[j - 1], Nf, B[j])
    P.append(Pj)
bodies = []
for j in range(N + 1):
    G = P[j].locatenew(f'G{j}', s[j] * B[j].x)
    G.v2pt_theory(P[j], Nf, B[j])
    bodies.append(me.RigidBody(f'body{j}', G, B[j], S.m[j], (me.inertia(B[j], 0, 0, S.J[j]), G)))
loads = [(P[0], S.F * B[0].x), (B[0], S.tau * Nf.z)]
kd = [S.u_ind[0] - (P[0].vel(Nf) & B[0].x), S.u_ind[1] - qd[2]]
kd += [S.u_dep[k] - (P[k].vel(Nf) & B[k].y) for k in range(N + 1)]
KM = me.KanesMethod(Nf, q_ind=q, u_ind=S.u_ind, u_dependent=S.u_dep, kd_eqs=kd,
                    velocity_constraints=list(S.u_dep))
KM.kanes_equations(bodies, loads)
t_derive = time.perf_counter() - t0

t1 = time.perf_counter()
op = {qi: 0 for qi in q}
op.update({S.u_ind[0]: 1, S.u_ind[1]: 0})
op.update({w: 0 for w in S.u_dep})
op.update({qi.diff(anchor.t): 0 for qi in q})
op[q[0].diff(anchor.t)] = 1
op.update({u.diff(anchor.t): 0 for u in S.u_ind + S.u_dep})
try:
    A, Bm, r = KM.linearize(op_point=op, A_and_B=True)
except Exception as e:  # noqa: BLE001 -- report what SymPy does
    print(f"Linearizer failed after {time.perf_counter() - t0:.1f} s: {type(e).__name__}: {e}")
    sys.exit(0)
t_lin = time.perf_counter() - t1

t2 = time.perf_counter()
subs = {sym: values[str(sym)] for sym in S.params if str(sym) in values}
subs.update({S.F: 0, S.tau: 0})
An = np.array(A.subs(subs).evalf(), dtype=float)
t_eval = time.perf_counter() - t2
if not np.all(np.isfinite(An)):
    print(f"{t_derive + t_lin + t_eval:.2f} s (derive {t_derive:.2f}, linearize {t_lin:.2f}, evaluate {t_eval:.2f}): "
          "A has NaN at the operating point")
    sys.exit(0)
lam = np.linalg.eigvals(An)
print(f"{t_derive + t_lin + t_eval:.2f} s (derive {t_derive:.2f}, linearize {t_lin:.2f}, evaluate {t_eval:.2f}); "
      f"A {An.shape[0]}x{An.shape[1]}, max Re(lambda) = {max(lam.real):.6g}, "
      f"nonzero: {' '.join(f'{z:.6g}' for z in sorted(lam, key=lambda z: (z.real, z.imag)) if abs(z) > 1e-9)}")

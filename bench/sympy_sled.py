#!/usr/bin/python3
"""SymPy sleigh: derivation -> count_ops/cse -> C99 codegen -> gcc -> C-loop time per call.

The anchor's sled.py only times derivations; this fills in the rest for the sleigh with exactly
the anchor's code: sled.derive_kane (KanesMethod, the anchor's set-up), the reaction-free 2x2
extraction of ntrailer.derive_kane, and ntrailer.py's own codegen wrapper (C_WRAPPER), C loop
(C_BENCH), `timed` and `percall`.  The compiled rhs(x, p, xdot) has x = (x, y, phi, u_v, u_w)
and p = (m, I, s, X, Y, M).

Usage: /usr/bin/python3 bench/sympy_sled.py --anchor-dir COPY --out FILE.json --builddir DIR
"""
import argparse
import ctypes
import json
import os
import statistics
import subprocess
import sys
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--anchor-dir', required=True, help='writable copy of anchors/sympy')
    ap.add_argument('--out', required=True)
    ap.add_argument('--builddir', required=True)
    ap.add_argument('--repeats', type=int, default=7)
    args = ap.parse_args()
    sys.path.insert(0, os.path.abspath(args.anchor_dir))
    import numpy as np
    import sympy as sm
    import sympy.physics.mechanics as me
    from sympy.core.cache import clear_cache
    import sled
    import ntrailer as nt
    t = me.dynamicsymbols._t

    records = {}

    def rec(k, v, **kw):
        records[k] = dict(value=v, **kw)
        print(f'  {k:28s} {v:.6g}' if isinstance(v, float) else f'  {k:28s} {v}', flush=True)

    def derive():
        res = sled.derive_kane(False)
        uv, uw, up = res['u']
        zero = {up: 0, up.diff(t): 0}
        kdd0 = {k: v.xreplace(zero) for k, v in res['kd'].items()}
        qdot = [kdd0[qi.diff(t)] for qi in res['q']]
        M2 = me.msubs(res['MM'][:2, :2], zero)
        f2 = me.msubs(res['ff'][:2, :], zero)
        return res, qdot, M2, f2

    times = []
    for _ in range(args.repeats):
        clear_cache()
        t0 = time.perf_counter()
        res, qdot, M2, f2 = derive()
        times.append(time.perf_counter() - t0)
    rec('derive_total_s', statistics.median(times), all=times,
        note='sled.derive_kane + 2x2 extraction, median, clear_cache() before each')

    x, y, phi = res['q']
    uv, uw, up = res['u']
    qs = sm.symbols('x y phi')
    us = sm.symbols('u_v u_w')
    m, I, s, X, Y, Mz = sm.symbols('m I s X Y M')
    params = [m, I, s, X, Y, Mz]
    d = dict(zip([x, y, phi, uv, uw], list(qs) + list(us)))
    qdot_s = [e.xreplace(d) for e in qdot]
    M2_s, f2_s = M2.xreplace(d), f2.xreplace(d)
    rec('count_ops_rhs_before_cse', nt.ops(qdot_s) + nt.ops(M2_s) + nt.ops(f2_s))
    repl, red = sm.cse(list(qdot_s) + list(M2_s) + list(f2_s))
    rec('count_ops_rhs_after_cse', nt.ops([r[1] for r in repl]) + nt.ops(red))
    repl, red = sm.cse(list(M2_s) + list(f2_s))
    rec('count_ops_Mf_after_cse', nt.ops([r[1] for r in repl]) + nt.ops(red))

    from sympy.utilities.codegen import codegen, C99CodeGen
    n, nx, nout = 3, 5, 9
    OUT = sm.MatrixSymbol('OUT', nout, 1)
    expr = sm.Matrix(list(qdot_s) + list(M2_s) + list(f2_s))

    def gen():
        return codegen(('mf', sm.Eq(OUT, expr)), code_gen=C99CodeGen(project='sled', cse=True),
                       argument_sequence=list(qs) + list(us) + params + [OUT],
                       header=False, empty=False, prefix='mf')
    [(cn, cc), (hn, hc)], times = nt.timed(gen)
    rec('c_codegen_s', statistics.median(times), all=times)
    b = os.path.abspath(args.builddir)
    os.makedirs(b, exist_ok=True)
    open(os.path.join(b, 'mf.c'), 'w').write(cc)
    open(os.path.join(b, 'mf.h'), 'w').write(hc)
    call = ', '.join([f'x[{i}]' for i in range(nx)] + [f'p[{i}]' for i in range(6)] + ['out'])
    open(os.path.join(b, 'rhs.c'), 'w').write(nt.C_WRAPPER % dict(n=n, nout=nout, call=call))
    open(os.path.join(b, 'bench.c'), 'w').write(nt.C_BENCH)
    so = os.path.join(b, 'libsled.so')
    cmd = ['gcc', '-O2', '-shared', '-fPIC', '-o', so] + [
        os.path.join(b, f) for f in ('mf.c', 'rhs.c', 'bench.c')] + ['-lm']
    _, times = nt.timed(lambda: subprocess.run(cmd, check=True))
    rec('c_compile_s', statistics.median(times), all=times)

    lib = ctypes.CDLL(so)
    dp = ctypes.POINTER(ctypes.c_double)
    lib.rhs.argtypes = [dp, dp, dp]
    lib.bench.argtypes = [dp, dp, dp, ctypes.c_long, ctypes.c_int]
    lib.bench.restype = ctypes.c_double
    err = 0.0
    for st in sled.random_states(20):
        xa = np.array([st['x'], st['y'], st['phi'], st['v'], st['w']])
        pa = np.array([st[k] for k in ('m', 'I', 's', 'X', 'Y', 'M')])
        out = np.zeros(nx)
        lib.rhs(xa.ctypes.data_as(dp), pa.ctypes.data_as(dp), out.ctypes.data_as(dp))
        vdot, wdot, _ = sled.paper(st)
        c, sn = np.cos(st['phi']), np.sin(st['phi'])
        ref = np.array([c * st['v'], sn * st['v'], st['w'], vdot, wdot])
        err = float(np.max([err, np.max(np.abs(out - ref))]))
    rec('verify_c_max_abs_err_vs_paper', err, states=20)

    st = sled.random_states(1)[0]
    xa = np.array([st['x'], st['y'], st['phi'], st['v'], st['w']])
    pa = np.array([st[k] for k in ('m', 'I', 's', 'X', 'Y', 'M')])
    out = np.zeros(nx)
    pp, op = pa.ctypes.data_as(dp), out.ctypes.data_as(dp)
    iters = 1000
    while True:                                 # the same calibration as ntrailer.py
        xb = xa.copy()
        dt = lib.bench(xb.ctypes.data_as(dp), pp, op, iters, nx)
        if dt > 0.2 or iters > 10**9:
            break
        iters = int(iters * max(2.0, 0.25 / max(dt, 1e-9)))
    vals = []
    for _ in range(7):
        xb = xa.copy()
        vals.append(lib.bench(xb.ctypes.data_as(dp), pp, op, iters, nx) / iters)
    rec('c_rhs_loop_percall_s', statistics.median(vals), min=min(vals), max=max(vals),
        batch=iters, note='ntrailer.py C_BENCH loop, median of 7 batches')
    with open(args.out, 'w') as fh:
        json.dump(dict(system='sled', method='kane', sympy=sm.__version__, so=so,
                       records=records), fh, indent=1)
    print('wrote', args.out)
    return 0 if err < 1e-9 else 1


if __name__ == '__main__':
    sys.exit(main())

#!/usr/bin/python3
"""SciPy's solve_ivp on maggi-gen's stiff and long-horizon scenes, against maggi-gen's reference.

The sleigh's reduced equations as a Python user writes them (models/sled_spring.yaml; the same
as tests/run/fixtures/sled_spring_hand.hpp), state (x, y, phi, v, w):
    x' = v cos(phi),  y' = v sin(phi),  phi' = w,
    v' = (X cos(phi) + Y sin(phi)) / m + s w^2,
    w' = (M - k phi - c w - m s v w) / I
  stiff      models/scenes/stiff.yaml: m 1, I 0.4, s 0.25, k 4000, c 40000, X 0.2, Y 0, M 40,
             (x, y, phi, v, w)(0) = (0, 0, 0.5, 0.3, 2), t_end 10, outputs every 0.1;
             Radau, BDF and LSODA with the analytic Jacobian (explicit methods are held to steps
             of ~3e-5 by stability, as maggi-gen's dopri5 is)
  sled_long  models/scenes/sled_long.yaml: the free sleigh (k = c = X = Y = M = 0) with s = 1e-4,
             (0, 0, 0, 0.3, 2), t_end 10^4, outputs every 1; RK45, DOP853, LSODA
The reference is maggi-gen's (a long-double run or the closed form, checked against a second
one), read from `maggi-gen work-precision SCENE --reference-out REF.csv`: the same reference and the
same error measure as maggi-gen's table (max |x - x_ref| over the output grid and all five
states). atol = 1e-3 rtol, as work_precision_sled.py. Wall = median of --repeats runs, with the
min and max; as in maggi-gen's sweep, a run over --max-seconds / 4 is timed once and a method is
not tightened further once a run takes over --max-seconds (5 s). Writes DIR/scipy_SCENE.csv.

Run: /usr/bin/python3 bench/work_precision/scipy_scene.py stiff REF.csv --out DIR [--repeats N]
"""
import argparse, csv, math, os, statistics, time
import numpy as np
from scipy.integrate import solve_ivp

SCENES = {
    "stiff": dict(p=dict(m=1.0, I=0.4, s=0.25, k=4000.0, c=40000.0, X=0.2, Y=0.0, M=40.0),
                  x0=[0.0, 0.0, 0.5, 0.3, 2.0], methods=["Radau", "BDF", "LSODA"], rtols=range(3, 11)),
    "sled_long": dict(p=dict(m=1.0, I=0.4, s=0.0001, k=0.0, c=0.0, X=0.0, Y=0.0, M=0.0),
                      x0=[0.0, 0.0, 0.0, 0.3, 2.0], methods=["RK45", "DOP853", "LSODA"], rtols=range(3, 14)),
}


def equations(p):
    m, I, s, k, c, X, Y, M = (p[n] for n in ("m", "I", "s", "k", "c", "X", "Y", "M"))

    def rhs(t, z):
        _, _, phi, v, w = z
        cp, sp = math.cos(phi), math.sin(phi)
        return [v * cp, v * sp, w, (X * cp + Y * sp) / m + s * w * w, (M - k * phi - c * w - m * s * v * w) / I]

    def jac(t, z):
        _, _, phi, v, w = z
        cp, sp = math.cos(phi), math.sin(phi)
        return [[0, 0, -sp * v, cp, 0], [0, 0, cp * v, sp, 0], [0, 0, 0, 0, 1],
                [0, 0, (-sp * X + cp * Y) / m, 0, 2 * s * w], [0, 0, -k / I, -m * s * w / I, (-c - m * s * v) / I]]

    return rhs, jac


def read_reference(path):
    with open(path) as fh:
        rows = list(csv.reader(l for l in fh if not l.startswith("#")))
    names = rows[0]
    assert names[1:] == ["x", "y", "phi", "v", "w"], f"unexpected states {names[1:]}"
    data = np.array([[float(c) for c in r] for r in rows[1:]])
    return data[:, 0], data[:, 1:]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scene", choices=sorted(SCENES))
    ap.add_argument("reference")
    ap.add_argument("--out", default=".")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--max-seconds", type=float, default=5.0,
                    help="stop tightening a method once one run takes longer (maggi-gen's sweep: 5 s)")
    a = ap.parse_args()
    sc = SCENES[a.scene]
    times, ref = read_reference(a.reference)
    rhs, jac = equations(sc["p"])
    rows = []
    for method in sc["methods"]:
        for e in sc["rtols"]:
            rtol = 10.0 ** -e
            kw = dict(jac=jac) if method in ("Radau", "BDF", "LSODA") and a.scene == "stiff" else {}
            walls = []
            for _ in range(a.repeats):
                t0 = time.perf_counter()
                sol = solve_ivp(rhs, (times[0], times[-1]), sc["x0"], method=method, rtol=rtol, atol=rtol * 1e-3,
                                t_eval=times, **kw)
                walls.append(time.perf_counter() - t0)
                if walls[-1] > a.max_seconds / 4:  # slow: one sample is enough (as maggi-gen's sweep)
                    break
            err = float(np.max(np.abs(sol.y.T - ref))) if sol.success else float("inf")
            rows.append(dict(method=method, rtol=rtol, max_error=err, wall_s=statistics.median(walls),
                             wall_min_s=min(walls), wall_max_s=max(walls), nfev=sol.nfev, njev=sol.njev,
                             success=sol.success))
            too_slow = statistics.median(walls) > a.max_seconds
            print(f"{method:7s} rtol={rtol:.0e}  error={err:.3e}  wall={statistics.median(walls)*1e3:9.2f} ms "
                  f"[{min(walls)*1e3:.2f} .. {max(walls)*1e3:.2f}]  nfev={sol.nfev} njev={sol.njev}", flush=True)
            if too_slow:  # tighter tolerances of this method cost more still
                break
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, f"scipy_{a.scene}.csv"), "w", newline="") as fh:
        wtr = csv.DictWriter(fh, fieldnames=list(rows[0]))
        wtr.writeheader()
        wtr.writerows(rows)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Time to reach a maximum error, maggi-gen vs SciPy, from the two work-precision CSVs.

For each error level and method: the fastest setting (tolerance or step) whose maximum error over
the 201 output times and all five states is at or below the level (the SciPy script's rule).
Prints a Markdown table and the ratios SciPy / maggi-gen for comparable methods."""
import csv
import sys

LEVELS = (1e-4, 1e-8, 1e-12)
MAGGI = ["rk4", "dopri5", "rkf78", "bulirsch_stoer", "rosenbrock4", "cvode_adams", "cvode_bdf"]
SCIPY = ["RK45", "DOP853", "LSODA", "Radau"]
# comparable pairs: same method (Dormand-Prince 5(4)), high order explicit, implicit stiff
PAIRS = [("RK45", "dopri5"), ("DOP853", "rkf78"), ("DOP853", "bulirsch_stoer"), ("Radau", "rosenbrock4"),
         ("LSODA", "cvode_adams"), ("BDF", "cvode_bdf"), ("LSODA", "cvode_bdf")]


def best_times(rows, nfev_key, ok):
    """{(method, level): (wall ms, rhs evaluations) of the fastest setting reaching level}"""
    out = {}
    for level in LEVELS:
        for r in rows:
            if not ok(r):
                continue
            err, wall = float(r["max_error"]), float(r["wall_s"]) * 1e3
            key = (r["method"], level)
            if err <= level and wall < out.get(key, (float("inf"), 0))[0]:
                out[key] = (wall, int(r[nfev_key]))
    return out


def fmt(ms):
    return "-" if ms is None else (f"{ms:.3f} ms" if ms < 1 else f"{ms:.2f} ms")


def main():
    maggi_csv, scipy_csv = sys.argv[1], sys.argv[2]
    global MAGGI, SCIPY, PAIRS
    with open(maggi_csv) as fh:
        # skip the '#' line (scene, load); rows at the reference floor are not accuracy
        mrows = list(csv.DictReader(l for l in fh if not l.startswith("#")))
        maggi = best_times(mrows, "rhs_evals", lambda r: r["status"] == "ok" and r.get("max_at_floor", "0") == "0")
    with open(scipy_csv) as fh:
        srows = list(csv.DictReader(fh))
        scipy = best_times(srows, "nfev", lambda r: r["success"] == "True")
    # the methods the two runs have (the sled's run has all; the stiff and long scenes a subset)
    MAGGI = [m for m in MAGGI if any(r["method"] == m for r in mrows)]
    SCIPY = [m for m in dict.fromkeys(r["method"] for r in srows)]
    PAIRS = [(s, m) for s, m in PAIRS if s in SCIPY and m in MAGGI]
    g = lambda d, m, l: d[(m, l)][0] if (m, l) in d else None
    n = lambda d, m, l: str(d[(m, l)][1]) if (m, l) in d else "-"
    print("time to reach a maximum error (median wall time of the fastest setting that reaches it)\n")
    print("| max error | " + " | ".join(f"maggi {m}" for m in MAGGI) + " | " + " | ".join(f"SciPy {m}" for m in SCIPY) + " |")
    print("|---" * (1 + len(MAGGI) + len(SCIPY)) + "|")
    for level in LEVELS:
        cells = [fmt(g(maggi, m, level)) for m in MAGGI] + [fmt(g(scipy, m, level)) for m in SCIPY]
        print(f"| {level:.0e} | " + " | ".join(cells) + " |")
    print("\nright-hand-side evaluations of those settings\n")
    print("| max error | " + " | ".join(MAGGI) + " | " + " | ".join(SCIPY) + " |")
    print("|---" * (1 + len(MAGGI) + len(SCIPY)) + "|")
    for level in LEVELS:
        print(f"| {level:.0e} | " + " | ".join([n(maggi, m, level) for m in MAGGI] + [n(scipy, m, level) for m in SCIPY]) + " |")
    print("\nratio SciPy / maggi-gen (how many times faster maggi-gen is)\n")
    print("| max error | " + " | ".join(f"{s} / {m}" for s, m in PAIRS) + " | best SciPy / best maggi-gen |")
    print("|---" * (2 + len(PAIRS)) + "|")
    for level in LEVELS:
        cells = []
        for s, m in PAIRS:
            a, b = g(scipy, s, level), g(maggi, m, level)
            cells.append("-" if a is None or b is None else f"{a / b:.0f}x")
        bs = [v[0] for (m, l), v in scipy.items() if l == level]
        bm = [v[0] for (m, l), v in maggi.items() if l == level]
        best = "-" if not bs or not bm else f"{min(bs) / min(bm):.0f}x"
        print(f"| {level:.0e} | " + " | ".join(cells) + f" | {best} |")


if __name__ == "__main__":
    main()

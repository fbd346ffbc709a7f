#!/usr/bin/env python3
"""Issue 11, item 5: one model written with quasi_velocities and with dependent: (the Hadamard
form), side by side in one run. For each pair, maggi-gen runs alternately on the two files
(--repeat times each) and the median derivation time (the derive stage, from --stats), the
whole model -> header time and the operations after CSE (rhs, reactions) are printed with the
ratios Hadamard / quasi-velocities. With --before PATH (e.g. the main branch's binary) the same
is measured for that binary too, so the old Hadamard path (a_D^{-1} formed symbolically) is
compared in the same run. Never passes or fails on time; prints the load average before and after.

  bench/hadamard/run.py [--maggi-gen build/maggi-gen] [--before PATH] [--repeat 5] [--outdir DIR]
                        [--timeout 120]
The n-trailer pairs are models/ntrailer/ntrailer_N{4,8}.yaml with x' and th0' independent, written
both ways into OUTDIR.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAIRS = [  # (quasi-velocities, Hadamard): the same bodies, constraints and forces
    ("vehicle", "vehicle_dependent"),
    ("fourbar_cartesian", "fourbar_cartesian_dependent"),
    ("sled", "sled_dependent"),  # different independent speeds (v, w vs x', phi')
    ("ntrailer_q_N4", "ntrailer_dep_N4"),  # written into OUTDIR by ntrailer_pair
    ("ntrailer_q_N8", "ntrailer_dep_N8"),
]


def ntrailer_pair(n, outdir):
    """models/ntrailer/ntrailer_N{n}.yaml with the independent speeds x' and th0', once as
    quasi-velocities and once as dependent: [y, th1, ..., thN] (the Hadamard form)."""
    with open(os.path.join(ROOT, "models", "ntrailer", f"ntrailer_N{n}.yaml")) as f:
        text = f.read()
    body = text[: text.index("quasi_velocities:")]
    quasi = body.replace(f"name: ntrailer_N{n}", f"name: ntrailer_q_N{n}") + \
        "quasi_velocities:\n  xd: \"x'\"\n  w: \"th0'\"\n"
    dep = body.replace(f"name: ntrailer_N{n}", f"name: ntrailer_dep_N{n}") + \
        "dependent: [y, " + ", ".join(f"th{i}" for i in range(1, n + 1)) + "]\n"
    for name, t in ((f"ntrailer_q_N{n}", quasi), (f"ntrailer_dep_N{n}", dep)):
        with open(os.path.join(outdir, name + ".yaml"), "w") as f:
            f.write(t)


def run(gen, model, outdir, tag, timeout):
    stats = os.path.join(outdir, f"{model}_{tag}.json")
    out = os.path.join(outdir, f"{model}_{tag}.hpp")
    path = os.path.join(ROOT, "models", model + ".yaml")
    if model.startswith("ntrailer_"):
        path = os.path.join(outdir, model + ".yaml")
    try:
        r = subprocess.run([gen, path, "-q", "-o", out, "--stats", stats], capture_output=True, text=True,
                           timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, f"timed out after {timeout} s"
    if r.returncode != 0:
        return None, r.stderr.strip().splitlines()[0] if r.stderr else "failed"
    with open(stats) as f:
        return json.load(f), None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--maggi-gen", default=os.path.join(ROOT, "build", "maggi-gen"))
    ap.add_argument("--before", default=None)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--outdir", default=os.path.join(ROOT, "build-bench", "hadamard"))
    ap.add_argument("--timeout", type=float, default=120, help="seconds per maggi-gen run")
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    for n in (4, 8):
        ntrailer_pair(n, a.outdir)
    print("load before:", open("/proc/loadavg").read().split()[:3])
    binaries = [("this", a.maggi_gen)] + ([("before", a.before)] if a.before else [])
    rows = []
    for tag, gen in binaries:
        for quasi, dep in PAIRS:
            samples = {quasi: [], dep: []}
            errors = {}
            for _ in range(a.repeat):
                for model in (quasi, dep):  # alternate, so both see the same load
                    if model in errors:
                        continue  # a failure or a time-out repeats: once is enough
                    s, err = run(gen, model, a.outdir, tag, a.timeout)
                    if s is None:
                        errors[model] = err
                    else:
                        samples[model].append(s)
            rec = {"binary": tag, "quasi": quasi, "hadamard": dep}
            for side, model in (("q", quasi), ("h", dep)):
                ss = samples[model]
                if not ss:
                    rec[side] = None
                    rec[side + "_error"] = errors.get(model)
                    continue
                rec[side] = {
                    "derive_s": statistics.median(x["derive_s"] for x in ss),
                    "total_s": statistics.median(x["total_s"] for x in ss),
                    "rhs_ops": ss[0]["ops_after_cse"],
                    "reactions_ops": ss[0]["ops_reactions"],
                    "strategy": ss[0]["strategy"],
                }
            rows.append(rec)
    fmt = "{:<7} {:<28} {:>10} {:>10} {:>7} {:>10} {:>10} {:>7} {:>8} {:>8} {:>7}"
    print(fmt.format("binary", "Hadamard model", "derive H", "derive Q", "H/Q", "total H", "total Q", "H/Q",
                     "rhs H", "rhs Q", "H/Q"))
    for r in rows:
        q, h = r["q"], r["h"]
        if q is None or h is None:
            print(f"{r['binary']:<7} {r['hadamard']:<28} failed: {r.get('h_error') or r.get('q_error')}")
            continue
        print(fmt.format(r["binary"], r["hadamard"], f"{h['derive_s']:.4f}", f"{q['derive_s']:.4f}",
                         f"{h['derive_s'] / q['derive_s']:.2f}", f"{h['total_s']:.3f}", f"{q['total_s']:.3f}",
                         f"{h['total_s'] / q['total_s']:.2f}", h["rhs_ops"], q["rhs_ops"],
                         f"{h['rhs_ops'] / q['rhs_ops']:.2f}"))
    print("load after:", open("/proc/loadavg").read().split()[:3])
    with open(os.path.join(a.outdir, "hadamard.json"), "w") as f:
        json.dump(rows, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env bash
# Sweep throughput (issue 17): 10,000 sled runs and 1,000 n-trailer N = 8 runs through
# `maggi-gen sweep` with 1 and 2 threads and 2 MPI ranks, side by side in one run, against
#   - a loop of single `maggi-gen simulate` processes (a few timed, extrapolated: said so),
#   - the same sled study with SciPy's solve_ivp (RK45, the scene's tolerances) over the anchor's
#     hand-written sleigh rhs (/work/shared/anchors/scipy/work_precision_sled.py; a subset timed),
# and a 64-rank projection from the measured per-run cost, start-up and bytes gathered per run.
# A benchmark, not a test: it checks only that the three tables agree (but wall_s).
# and an eigenvalue study: 10,000 linearizations of the upright rolling disk (rolling_disk_linearize.yaml)
# through `maggi-gen sweep --linearize` at 1 and 2 threads (and 2 MPI ranks), beside one
# `maggi-gen linearize --sweep spin_rate=0.1:10:1000` process (1,000 points of one radius: the same
# linearizations plus its branch following and root finding for the critical values).
#   bench/sweep/run.sh [--build-dir build] [--simulate-loop K] [--scipy-runs K] [--eigen-only]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build loop=10 scipy=300 eigen_only=0
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --simulate-loop) loop=$2; shift 2 ;;
    --scipy-runs) scipy=$2; shift 2 ;;
    --eigen-only) eigen_only=1; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
cmake --build "$build" --target maggi-gen --parallel 2 >/dev/null
exec /usr/bin/python3 - "$build/maggi-gen" "$loop" "$scipy" "$eigen_only" <<'PY'
import math, os, re, shutil, subprocess, sys, tempfile, time

gen, loop, scipy_runs, eigen_only = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4] == "1"
work = tempfile.mkdtemp(prefix="sweep_bench.")
env = dict(os.environ, MAGGI_CACHE_DIR=os.path.join(work, "cache"))
mpirun = shutil.which("mpirun")

def timed(args):
    t0 = time.perf_counter()
    p = subprocess.run(args, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} failed ({p.returncode}): {p.stderr.decode()}")
    return wall

def rows(path):
    return [l for l in open(path) if not l.startswith("#")]

def strip_wall(path):
    return [l.rsplit(",", 1)[0] for l in open(path)]

def one_run_scene(scene):
    """The scene with a one-run sweep: the start-up cost of a sweep process (session, model load)."""
    text = open(scene).read().split("sweep:")[0]
    first = re.search(r"^  (parameters|inputs|initial):\n    (\w+):", open(scene).read().split("sweep:")[1], re.M)
    path = os.path.join(os.path.dirname(scene), ".one_run_" + os.path.basename(scene))
    with open(path, "w") as f:
        f.write(text + f"sweep:\n  {first.group(1)}:\n    {first.group(2)}: {{values: [1]}}\n")
    return path

results = []
print(f"load before: {os.popen('uptime').read().strip()}")
studies = [] if eigen_only else [("bench/sweep/sled.yaml", "sled"), ("bench/sweep/ntrailer_N8.yaml", "ntrailer N = 8")]
for scene, study in studies:
    timed([gen, "simulate", scene, "--backend", "compiled", "-q"])  # compile once (not timed)
    out = {k: os.path.join(work, f"{study[:4]}_{k}.csv") for k in ["t1", "t2", "mpi"]}
    w1 = timed([gen, "sweep", scene, "--backend", "compiled", "--threads", "1", "-o", out["t1"], "-q"])
    w2 = timed([gen, "sweep", scene, "--backend", "compiled", "--threads", "2", "-o", out["t2"], "-q"])
    wm = math.nan
    if mpirun:
        wm = timed([mpirun, "-n", "2", "--oversubscribe", "--allow-run-as-root", "-x", "MAGGI_CACHE_DIR", gen, "sweep",
                    scene, "--backend", "compiled", "--threads", "1", "-o", out["mpi"], "-q"])
        assert strip_wall(out["mpi"]) == strip_wall(out["t1"]), "MPI and 1-thread tables differ"
    assert strip_wall(out["t2"]) == strip_wall(out["t1"]), "1- and 2-thread tables differ"
    table = rows(out["t1"])
    header, data = table[0].strip().split(","), table[1:]
    n = len(data)
    ok = sum(1 for l in data if ",ok," in l)
    run_s = sum(float(l.rsplit(",", 1)[1]) for l in data)  # the runs' own times (1 thread)
    one = one_run_scene(scene)
    startup = min(timed([gen, "sweep", one, "--backend", "compiled", "--threads", "1", "-o", os.path.join(work, "one.csv"), "-q"])
                  for _ in range(3))
    os.remove(one)
    bytes_per_row = sum(len(l) for l in data) / n
    # a loop of simulate processes: `loop` of them timed, each with one row's values via --set
    cols = [c for c in header[1:header.index("status")]]
    walls = []
    for l in data[:loop]:
        f = l.split(",")
        sets = []
        for c, v in zip(cols, f[1:]):
            if c.startswith("initial."): sets += ["--set", f"{c[8:]}={v}"]
            elif study == "sled": sets += ["--set", f"{c}={v}"]
        # (an input is not a --set: the n-trailer loop runs the scene's own F with the row's v)
        walls.append(timed([gen, "simulate", scene, "--backend", "compiled", "-q"] + sets))
    loop_per_run = sum(walls) / len(walls)
    r = dict(study=study, n=n, ok=ok, w1=w1, w2=w2, wm=wm, loop=loop_per_run, startup=startup,
             per_run=run_s / n, bytes=bytes_per_row, t1=out["t1"])
    # SciPy: the same points (m, initial w from the table), solve_ivp RK45 at the scene's rtol/atol
    if study == "sled":
        code = r'''
import math, sys, time
import numpy as np
from scipy.integrate import solve_ivp
path, k = sys.argv[1], int(sys.argv[2])
pts = [l.split(",") for l in open(path) if not l.startswith("#")][1:k + 1]
I, s = 0.4, 0.25
times = np.linspace(0, 20, 201)
t0 = time.perf_counter()
nfev = 0
for p in pts:
    m, w0 = float(p[1]), float(p[2])
    # the anchor's hand-written rhs (work_precision_sled.py), with this run's m
    def rhs(t, z):
        _, _, phi, v, w = z
        return [v * math.cos(phi), v * math.sin(phi), w, s * w * w, -(m * s / I) * v * w]
    sol = solve_ivp(rhs, (0, 20), [0, 0, 0, 0.3, w0], method="RK45", rtol=1e-10, atol=1e-13, t_eval=times)
    nfev += sol.nfev
print((time.perf_counter() - t0) / len(pts), nfev / len(pts))
'''
        p = subprocess.run(["/usr/bin/python3", "-c", code, out["t1"], str(scipy_runs)], capture_output=True, text=True, check=True)
        r["scipy"], r["scipy_nfev"] = map(float, p.stdout.split())
        r["rhs_per_run"] = sum(int(l.split(",")[-3]) for l in data) / n
    results.append(r)

# The eigenvalue study: sweep --linearize at 1 and 2 threads (and 2 ranks) against one linearize
# process sweeping 1,000 spin rates of one radius (its own timer: the linearizations, the branch
# following and the critical values' root finding, without the process start-up)
eig = {}
scene = "bench/sweep/rolling_disk_linearize.yaml"
timed([gen, "sweep", scene, "--linearize", "--backend", "compiled", "--threads", "1", "-o", os.path.join(work, "e0.csv"), "-q"])  # compile
for k in ["t1", "t2", "mpi"]:
    eig[k] = os.path.join(work, f"eig_{k}.csv")
def timed_work(args):
    """Whole-process wall time and the sweep's own `work` timer (the runs and the gather, no start-up)."""
    t0 = time.perf_counter()
    p = subprocess.run(args, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return wall, float(re.search(r"work +(?:\d+ rhs evaluations, )?([0-9.]+) s", p.stdout).group(1))
eig["w1"], eig["k1"] = timed_work([gen, "sweep", scene, "--linearize", "--backend", "compiled", "--threads", "1", "-o", eig["t1"]])
eig["w2"], eig["k2"] = timed_work([gen, "sweep", scene, "--linearize", "--backend", "compiled", "--threads", "2", "-o", eig["t2"]])
assert strip_wall(eig["t2"]) == strip_wall(eig["t1"]), "1- and 2-thread eigenvalue tables differ"
eig["wm"] = eig["km"] = math.nan
if mpirun:
    eig["wm"], eig["km"] = timed_work([mpirun, "-n", "2", "--oversubscribe", "--allow-run-as-root", "-x", "MAGGI_CACHE_DIR", gen,
                                       "sweep", scene, "--linearize", "--backend", "compiled", "--threads", "1", "-o", eig["mpi"]])
    assert strip_wall(eig["mpi"]) == strip_wall(eig["t1"]), "MPI and 1-thread eigenvalue tables differ"
edata = rows(eig["t1"])[1:]
eig["n"] = len(edata)
eig["per_run"] = sum(float(l.rsplit(",", 1)[1]) for l in edata) / len(edata)
eig["stab"] = {c: sum(1 for l in edata if f",ok,{c}," in l) for c in ["stable", "marginal", "unstable"]}
t0 = time.perf_counter()
p = subprocess.run([gen, "linearize", "models/scenes/linearize/rolling_disk_upright.yaml", "-q",
                    "--sweep", "spin_rate=0.1:10:1000"], env=env, capture_output=True, text=True, check=True)
eig["lin_wall"] = time.perf_counter() - t0
eig["lin_s"] = float(re.search(r"1000 points, \d+ branches: ([0-9.]+) s", p.stdout).group(1))
eig["lin_crit"] = re.search(r"critical  spin_rate = ([0-9.]+)", p.stdout).group(1)

print(f"load after: {os.popen('uptime').read().strip()}")
print()
print(f"eigenvalue study: {eig['n']} runs of sweep --linearize (rolling disk, 100 radii x 100 spin rates; "
      f"{eig['stab']['unstable']} unstable, {eig['stab']['marginal']} marginal, {eig['stab']['stable']} stable)")
print("runs/s: the sweep's own timer (the runs and the gather), in brackets the whole process (start-up included)")
print(f"| sweep --linearize 1 thread | 2 threads | 2 MPI ranks | per run (rows' wall_s, 1 thread) | "
      f"linearize --sweep (1,000 points, one process) |")
print("|---|---|---|---|---|")
print(f"| {eig['n'] / eig['k1']:.0f} runs/s ({eig['n'] / eig['w1']:.0f}, {eig['w1']:.2f} s) | "
      f"{eig['n'] / eig['k2']:.0f} runs/s ({eig['n'] / eig['w2']:.0f}, {eig['w2']:.2f} s) | "
      f"{eig['n'] / eig['km']:.0f} runs/s ({eig['n'] / eig['wm']:.0f}, {eig['wm']:.2f} s) | {eig['per_run'] * 1e6:.0f} us | "
      f"{1000 / eig['lin_s']:.0f} points/s ({1000 / eig['lin_wall']:.0f}, {eig['lin_wall']:.2f} s; its sweep timer "
      f"{eig['lin_s']:.3f} s: {eig['lin_s'] * 1e3:.0f} us a point, branch following and the critical value "
      f"{eig['lin_crit']} included) |")
if eigen_only:
    shutil.rmtree(work)
    sys.exit(0)
print()
print("| study | runs | 1 thread | 2 threads | 2 MPI ranks | simulate loop (extrapolated) | sweep 1 thread / loop |")
print("|---|---|---|---|---|---|---|")
for r in results:
    print(f"| {r['study']} | {r['n']} ({r['ok']} ok) | {r['n'] / r['w1']:.0f} runs/s ({r['w1']:.2f} s) | "
          f"{r['n'] / r['w2']:.0f} runs/s ({r['w2']:.2f} s) | {r['n'] / r['wm']:.0f} runs/s ({r['wm']:.2f} s) | "
          f"{1 / r['loop']:.1f} runs/s ({r['loop'] * 1e3:.0f} ms a process, {loop} timed: {r['loop'] * r['n']:.0f} s for all) | "
          f"{r['loop'] * r['n'] / r['w1']:.0f}x |")
print()
for r in results:
    print(f"{r['study']}: per-run cost {r['per_run'] * 1e3:.3f} ms (the rows' wall_s, 1 thread), start-up "
          f"{r['startup']:.2f} s (a one-run sweep), {r['bytes']:.0f} bytes gathered per run")
    if "scipy" in r:
        print(f"  SciPy solve_ivp RK45 (rtol 1e-10, atol 1e-13, the same points, {scipy_runs} timed): "
              f"{r['scipy'] * 1e3:.2f} ms a run, {r['scipy_nfev']:.0f} rhs evaluations; maggi-gen dopri5 "
              f"{r['per_run'] * 1e3:.3f} ms, {r['rhs_per_run']:.0f} rhs evaluations: {r['scipy'] / r['per_run']:.0f}x")
print()
# Projection (not a measurement): K ranks, each its start-up, then N/K runs at the measured per-run
# cost, then the gather of N rows at an assumed 1 GB/s into rank 0 and 10 us latency per rank.
print("64-rank projection (1 thread a rank; start-up + N c / K + N b / 1 GB/s + K 10 us; assumed interconnect):")
for r in results:
    for N in [r["n"], 1_000_000]:
        t1 = r["startup"] + N * r["per_run"]
        t64 = r["startup"] + N * r["per_run"] / 64 + N * r["bytes"] / 1e9 + 64 * 1e-5
        print(f"  {r['study']}, {N} runs: 1 rank {t1:.1f} s, 64 ranks {t64:.2f} s ({t1 / t64:.0f}x; the gather "
              f"{N * r['bytes'] / 1e6:.1f} MB, {N * r['bytes'] / 1e9 * 1e3:.1f} ms)")
shutil.rmtree(work)
PY

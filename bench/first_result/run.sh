#!/usr/bin/env bash
# Time to the first result (issue 11): wall and CPU time of `maggi-gen simulate` per scene, cold
# (empty cache) and warm, before (--backend compiled: g++ on the emitted header, waited for) and
# after (--backend auto: the tape evaluator at once, the compile in the background), and the time
# to the first CSV row; side by side in one run. A benchmark, not a test.
#   bench/first_result/run.sh [--build-dir build] [--before OLD_MAGGI_GEN] [--wait-load L [--wait-max S]]
#                             [--instructions] [SCENE.yaml ...]
# --before adds a column for another maggi-gen binary (e.g. one built from main before issue 11,
# which compiles every kernel in double and long double), run cold on its own empty cache.
# The figures to compare on a loaded machine are the CPU seconds (user + sys of maggi-gen and the
# compiler it waits for) and, with --instructions, the instructions of the cold interpreted run
# (maggi-gen alone: parse, derive, optimize, emit, tape, integration; valgrind --tool=callgrind,
# ASLR off as maggi-gen's own re-exec sets it; ~50x slower, so N = 32 takes minutes of CPU). For a
# quiet-machine run, --wait-load L waits before each scene (at most S s, default 1800) until the
# 1-min load average is below L; the load is printed before and after each scene either way, with
# the commit, the compiler and the core count.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=build before="" wait_load="" wait_max=1800 instructions=""
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) build=$2; shift 2 ;;
    --before) before=$2; shift 2 ;;
    --wait-load) wait_load=$2; shift 2 ;;
    --wait-max) wait_max=$2; shift 2 ;;
    --instructions) instructions=1; shift ;;
    *) break ;;
  esac
done
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(models/scenes/sled_free.yaml bench/first_result/scenes/ntrailer_N8.yaml bench/first_result/scenes/ntrailer_N16.yaml bench/first_result/scenes/ntrailer_N32.yaml)
cmake --build "$build" --target maggi-gen --parallel 2 >/dev/null
export FR_COMMIT FR_CXX
FR_COMMIT=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet HEAD 2>/dev/null || echo +dirty)
FR_CXX=$(${CXX:-g++} --version | head -1)
exec python3 - "$build/maggi-gen" "$before" "$wait_load" "$wait_max" "$instructions" "${scenes[@]}" <<'PY'
import glob, os, re, shutil, subprocess, sys, tempfile, time

gen, before, wait_load, wait_max, instructions, scenes = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), sys.argv[5], sys.argv[6:]
work = tempfile.mkdtemp(prefix="first_result.")

def run(binary, scene, cache, backend, csv):
    """Wall and CPU (user + sys) seconds of one simulate run, and the time its CSV got a first row."""
    env = dict(os.environ, MAGGI_CACHE_DIR=cache)
    args = [binary, "simulate", scene, "-o", csv, "-q"] + (["--backend", backend] if backend else [])
    if os.path.exists(csv): os.remove(csv)
    t0 = time.perf_counter()
    p = subprocess.Popen(args, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    first = None
    while p.poll() is None:
        if first is None and os.path.exists(csv):
            with open(csv) as f:
                if len(f.read(1 << 16).splitlines()) >= 2: first = time.perf_counter() - t0
        time.sleep(0.002)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} failed ({p.returncode}): {p.stderr.read().decode()}")
    if first is None: first = wall  # written at the very end (simulate writes the CSV after the run)
    return wall, first

def cpu_of(fn):
    r0 = os.times()
    out = fn()
    r1 = os.times()
    return out, (r1.children_user - r0.children_user) + (r1.children_system - r0.children_system)

def wait_background(cache, limit=1800):
    """Seconds until the background compile has left a model.so in the cache (0 if there is one)."""
    t0 = time.perf_counter()
    while not glob.glob(os.path.join(cache, "*", "model.so")):
        if time.perf_counter() - t0 > limit: return float("nan")
        time.sleep(0.05)
    return time.perf_counter() - t0

def load(): return open("/proc/loadavg").read().split()[0]

def wait_quiet():
    """With --wait-load: wait (at most --wait-max s) until the 1-min load average is below it."""
    if not wait_load: return
    t0 = time.perf_counter()
    while float(load()) >= float(wait_load) and time.perf_counter() - t0 < wait_max: time.sleep(5)

def instructions_of(scene, cache, csv):
    """Instructions of a cold interpreted simulate (maggi-gen alone; callgrind's "Collected")."""
    env = dict(os.environ, MAGGI_CACHE_DIR=cache, MAGGI_NO_REEXEC="1")
    args = ["setarch", "-R", "valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null",
            gen, "simulate", scene, "-o", csv, "-q", "--backend", "interpreted"]
    p = subprocess.run(args, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    m = re.search(r"Collected : (\d+)", p.stderr)
    if p.returncode != 0 or not m: sys.exit(f"{' '.join(args)} failed ({p.returncode}): {p.stderr[-2000:]}")
    return int(m.group(1))

print(f"first-result benchmark: {gen} (commit {os.environ.get('FR_COMMIT')}); {os.environ.get('FR_CXX')}; "
      f"machine load (1 min) {load()}; {os.cpu_count()} cores")
rows = []
for scene in scenes:
    name = os.path.splitext(os.path.basename(scene))[0]
    d = os.path.join(work, name)
    os.makedirs(d)
    csv = os.path.join(d, "out.csv")
    r = {"scene": name}
    wait_quiet()
    r["load"] = load()
    if before:
        (w, _), c = cpu_of(lambda: run(before, scene, os.path.join(d, "cache-old"), "", csv))
        r["old cold"] = (w, c)
    (w, _), c = cpu_of(lambda: run(gen, scene, os.path.join(d, "cache-compiled"), "compiled", csv))
    r["compiled cold"] = (w, c)
    (w, _), c = cpu_of(lambda: run(gen, scene, os.path.join(d, "cache-compiled"), "compiled", csv))
    r["compiled warm"] = (w, c)
    cache = os.path.join(d, "cache-auto")
    (w, first), c = cpu_of(lambda: run(gen, scene, cache, "auto", csv))
    r["auto cold"] = (w, c)
    r["first row"] = first
    # the detached compile goes on after the run: wait for it (it would load the next runs)
    r["background"] = w + wait_background(cache)
    (w, _), c = cpu_of(lambda: run(gen, scene, cache, "auto", csv))
    r["auto warm"] = (w, c)
    if instructions: r["instructions"] = instructions_of(scene, os.path.join(d, "cache-valgrind"), csv)
    r["load after"] = load()
    rows.append(r)
    print(f"  {name}: done (load {r['load']} before, {r['load after']} after)", flush=True)

cols = (["old cold"] if before else []) + ["compiled cold", "compiled warm", "auto cold", "auto warm"]
print()
print("wall s (CPU s of the process: user + sys) per scene; cold = empty cache")
head = f"{'scene':<14}" + "".join(f"{c:>20}" for c in cols) + f"{'1st CSV row':>13}{'bg compile':>12}{'cold before/after':>19}"
head += f"{'CPU before/after':>18}" + (f"{'instructions':>14}" if instructions else "") + f"{'load':>12}"
print(head)
for r in rows:
    line = f"{r['scene']:<14}" + "".join(f"{r[c][0]:>10.2f} ({r[c][1]:>6.2f})" for c in cols)
    ref = r["old cold"][0] if before else r["compiled cold"][0]
    line += f"{r['first row']:>13.2f}{r['background']:>12.1f}{ref / r['auto cold'][0]:>18.1f}x"
    cref = r["old cold"][1] if before else r["compiled cold"][1]
    line += f"{cref / max(r['auto cold'][1], 1e-9):>17.1f}x"
    if instructions: line += f"{r['instructions'] / 1e9:>13.3f}G"
    line += f"{r['load'] + '-' + r['load after']:>12}"
    print(line)
print()
print("1st CSV row: from the start of the auto cold run until out.csv has a data row (simulate writes it")
print("when the integration ends). bg compile: from the start of that run until the detached compile")
print("left model.so in the cache. before/after: cold wall of " + ("the --before binary" if before else "--backend compiled") + " / cold wall of auto;")
print("CPU before/after: the same for the CPU seconds (the load-independent figure on a loaded machine).")
if instructions: print("instructions: a cold --backend interpreted run under callgrind (G = 1e9; independent of the load).")
print("load: 1-min load average before and after the scene's runs.")
print(f"machine load (1 min) at the end: {load()}")
shutil.rmtree(work)
PY

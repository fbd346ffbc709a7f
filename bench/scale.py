#!/usr/bin/python3
"""Side-by-side scaling benchmark: maggi-gen vs the SymPy baseline (n-trailer and sleigh).

Run through bench/run_scale.sh (which installs the Debian packages it needs):
    bench/run_scale.sh [--sympy-n8] [--outdir build/bench] [--maggi-gen build/maggi-gen]

In one run, on the same machine, one after the other (never two measurements at once):
  SymPy  (writable copy of anchors/sympy in OUTDIR/sympy/anchor):
         ntrailer.py N --no-lambdify for N = 1 2 4 (+8 with --sympy-n8), sled.py, and
         bench/sympy_sled.py (the anchor's code taken on to codegen + gcc + C loop for the sleigh);
         each process under /usr/bin/time -v (peak RSS).
  maggi-gen  build/maggi-gen MODEL -o OUTDIR/maggi/NAME.hpp --stats ... for the n-trailer models
         N = 1 2 3 4 8 16 32 and models/sled.yaml; g++ -O2 of bench/rhs_tu.cpp around the header;
         bench/rhs_timing.cpp: per-call time of the emitted rhs, of the SymPy C rhs (dlopen) and of
         the hand-written sleigh RHS (bench/sled_hand.cpp) with one loop, plus their agreement.
Writes OUTDIR/scale.csv, OUTDIR/scale.json, OUTDIR/derive_vs_N.svg, prints the tables.
Timing figures are reported, never judged: the exit code only reflects failures to run.
"""
import argparse
import csv
import json
import math
import os
import random
import re
import shutil
import statistics
import subprocess
import sys
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = os.path.join(ROOT, 'bench')
ANCHOR = '/work/shared/anchors/sympy'
PY = '/usr/bin/python3'
CXX = os.environ.get('CXX', 'g++')
CXXFLAGS = ['-O2', '-std=c++20', '-I/usr/include/eigen3']
QUIET = []


def log(*a):
    print(*a, flush=True)


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------
def time_v(path):
    """Parse GNU time -v output: (peak RSS bytes, wall s)."""
    rss, wall = None, None
    try:
        for line in open(path):
            line = line.strip()
            if line.startswith('Maximum resident set size (kbytes):'):
                rss = int(line.split(':')[-1]) * 1024
            elif line.startswith('Elapsed (wall clock) time'):
                parts = line.rsplit(': ', 1)[-1].split(':')
                wall = sum(float(p) * 60**i for i, p in enumerate(reversed(parts)))
    except OSError:
        pass
    return rss, wall


def run_timed(cmd, tv_file, log_file, cwd=None, env=None):
    """Run cmd under /usr/bin/time -v; returns (rc, wall s measured here)."""
    t0 = time.perf_counter()
    with open(log_file, 'w') as fh:
        rc = subprocess.run(['/usr/bin/time', '-v', '-o', tv_file] + cmd, cwd=cwd, env=env,
                            stdout=fh, stderr=subprocess.STDOUT).returncode
    return rc, time.perf_counter() - t0


def records(path):
    """quantity -> value of an anchor results JSON (ntrailer.py)."""
    try:
        d = json.load(open(path))
    except (OSError, ValueError):
        return None, None
    return {r['quantity']: r['value'] for r in d.get('records', [])}, d.get('status', {})


def load_yaml(path):
    import yaml
    return yaml.safe_load(open(path))


WAIT = dict(load=0.0, max_s=0.0)


def wait_quiet(r, which):
    """--wait-load: before measuring a system, wait (at most --wait-max s) until the 1-minute
    load average is below the threshold; the load and the wait are recorded in the row."""
    t0 = time.perf_counter()
    while WAIT['load'] > 0 and os.getloadavg()[0] >= WAIT['load'] \
            and time.perf_counter() - t0 < WAIT['max_s']:
        time.sleep(10)
    r[f'waited_{which}_s'] = time.perf_counter() - t0
    r[f'load1_before_{which}'] = os.getloadavg()[0]


def repeat_rule(first_s, short, max_rep):
    """The anchor's rule: repeat up to max_rep times in all when the first run is short."""
    return max_rep if first_s < short else 1


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return '–'
    if isinstance(v, int):
        return f'{v:,}'
    if v == 0:
        return '0'
    a = abs(v)
    if a >= 1000:
        return f'{v:,.0f}'
    return f'{v:.{digits}g}'


def ratio(a, b):
    return a / b if (a is not None and b not in (None, 0)) else None


# --------------------------------------------------------------------------
# SymPy half
# --------------------------------------------------------------------------
def sympy_copy(outdir):
    dst = os.path.join(outdir, 'sympy', 'anchor')
    if not os.path.isdir(dst):
        shutil.copytree(ANCHOR, dst, ignore=shutil.ignore_patterns('build', '__pycache__'))
        for base, dirs, files in os.walk(dst):
            for f in dirs + files:
                p = os.path.join(base, f)
                os.chmod(p, os.stat(p).st_mode | 0o200)
        os.chmod(dst, os.stat(dst).st_mode | 0o200)
    return dst


def run_sympy_ntrailer(N, outdir, anchor, reuse):
    res_dir = os.path.join(outdir, 'sympy', 'results')
    build_dir = os.path.join(outdir, 'sympy', 'build')
    logs = os.path.join(outdir, 'logs')
    os.makedirs(res_dir, exist_ok=True)
    os.makedirs(logs, exist_ok=True)
    out = os.path.join(res_dir, f'ntrailer_kane_N{N}.json')
    tv = os.path.join(logs, f'sympy_ntrailer_N{N}.time')
    reused = False
    rec, st = records(out)
    if reuse and rec and st.get('complete') and os.path.exists(tv):
        reused = True
        log(f'SymPy ntrailer N={N}: reusing {out} (--reuse-sympy)')
    else:
        log(f'SymPy ntrailer N={N}: ntrailer.py {N} --no-lambdify ...')
        rc, wall = run_timed([PY, 'ntrailer.py', str(N), '--no-lambdify', '--outdir', res_dir,
                              '--builddir', build_dir], tv,
                             os.path.join(logs, f'sympy_ntrailer_N{N}.log'), cwd=anchor)
        log(f'  rc={rc}, process wall {wall:.1f} s')
        rec, st = records(out)
    rss, wall = time_v(tv)
    r = dict(sympy_reused=reused, sympy_rss=rss, sympy_process_wall_s=wall)
    if not rec or not st.get('complete'):
        r['sympy_error'] = f'incomplete (last phase {st.get("last_phase") if st else None})'
        return r
    g = rec.get
    r.update(sympy_derive_s=g('derive_total_s'), sympy_codegen_s=g('c_codegen_s'),
             sympy_gcc_s=g('c_compile_s'), sympy_to_symbols_s=g('to_symbols_s'),
             sympy_ops_before_cse=g('count_ops_rhs_before_cse'),
             sympy_ops_after_cse=g('count_ops_rhs_after_cse'),
             sympy_ops_Mf_after_cse=g('count_ops_Mf_after_cse'),
             sympy_rhs_anchor_s=g('c_rhs_loop_percall_s'),
             sympy_verify_rel_err=g('verify_c_max_rel_err'),
             sympy_so=os.path.join(build_dir, f'kane_N{N}', 'libntrailer.so'))
    if None not in (r['sympy_derive_s'], r['sympy_codegen_s'], r['sympy_gcc_s']):
        r['sympy_model_to_rhs_s'] = r['sympy_derive_s'] + r['sympy_codegen_s'] + r['sympy_gcc_s']
    return r


def run_sympy_sled(outdir, anchor):
    res_dir = os.path.join(outdir, 'sympy', 'results')
    logs = os.path.join(outdir, 'logs')
    os.makedirs(res_dir, exist_ok=True)
    os.makedirs(logs, exist_ok=True)
    r = {}
    log('SymPy sled: sled.py --out ...')
    out = os.path.join(res_dir, 'results_sled.json')
    rc, wall = run_timed([PY, 'sled.py', '--out', out], os.path.join(logs, 'sympy_sledpy.time'),
                         os.path.join(logs, 'sympy_sledpy.log'), cwd=anchor)
    log(f'  rc={rc}, process wall {wall:.1f} s')
    try:
        for x in json.load(open(out))['records']:
            if x['quantity'] == 'derive_s':
                r[f'sympy_sledpy_{x["method"]}_derive_s'] = x['value']
    except (OSError, ValueError, KeyError):
        r['sympy_error'] = 'sled.py failed'
    log('SymPy sled: bench/sympy_sled.py (KanesMethod -> cse -> codegen -> gcc -> C loop) ...')
    out = os.path.join(res_dir, 'sympy_sled_rhs.json')
    tv = os.path.join(logs, 'sympy_sled_rhs.time')
    rc, wall = run_timed([PY, os.path.join(BENCH, 'sympy_sled.py'), '--anchor-dir', anchor,
                          '--out', out, '--builddir', os.path.join(outdir, 'sympy', 'build',
                                                                   'sled_kane')],
                         tv, os.path.join(logs, 'sympy_sled_rhs.log'))
    log(f'  rc={rc}, process wall {wall:.1f} s')
    try:
        d = json.load(open(out))
        g = {k: v['value'] for k, v in d['records'].items()}.get
    except (OSError, ValueError, KeyError):
        r['sympy_error'] = 'bench/sympy_sled.py failed'
        return r
    r.update(sympy_derive_s=g('derive_total_s'), sympy_codegen_s=g('c_codegen_s'),
             sympy_gcc_s=g('c_compile_s'), sympy_ops_before_cse=g('count_ops_rhs_before_cse'),
             sympy_ops_after_cse=g('count_ops_rhs_after_cse'),
             sympy_ops_Mf_after_cse=g('count_ops_Mf_after_cse'),
             sympy_rhs_anchor_s=g('c_rhs_loop_percall_s'),
             sympy_verify_rel_err=g('verify_c_max_abs_err_vs_paper'), sympy_so=d.get('so'))
    r['sympy_model_to_rhs_s'] = r['sympy_derive_s'] + r['sympy_codegen_s'] + r['sympy_gcc_s']
    r['sympy_rss'], r['sympy_process_wall_s'] = time_v(tv)
    return r


# --------------------------------------------------------------------------
# maggi-gen half
# --------------------------------------------------------------------------
def build_harness(outdir):
    hd = os.path.join(outdir, 'harness')
    os.makedirs(hd, exist_ok=True)
    objs = {}
    for src, extra in (('rhs_timing.cpp', ['-DWITH_HAND']), ('sled_hand.cpp', [])):
        o = os.path.join(hd, src.replace('.cpp', '.o'))
        subprocess.run([CXX] + CXXFLAGS + extra + ['-c', os.path.join(BENCH, src), '-o', o],
                       check=True)
        objs[src] = o
    return objs


def cases_file(path, spec, n_state, seed, n_random=20):
    """Case 0: the model's default parameters at a fixed state; then random valid cases
    (ranges of the anchor's random_case / random_states)."""
    rng = random.Random(seed)
    pnames = list(spec['parameters'])
    defaults = [float(v) for v in spec['parameters'].values()]
    inputs = list(spec.get('inputs', []))
    ncoord = len(spec['coordinates'])

    def state():
        q = [rng.gauss(0, 1) if c in ('x', 'y') else rng.uniform(-math.pi, math.pi)
             for c in spec['coordinates']]
        return q + [rng.gauss(0, 1) for _ in range(n_state - ncoord)]

    def rand_params():
        p = {}
        for k in pnames:
            if k == 'I':
                continue
            c = k.rstrip('0123456789')
            p[k] = dict(m=lambda: rng.uniform(0.5, 3.0), J=lambda: rng.uniform(0.05, 1.0),
                        s=lambda: rng.uniform(-0.5, 0.5), L=lambda: rng.uniform(0.5, 2.0)).get(
                c, lambda: rng.uniform(0.5, 2.0))()
        if 'I' in pnames:          # sleigh: I about the contact point > m s^2
            p['I'] = p.get('m', 1.0) * p.get('s', 0.0)**2 + rng.uniform(0.1, 2.0)
        return [p[k] for k in pnames]

    lines = [f'{n_state} {len(pnames)} {len(inputs)}']
    rows = [(state(), defaults, [0.5 + 0.1 * i for i in range(len(inputs))])]
    rows += [(state(), rand_params(), [rng.gauss(0, 1) for _ in inputs]) for _ in range(n_random)]
    for x, p, u in rows:
        lines.append(' '.join(repr(v) for v in x + p + u))
    open(path, 'w').write('\n'.join(lines) + '\n')


def maggi_process(model, bin_, outdir, tag='', reps=5):
    """The maggi-gen process alone (model -> header): per-stage times from --stats (median of
    `reps` processes when the first takes < 10 s), process wall and peak RSS. Keys get the
    prefix `maggi{tag}_`; returns (row dict, header path) or (row with maggi{tag}_error, None)."""
    spec = load_yaml(model)
    name = spec['name']
    md = os.path.join(outdir, 'maggi' + tag)
    logs = os.path.join(outdir, 'logs')
    os.makedirs(md, exist_ok=True)
    hpp = os.path.join(md, f'{name}.hpp')
    stats_f = os.path.join(md, f'{name}.stats.json')
    k = lambda x: f'maggi{tag}_{x}'
    r = {}
    log(f'maggi-gen{tag.replace("_", " ")} {name}: {os.path.relpath(model, ROOT)} ({bin_})')
    runs = []
    while True:
        tv = os.path.join(logs, f'maggi{tag}_{name}.time')
        lf = os.path.join(logs, f'maggi{tag}_{name}.log')
        rc, wall = run_timed([bin_] + QUIET + [model, '-o', hpp, '--stats', stats_f], tv, lf)
        if rc != 0:
            log(f'  FAILED rc={rc}: {open(lf).read()[-600:]}')
            r[k('error')] = f'maggi-gen rc={rc}'
            return r, None
        st = json.load(open(stats_f))
        st['wall_s'] = wall
        st['time_v_rss'] = time_v(tv)[0]
        runs.append(st)
        if len(runs) >= repeat_rule(runs[0]['wall_s'], 10.0, reps):
            break
    med = lambda x: statistics.median([y[x] for y in runs]) if x in runs[0] else None
    r.update({k('runs'): len(runs), k('parse_s'): med('parse_s'), k('derive_only_s'): med('derive_s'),
              k('optimize_s'): med('optimize_s'), k('emit_s'): med('emit_s'),
              k('total_s'): med('total_s'), k('wall_s'): med('wall_s'),
              k('ops_after_cse'): runs[0].get('ops_after_cse'),
              k('ops_all_kernels'): runs[0].get('ops_all_kernels'),
              k('rss'): med('peak_rss_bytes'), k('time_v_rss'): med('time_v_rss'),
              k('load1_after'): os.getloadavg()[0]})
    if r[k('parse_s')] is not None and r[k('derive_only_s')] is not None:
        r[k('derive_s')] = r[k('parse_s')] + r[k('derive_only_s')]
    log(f'  {len(runs)} run(s): parse {fmt(r[k("parse_s")])}, derive {fmt(r[k("derive_only_s")])}, '
        f'optimize {fmt(r[k("optimize_s")])}, emit {fmt(r[k("emit_s")])} s; wall '
        f'{fmt(r[k("wall_s")])} s; peak RSS {fmt((r[k("rss")] or 0) / 2**20)} MB; '
        f'ops after cse {r[k("ops_after_cse")]}')
    return r, hpp


def run_maggi(model, bin_, outdir, harness, sympy_so=None, hand=False, reps=5, stages_only=False):
    spec = load_yaml(model)
    name = spec['name']
    md = os.path.join(outdir, 'maggi')
    r = dict(model=os.path.relpath(model, ROOT))
    pr, hpp = maggi_process(model, bin_, outdir, reps=reps)
    r.update(pr)
    if hpp is None:
        return r
    st = json.load(open(os.path.join(md, f'{name}.stats.json')))
    r.update(maggi_strategy=st.get('strategy'), n=st.get('n'), m=st.get('m'),
             header_bytes=os.path.getsize(hpp))
    if stages_only:
        return r

    # g++ -O2 of the translation unit around the header (anchor rule: up to 5 when < 2 s)
    tu_o = os.path.join(md, f'{name}.rhs_tu.o')
    cmd = [CXX] + CXXFLAGS + ['-include', hpp, f'-DMODEL_NS={name}', '-c',
                              os.path.join(BENCH, 'rhs_tu.cpp'), '-o', tu_o]
    times = []
    while True:
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
        if p.returncode != 0:
            log('  g++ FAILED:\n' + p.stderr[-2000:])
            r['maggi_error'] = 'g++ of the emitted header failed'
            return r
        if len(times) >= repeat_rule(times[0], 2.0, 5):
            break
    r['maggi_gxx_s'] = statistics.median(times)
    r['maggi_model_to_rhs_s'] = r['maggi_wall_s'] + r['maggi_gxx_s']

    exe = os.path.join(md, f'{name}.rhs_timing')
    objs = [harness['rhs_timing.cpp'], tu_o, harness['sled_hand.cpp']]
    subprocess.run([CXX, '-o', exe] + objs + ['-ldl'], check=True)
    cf = os.path.join(md, f'{name}.cases.txt')
    m_ = re.search(r'n_state\s*=\s*(\d+)', open(hpp).read())   # n + (n - m), from the header
    if not m_:
        r['maggi_error'] = 'no n_state in the emitted header'
        return r
    cases_file(cf, spec, int(m_.group(1)), seed=zlib.crc32(name.encode()))
    cmd = [exe, '--cases', cf, '--out', os.path.join(md, f'{name}.timing.json')]
    if sympy_so and os.path.exists(sympy_so):
        cmd += ['--sympy-so', sympy_so]
    if hand:
        pn = list(spec['parameters'])
        cmd += ['--hand', ','.join(str(pn.index(k)) for k in ('m', 'I', 's'))]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        log('  rhs_timing FAILED: ' + p.stderr[-1000:])
        r['maggi_error'] = 'rhs_timing failed'
        return r
    tj = json.loads(p.stdout)
    r.update(maggi_rhs_s=tj['model_percall_s'], noop_s=tj['noop_percall_s'],
             sympy_rhs_harness_s=tj.get('sympy_percall_s'), hand_rhs_s=tj.get('hand_percall_s'),
             check_vs_sympy=tj.get('check_sympy_max_rel_err'),
             check_vs_hand=tj.get('check_hand_max_rel_err'), check_cases=tj['cases'])
    log(f'  rhs {fmt(tj["model_percall_s"] * 1e9)} ns/call; vs SymPy C '
        f'{fmt(tj.get("check_sympy_max_rel_err"))}, vs hand {fmt(tj.get("check_hand_max_rel_err"))}')
    return r


# --------------------------------------------------------------------------
# output
# --------------------------------------------------------------------------
COLUMNS = [
    'system', 'N', 'n', 'load1_before_sympy', 'load1_before_maggi', 'waited_sympy_s',
    'waited_maggi_s',
    'sympy_derive_s', 'maggi_derive_s', 'ratio_derive',
    'sympy_model_to_rhs_s', 'maggi_model_to_rhs_s', 'ratio_model_to_rhs',
    'sympy_ops_after_cse', 'maggi_ops_after_cse', 'ratio_ops',
    'sympy_rhs_anchor_ns', 'sympy_rhs_harness_ns', 'maggi_rhs_ns', 'hand_rhs_ns', 'noop_ns',
    'ratio_rhs_sympy_anchor_over_maggi', 'ratio_rhs_sympy_harness_over_maggi',
    'ratio_rhs_maggi_over_hand',
    'sympy_peak_rss_mb', 'maggi_peak_rss_mb', 'ratio_rss',
    'check_vs_sympy', 'check_vs_hand', 'sympy_verify_rel_err',
    'maggi_parse_s', 'maggi_derive_only_s', 'maggi_optimize_s', 'maggi_emit_s', 'maggi_total_s',
    'maggi_wall_s', 'maggi_gxx_s', 'maggi_runs', 'maggi_time_v_rss_mb', 'maggi_strategy',
    'maggi_ops_all_kernels', 'maggi_load1_after',
    'maggi_before_parse_s', 'maggi_before_derive_only_s', 'maggi_before_optimize_s',
    'maggi_before_emit_s', 'maggi_before_total_s', 'maggi_before_wall_s', 'maggi_before_peak_rss_mb',
    'maggi_before_ops_after_cse', 'maggi_before_ops_all_kernels', 'maggi_before_runs',
    'maggi_before_load1_after', 'ratio_optimize_before_over_after', 'ratio_wall_before_over_after',
    'maggi_before_error',
    'header_bytes',
    'sympy_codegen_s', 'sympy_gcc_s', 'sympy_to_symbols_s', 'sympy_ops_before_cse',
    'sympy_ops_Mf_after_cse', 'sympy_process_wall_s', 'sympy_reused',
    'sympy_sledpy_kane_derive_s', 'sympy_sledpy_kane_aux_derive_s',
    'sympy_sledpy_lagrange_derive_s', 'sympy_sledpy_maggi_derive_s',
    'sympy_error', 'maggi_error']


def finish_row(r):
    ns = lambda k: r[k] * 1e9 if r.get(k) is not None else None
    mb = lambda k: r[k] / 2**20 if r.get(k) is not None else None
    r['sympy_rhs_anchor_ns'] = ns('sympy_rhs_anchor_s')
    r['sympy_rhs_harness_ns'] = ns('sympy_rhs_harness_s')
    r['maggi_rhs_ns'] = ns('maggi_rhs_s')
    r['hand_rhs_ns'] = ns('hand_rhs_s')
    r['noop_ns'] = ns('noop_s')
    r['sympy_peak_rss_mb'] = mb('sympy_rss')
    r['maggi_peak_rss_mb'] = mb('maggi_rss')
    r['maggi_time_v_rss_mb'] = mb('maggi_time_v_rss')
    r['maggi_before_peak_rss_mb'] = mb('maggi_before_rss')
    r['ratio_optimize_before_over_after'] = ratio(r.get('maggi_before_optimize_s'),
                                                  r.get('maggi_optimize_s'))
    r['ratio_wall_before_over_after'] = ratio(r.get('maggi_before_wall_s'), r.get('maggi_wall_s'))
    r['ratio_derive'] = ratio(r.get('sympy_derive_s'), r.get('maggi_derive_s'))
    r['ratio_model_to_rhs'] = ratio(r.get('sympy_model_to_rhs_s'), r.get('maggi_model_to_rhs_s'))
    r['ratio_ops'] = ratio(r.get('sympy_ops_after_cse'), r.get('maggi_ops_after_cse'))
    r['ratio_rhs_sympy_anchor_over_maggi'] = ratio(r.get('sympy_rhs_anchor_s'), r.get('maggi_rhs_s'))
    r['ratio_rhs_sympy_harness_over_maggi'] = ratio(r.get('sympy_rhs_harness_s'),
                                                    r.get('maggi_rhs_s'))
    r['ratio_rhs_maggi_over_hand'] = ratio(r.get('maggi_rhs_s'), r.get('hand_rhs_s'))
    r['ratio_rss'] = ratio(r.get('sympy_rss'), r.get('maggi_rss'))
    return r


def tables(rows):
    lab = lambda r: 'sled' if r['system'] == 'sled' else f'ntrailer N={r["N"]}'
    out = ['Derivation, model -> compiled RHS, memory (s, MB; ratio = SymPy / maggi-gen)', '',
           '| system | n | derive SymPy | derive maggi-gen | ratio | model→RHS SymPy | '
           'model→RHS maggi-gen | ratio | peak RSS SymPy | peak RSS maggi-gen | ratio |',
           '|---|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        out.append('| ' + ' | '.join([lab(r), fmt(r.get('n'))] + [fmt(r.get(k)) for k in (
            'sympy_derive_s', 'maggi_derive_s', 'ratio_derive', 'sympy_model_to_rhs_s',
            'maggi_model_to_rhs_s', 'ratio_model_to_rhs', 'sympy_peak_rss_mb',
            'maggi_peak_rss_mb', 'ratio_rss')]) + ' |')
    out += ['', 'Operations after CSE and RHS time per call (ns; median of 7 batches)', '',
            '| system | ops SymPy | ops maggi-gen | ratio | RHS SymPy C (anchor loop) | '
            'RHS SymPy C (harness) | RHS maggi-gen | RHS hand-written | SymPy/maggi-gen '
            '(harness) | maggi-gen/hand | max rel. diff vs SymPy C | vs hand |',
            '|---|---|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        out.append('| ' + ' | '.join([lab(r)] + [fmt(r.get(k)) for k in (
            'sympy_ops_after_cse', 'maggi_ops_after_cse', 'ratio_ops', 'sympy_rhs_anchor_ns',
            'sympy_rhs_harness_ns', 'maggi_rhs_ns', 'hand_rhs_ns',
            'ratio_rhs_sympy_harness_over_maggi', 'ratio_rhs_maggi_over_hand')]
            + [fmt(r.get('check_vs_sympy'), 2), fmt(r.get('check_vs_hand'), 2)]) + ' |')
    out += ['', 'maggi-gen stages, model -> header (s; median of the processes; peak RSS MB)', '',
            '| system | parse | derive | optimize | emit | process wall | peak RSS | ops after CSE '
            '| all kernels |', '|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        if r.get('maggi_wall_s') is not None:
            out.append('| ' + ' | '.join([lab(r)] + [fmt(r.get(k)) for k in (
                'maggi_parse_s', 'maggi_derive_only_s', 'maggi_optimize_s', 'maggi_emit_s',
                'maggi_wall_s', 'maggi_peak_rss_mb', 'maggi_ops_after_cse',
                'maggi_ops_all_kernels')]) + ' |')
    if any(r.get('maggi_before_wall_s') is not None for r in rows):
        out += ['', 'The same, --maggi-gen-before binary, measured beside it in this run '
                '(ratio = before / after)', '',
                '| system | parse | derive | optimize | emit | process wall | peak RSS | ops after CSE '
                '| all kernels | optimize ratio | wall ratio |', '|---|---|---|---|---|---|---|---|---|---|---|']
        for r in rows:
            if r.get('maggi_before_wall_s') is not None:
                out.append('| ' + ' | '.join([lab(r)] + [fmt(r.get(k)) for k in (
                    'maggi_before_parse_s', 'maggi_before_derive_only_s', 'maggi_before_optimize_s',
                    'maggi_before_emit_s', 'maggi_before_wall_s', 'maggi_before_peak_rss_mb',
                    'maggi_before_ops_after_cse', 'maggi_before_ops_all_kernels',
                    'ratio_optimize_before_over_after', 'ratio_wall_before_over_after')]) + ' |')
    return '\n'.join(out)


def svg_plot(rows, path):
    """Derivation time (and model -> compiled RHS) against N, log y axis; plain SVG."""
    series = [('SymPy KanesMethod: derive', 'sympy_derive_s', '#d62728', ''),
              ('maggi-gen: parse + derive', 'maggi_derive_s', '#1f77b4', ''),
              ('SymPy: derive + codegen + gcc', 'sympy_model_to_rhs_s', '#d62728', '6,4'),
              ('maggi-gen: process + g++', 'maggi_model_to_rhs_s', '#1f77b4', '6,4')]
    nt = [r for r in rows if r['system'] == 'ntrailer']
    pts = {k: [(r['N'], r[k]) for r in nt if r.get(k)] for _, k, _, _ in series}
    vals = [v for p in pts.values() for _, v in p]
    if not vals:
        return False
    W, H, l, rgt, top, bot = 960, 460, 70, 290, 40, 55      # legend in the right margin
    Ns = [r['N'] for r in nt]
    xmax = max(Ns) if Ns else 1
    ylo = math.floor(math.log10(min(vals)))
    yhi = math.ceil(math.log10(max(vals)))
    if yhi == ylo:
        yhi += 1
    X = lambda n: l + (W - l - rgt) * n / xmax
    Y = lambda v: top + (H - top - bot) * (yhi - math.log10(v)) / (yhi - ylo)
    o = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
         f'font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{(l + W - rgt) / 2}" y="20" text-anchor="middle" font-size="14">Tractor with N trailers: '
         'derivation time against N (same run, same machine)</text>']
    for e in range(ylo, yhi + 1):
        y = Y(10**e)
        o.append(f'<line x1="{l}" y1="{y:.1f}" x2="{W - rgt}" y2="{y:.1f}" stroke="#ddd"/>')
        o.append(f'<text x="{l - 6}" y="{y + 4:.1f}" text-anchor="end">1e{e} s</text>')
        if e < yhi:
            for k in range(2, 10):
                yy = Y(k * 10**e)
                o.append(f'<line x1="{l}" y1="{yy:.1f}" x2="{l + 4}" y2="{yy:.1f}" stroke="#999"/>')
    for n in sorted(set(Ns)):
        o.append(f'<line x1="{X(n):.1f}" y1="{H - bot}" x2="{X(n):.1f}" y2="{H - bot + 4}" '
                 'stroke="black"/>')
        o.append(f'<text x="{X(n):.1f}" y="{H - bot + 17}" text-anchor="middle">{n}</text>')
    o.append(f'<line x1="{l}" y1="{H - bot}" x2="{W - rgt}" y2="{H - bot}" stroke="black"/>')
    o.append(f'<line x1="{l}" y1="{top}" x2="{l}" y2="{H - bot}" stroke="black"/>')
    o.append(f'<text x="{(l + W - rgt) / 2}" y="{H - 15}" text-anchor="middle">N (number of '
             'trailers; n = N + 3 coordinates)</text>')
    o.append(f'<text x="16" y="{(top + H - bot) / 2}" text-anchor="middle" '
             f'transform="rotate(-90 16 {(top + H - bot) / 2})">wall time (s, log scale)</text>')
    for i, (label, k, col, dash) in enumerate(series):
        p = pts[k]
        if not p:
            continue
        d = ' '.join(f'{X(n):.1f},{Y(v):.1f}' for n, v in p)
        da = f' stroke-dasharray="{dash}"' if dash else ''
        o.append(f'<polyline points="{d}" fill="none" stroke="{col}" stroke-width="2"{da}/>')
        for n, v in p:
            o.append(f'<circle cx="{X(n):.1f}" cy="{Y(v):.1f}" r="3.5" fill="{col}"/>')
        lx, ly = W - rgt + 15, top + 12 + 18 * i
        o.append(f'<line x1="{lx}" y1="{ly}" x2="{lx + 30}" y2="{ly}" stroke="{col}" '
                 f'stroke-width="2"{da}/>')
        o.append(f'<text x="{lx + 36}" y="{ly + 4}">{label}</text>')
    o.append('</svg>')
    open(path, 'w').write('\n'.join(o) + '\n')
    return True


# --------------------------------------------------------------------------
def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--outdir', default=os.path.join(ROOT, 'build', 'bench'))
    ap.add_argument('--sympy-n8', action='store_true',
                    help='also run SymPy at N = 8 (about 10 minutes without lambdify)')
    ap.add_argument('--sympy-n', type=int, nargs='+', default=None, metavar='N',
                    help='SymPy n-trailer sizes (default 1 2 4, +8 with --sympy-n8)')
    ap.add_argument('--maggi-n', type=int, nargs='*', default=[1, 2, 3, 4, 8, 16, 32],
                    metavar='N', help='maggi-gen n-trailer sizes (process, g++, rhs timing)')
    ap.add_argument('--maggi-stages-n', type=int, nargs='*', default=[64], metavar='N',
                    help='n-trailer sizes measured as the maggi-gen process only (per-stage times, '
                         'peak RSS; no g++ or rhs timing; default 64)')
    ap.add_argument('--maggi-gen-before', default=None, metavar='BIN',
                    help='a second (earlier) maggi-gen binary whose process is measured right '
                         'before the main one for every n-trailer system (before/after ratios)')
    ap.add_argument('--no-sled', action='store_true', help='maggi-gen half without the sleigh')
    ap.add_argument('--maggi-gen', default=None,
                    help='the binary (default build/maggi-gen, else build-bench/maggi-gen)')
    ap.add_argument('--sled-model', default=os.path.join(ROOT, 'models', 'sled.yaml'))
    ap.add_argument('--no-sympy', action='store_true', help='maggi-gen half only')
    ap.add_argument('--no-maggi', action='store_true', help='SymPy half only')
    ap.add_argument('--reuse-sympy', action='store_true',
                    help='reuse complete SymPy n-trailer results already in OUTDIR (marked '
                         'in the CSV; they are then not from the same run)')
    ap.add_argument('--wait-load', type=float, default=0.0, metavar='L',
                    help='before each system wait until the 1-min load average is < L '
                         '(shared machines; default: do not wait)')
    ap.add_argument('--wait-max', type=float, default=900.0, metavar='S',
                    help='give up waiting after S seconds per system (default 900)')
    args = ap.parse_args()
    WAIT.update(load=args.wait_load, max_s=args.wait_max)
    outdir = os.path.abspath(args.outdir)
    os.makedirs(os.path.join(outdir, 'logs'), exist_ok=True)
    sympy_ns = args.sympy_n or ([1, 2, 4] + ([8] if args.sympy_n8 else []))

    bin_ = args.maggi_gen
    if bin_ is None:
        for c in ('build/maggi-gen', 'build-bench/maggi-gen'):
            if os.access(os.path.join(ROOT, c), os.X_OK):
                bin_ = os.path.join(ROOT, c)
                break
    if not args.no_maggi and (bin_ is None or not os.access(bin_, os.X_OK)):
        log(f'maggi-gen binary not found ({bin_ or "build/maggi-gen"}): maggi-gen half skipped')
        args.no_maggi = True

    if not args.no_maggi:       # the summary on stdout (full equations) is not what is timed
        h = subprocess.run([bin_, '--help'], capture_output=True, text=True).stdout
        QUIET[:] = ['-q'] if '--quiet' in h else []
    log(f'outdir {outdir}; SymPy N = {sympy_ns if not args.no_sympy else "-"}; maggi-gen '
        f'{bin_ if not args.no_maggi else "-"} N = {args.maggi_n if not args.no_maggi else "-"}')
    log(f'load average at start: {os.getloadavg()}')
    t_start = time.perf_counter()
    rows = {}

    def row(system, N):
        return rows.setdefault((system, N), dict(system=system, N=N))

    # SymPy first (long), then maggi-gen; nothing runs in parallel
    if not args.no_sympy:
        anchor = sympy_copy(outdir)
        for N in sympy_ns:
            r = row('ntrailer', N)
            wait_quiet(r, 'sympy')
            r['n'] = N + 3
            r.update(run_sympy_ntrailer(N, outdir, anchor, args.reuse_sympy))
        r = row('sled', None)
        wait_quiet(r, 'sympy')
        r['n'] = 3
        r.update(run_sympy_sled(outdir, anchor))

    failures = [f'SymPy {k}: {v["sympy_error"]}' for k, v in rows.items() if v.get('sympy_error')]
    if not args.no_maggi:
        harness = build_harness(outdir) if (args.maggi_n or not args.no_sled) else None
        sizes = [(N, False) for N in args.maggi_n]
        sizes += [(N, True) for N in args.maggi_stages_n if N not in args.maggi_n]
        for N, stages_only in sizes:
            model = os.path.join(ROOT, 'models', 'ntrailer', f'ntrailer_N{N}.yaml')
            if not os.path.exists(model):
                subprocess.run([PY, os.path.join(ROOT, 'tools', 'gen_ntrailer.py'), '--n', str(N)],
                               check=True)
            r = row('ntrailer', N)
            wait_quiet(r, 'maggi')
            r['n'] = N + 3
            if args.maggi_gen_before:
                r.update(maggi_process(model, os.path.abspath(args.maggi_gen_before), outdir,
                                       tag='_before')[0])
            r.update(run_maggi(model, bin_, outdir, harness, sympy_so=r.get('sympy_so'),
                               stages_only=stages_only))
        sled = os.path.abspath(args.sled_model)
        if not args.no_sled:
            r = row('sled', None)
            wait_quiet(r, 'maggi')
            r['n'] = 3
            if os.path.exists(sled):
                spec = load_yaml(sled)
                so = r.get('sympy_so')
                if list(spec['parameters']) != ['m', 'I', 's'] or spec.get('inputs') != ['X', 'Y', 'M']:
                    log('sled.yaml parameters/inputs are not (m, I, s)/(X, Y, M): no SymPy C check')
                    so = None
                r.update(run_maggi(sled, bin_, outdir, harness, sympy_so=so, hand=True))
            else:
                r['maggi_error'] = f'{args.sled_model} missing'
        failures += [f'maggi-gen {k}: {v["maggi_error"]}' for k, v in rows.items()
                     if v.get('maggi_error')]
        failures += [f'maggi-gen (before) {k}: {v["maggi_before_error"]}' for k, v in rows.items()
                     if v.get('maggi_before_error')]

    ordered = sorted([r for r in rows.values() if r['system'] == 'ntrailer'], key=lambda r: r['N'])
    ordered += [r for r in rows.values() if r['system'] == 'sled']
    for r in ordered:
        finish_row(r)
    with open(os.path.join(outdir, 'scale.csv'), 'w', newline='') as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS, extrasaction='ignore')
        w.writeheader()
        for r in ordered:
            w.writerow({k: ('' if r.get(k) is None else r.get(k)) for k in COLUMNS})
    machine = dict(uname=' '.join(os.uname()), cpus=os.cpu_count(),
                   gxx=subprocess.run([CXX, '-dumpfullversion'], capture_output=True,
                                      text=True).stdout.strip(),
                   load_end=os.getloadavg(), bench_wall_s=time.perf_counter() - t_start,
                   git=subprocess.run(['git', '-C', ROOT, 'describe', '--always', '--dirty'],
                                      capture_output=True, text=True).stdout.strip(),
                   maggi_gen_mtime=(time.ctime(os.path.getmtime(bin_)) if bin_ else None),
                   argv=sys.argv[1:])
    with open(os.path.join(outdir, 'scale.json'), 'w') as fh:
        json.dump(dict(machine=machine, maggi_gen=bin_, rows=ordered), fh, indent=1, default=str)
    svg = os.path.join(outdir, 'derive_vs_N.svg')
    have_svg = svg_plot(ordered, svg)
    log('')
    log(tables(ordered))
    log('')
    log(f'wrote {os.path.join(outdir, "scale.csv")}, scale.json'
        + (f', {os.path.basename(svg)}' if have_svg else ''))
    log(f'bench wall time {machine["bench_wall_s"]:.0f} s; load average at end: {machine["load_end"]}')
    if failures:
        log('FAILURES:\n  ' + '\n  '.join(failures))
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())

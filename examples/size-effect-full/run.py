#!/usr/bin/env python3
"""The paper's whole series (Tables 5-7, b = 0.05 to 3.5 m, 4 seeds each),
run side by side, resumable across sessions, then compared with Table 7.

    python3 examples/size-effect-full/run.py [path/to/ldemfem] [--jobs 2]
            [--threads 1] [--sizes 0.05 ... 3.5] [--seeds 1 ... 4] [--nice 10]
            [--collect-only]

The study is prms/size-effect.prm (frictionless platens, quasi-static control)
with its Output directory set to examples/size-effect-full/runs. Each run of
the study is started as its own process (`ldemfem --study-member K`), --jobs at a
time with --threads OpenMP threads each, smallest sizes first; its console
output goes to runs/logs/run<K>.log. A finished run (summary.json with
results) is skipped; an interrupted one continues from its newest checkpoint
(every 10 minutes of wall time). A run's summary.json, parameters.prm,
curve.csv and timing.csv are small and committed (runs/.gitignore keeps the
fields and checkpoints out), so a fresh clone resumes where the last session
stopped.

Once every run of the study has finished, `ldemfem --study-collect runs`
collects them (runs/study.csv and the figures fig7_curves.png,
fig9_size_effect.png, fig10_ductility.png, each with Table 7 drawn on it),
and compare.py writes the comparison with Table 7 (table.md, table.csv).
--sizes and --seeds restrict the runs started to those sizes and seeds (the
collection still needs them all).
"""
import argparse
import os
import re
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.normpath(os.path.join(here, "..", ".."))
prm = os.path.join(root, "prms", "size-effect.prm")
runs_dir = os.path.join(here, "runs")

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("ldemfem", nargs="?", default=os.path.join(root, "build", "bin", "ldemfem"))
ap.add_argument("--jobs", type=int, default=2, help="runs at a time")
ap.add_argument("--threads", type=int, default=1, help="OMP_NUM_THREADS of each run")
ap.add_argument("--sizes", type=float, nargs="+", help="start only the runs of these sizes")
ap.add_argument("--seeds", type=int, nargs="+", help="start only the runs of these seeds")
ap.add_argument("--nice", type=int, default=10, help="niceness of the runs (0: none)")
ap.add_argument("--collect-only", action="store_true", help="start no run; collect and compare")
a = ap.parse_args()


def study_entries():
    """Sizes and realizations of the study, as ldemfem reads them."""
    text = subprocess.run([a.ldemfem, prm, "--print-parameters"], check=True,
                          capture_output=True, text=True).stdout
    block = text[text.index("subsection Study"):]
    block = block[:block.index("\nend")]
    sizes = re.search(r"set Sizes\s*=\s*([^\n#]*)", block).group(1)
    realizations = int(re.search(r"set Realizations\s*=\s*(\d+)", block).group(1))
    seed = int(re.search(r"^set Random seed\s*=\s*(\d+)", text, re.M).group(1))
    return [float(x) for x in sizes.split(",") if x.strip()], realizations, seed


def finished(directory):
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            return '"results"' in f.read()
    except OSError:
        return False


sizes, realizations, first_seed = study_entries()
runs = []  # (K, b, seed, directory)
for i, b in enumerate(sizes):
    for r in range(realizations):
        k = i * realizations + r + 1
        runs.append((k, b, first_seed + r, os.path.join(runs_dir, f"b{b:.10g}", f"seed{first_seed + r}")))

base = [a.ldemfem, prm, "--set", f"Output directory={runs_dir}"]
todo = [run for run in runs if not finished(run[3])
        and (a.sizes is None or any(abs(run[1] - s) < 1e-9 for s in a.sizes))
        and (a.seeds is None or run[2] in a.seeds)]
if a.collect_only:
    todo = []
os.makedirs(os.path.join(runs_dir, "logs"), exist_ok=True)
env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))
prefix = ["nice", "-n", str(a.nice)] if a.nice > 0 else []
print(f"size-effect-full: {len(runs) - sum(1 for r in runs if not finished(r[3]))} of {len(runs)} runs "
      f"finished before; starting {len(todo)}, {a.jobs} at a time, {a.threads} thread(s) each", flush=True)
start, active, failed = time.time(), [], []
while todo or active:
    while todo and len(active) < a.jobs:
        k, b, seed, directory = todo.pop(0)
        log = open(os.path.join(runs_dir, "logs", f"run{k}.log"), "a")
        process = subprocess.Popen(prefix + base + ["--study-member", str(k)], env=env,
                                   stdout=log, stderr=subprocess.STDOUT)
        active.append((k, b, seed, process, log, time.time()))
        print(f"  started run {k} (b = {b:g} m, seed {seed})", flush=True)
    time.sleep(1.0)
    for item in list(active):
        k, b, seed, process, log, t0 = item
        if process.poll() is None:
            continue
        log.close()
        active.remove(item)
        state = "finished" if process.returncode == 0 else f"FAILED (exit {process.returncode}, see runs/logs/run{k}.log)"
        if process.returncode != 0:
            failed.append(k)
        print(f"  run {k} (b = {b:g} m, seed {seed}) {state} after {time.time() - t0:.0f} s", flush=True)
print(f"size-effect-full: {time.time() - start:.0f} s of wall time this call", flush=True)
if failed:
    sys.exit(f"size-effect-full: runs {failed} failed")

missing = [r for r in runs if not finished(r[3])]
if missing:
    print(f"size-effect-full: {len(missing)} runs not finished yet (the first: b = {missing[0][1]:g} m, "
          f"seed {missing[0][2]}); run this again to go on", flush=True)
    subprocess.run([sys.executable, os.path.join(here, "compare.py")], check=True)
    sys.exit(0)
subprocess.run([a.ldemfem, "--study-collect", runs_dir, "--quiet"], check=True)  # study.csv, figures
subprocess.run([sys.executable, os.path.join(here, "compare.py")], check=True)

#!/usr/bin/env python3
"""The results guard: a fixed list of quick cases whose results must not move.

Each case runs the built `ldemfem` (one OpenMP thread) and its curve.csv and
the results of its summary.json are compared with the outputs recorded in the
repository (tests/regression/reference/), byte for byte: a refactoring that
keeps the numbers passes, any change of a single bit in any row or result
fails, naming the case, the first differing line of curve.csv and the first
differing field of summary.json. Registered as the ctest test
`regression.results_guard` (tests/CMakeLists.txt).

The cases (about 25 s in all on one core):
  default          `ldemfem` with no file: the paper's granite, b = 0.05 m,
                   10x10x1 modules, frictionless platens, quasi-static
                   control, to complete failure
  rotating-grips   the default with Grips/Type = rotating
  clamped          the default with Grips/Lateral restraint = true
  held             the default with Material/Characteristic length = 0.2 m:
                   brittle, so the quasi-static control holds the grip
  dogbone          prms/dogbone-van-vliet-A.prm with modules of 5 mm
                   (10 x 15 modules), to failure
  hybrid           Coupling/Enabled = true, b = 0.1 m, a lattice band of
                   0.05 m and overlaps of 0.01 m, the elastic far field
                   (Coupling/Far field law = elastic; tests/runs/hybrid_run.sh's
                   2D case), to failure, on one rank
  hybrid-default   Coupling/Enabled = true alone at b = 0.2 m: the automatic
                   band (the least, 20 of 40 modules) and overlaps (2
                   modules), the damage law calibrated on its 0.2 m square,
                   to failure, on one rank (about 9 s)
  default-2-ranks  the default under `mpirun -np 2`: compared with the
                   default's reference, and with this run's 1-rank files,
                   byte for byte (mpi_ranks apart)
  default-restart  the default sent SIGTERM once curve.csv has a few thousand
                   rows (it writes a checkpoint and stops), then continued
                   with `ldemfem --restart DIR`: compared with the default's
                   reference, and with this run's uninterrupted files
(The hybrid is equal across rank counts only to round-off, so it is guarded
on one rank; tests/runs/hybrid_ranks.sh checks its ranks.) Every run keeps the
default field output; plots are off (Output/Plots = false), which changes no
result.

What is compared:
  curve.csv      byte for byte. The reference keeps its line count and
                 SHA-256, a 16-bit hash of every line (to name the first line
                 that differs) and every 200th line verbatim (to show how
                 much the numbers moved near it): a full curve is 2 MB, its
                 digest a few tens of kB.
  summary.json   every entry but the timings and the process's memory:
                 `model` (without resident_bytes_after_setup and
                 estimated_bytes_after_setup), `time_step`,
                 `steps`, `damping`, `displacement_rate`, `ramp_time`,
                 `fracture_energy_realised` and `results`, exactly (a
                 double read from the 17 digits ldemfem writes is its bits).
                 Left out: setup_seconds, wall_seconds, loop_seconds,
                 mpi_seconds, hybrid_step_seconds (wall time) and
                 model.resident_bytes_after_setup and
                 estimated_bytes_after_setup (the process's memory, the
                 second from what it held before the model was built).
The numbers are those of the machine and compiler of CI (the project's
2-core Debian machine with its GCC, Release build); another CPU or compiler
may round differently, and then the guard fails on every case at once.

Usage (from anywhere; paths default to this source tree's):
  results_guard.py compare [DIR] [--ldemfem BIN] [--scratch DIR] [--cases a,b]
  results_guard.py record  [DIR] [--ldemfem BIN] [--scratch DIR]
DIR defaults to tests/regression/reference, BIN to build/bin/ldemfem. compare
exits 0 when every case is identical, 1 otherwise; the runs are kept under
--scratch (default: a temporary directory, removed when all is identical).

Re-recording. A change that is meant to change results (a new default, a bug
fix in the model, another rounding on purpose) re-records the reference in
the same commit, after `compare` has shown which cases moved and how:

  python3 tests/regression/results_guard.py compare      # see what moved
  python3 tests/regression/results_guard.py record       # write the new reference
  git add tests/regression/reference

`record` runs every case, checks the 2-rank and restarted runs against the
fresh default, and only then rewrites DIR (with DIR/README.md naming the
commit it was recorded from). A re-record must be explained in its commit
message: which cases changed, why, and by how much (e.g. sigma_p of each
case before and after). A re-record that only hides an unexplained change
defeats the guard.
"""

import argparse
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_REFERENCE = os.path.join(ROOT, "tests", "regression", "reference")
DEFAULT_LDEMFEM = os.path.join(ROOT, "build", "bin", "ldemfem")
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe"]

# Every run: no plots (they change no result and cost seconds).
COMMON = ["--quiet", "--set", "Output/Plots=false"]

# name: (parameter file relative to ROOT or None, --set overrides, MPI ranks,
#        restart, reference case).
CASES = [
    ("default", None, [], 1, False, "default"),
    ("rotating-grips", None, ["Grips/Type=rotating"], 1, False, "rotating-grips"),
    ("clamped", None, ["Grips/Lateral restraint=true"], 1, False, "clamped"),
    ("held", None, ["Material/Characteristic length=0.2"], 1, False, "held"),
    ("dogbone", "prms/dogbone-van-vliet-A.prm",
     ["Lattice/Module size=0.005", "Specimen/Thickness=0.005"], 1, False, "dogbone"),
    ("hybrid", None,
     ["Specimen/Width=0.1", "Specimen/Height=0.1", "Coupling/Enabled=true",
      "Coupling/Lattice height=0.05", "Coupling/Overlap width=0.01",
      "Coupling/Far field law=elastic"], 1, False, "hybrid"),
    ("hybrid-default", None,
     ["Specimen/Width=0.2", "Specimen/Height=0.2", "Coupling/Enabled=true"], 1, False,
     "hybrid-default"),
    ("default-2-ranks", None, [], 2, False, "default"),
    ("default-restart", None, [], 1, True, "default"),
]
CASE_NAMES = [c[0] for c in CASES]
RECORDED = [c[0] for c in CASES if c[5] == c[0]]

# summary.json: the entries kept (with their sub-entries), and the ones left
# out of `model`.
SUMMARY_KEYS = ["model", "time_step", "steps", "damping", "displacement_rate", "ramp_time",
                "fracture_energy_realised", "results"]
MODEL_LEFT_OUT = ["resident_bytes_after_setup", "estimated_bytes_after_setup"]
# Entries that may differ between the runs of one reference (the rank count).
RANK_DEPENDENT = ["model.mpi_ranks"]

SAMPLE_EVERY = 200
HASHES_PER_ROW = 64


class RunError(Exception):
    pass


# --------------------------------------------------------------------------
# Running the cases


def case_command(ldemfem, case, out_dir):
    name, prm, sets, ranks, restart, reference = case
    cmd = [ldemfem]
    if prm:
        cmd.append(os.path.join(ROOT, prm))
    cmd += COMMON
    for s in sets:
        cmd += ["--set", s]
    cmd += ["--set", "Output directory=" + out_dir]
    if ranks > 1:
        cmd = MPIRUN + ["-np", str(ranks)] + cmd
    return cmd


def run_checked(cmd, what):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise RunError("%s failed (exit %d): %s" % (what, p.returncode,
                                                     (p.stderr or p.stdout).strip()[-600:]))


def run_interrupted(ldemfem, case, out_dir):
    """Start the run, send SIGTERM once its curve.csv has passed a size, let it
    write its checkpoint and stop, then continue it with --restart. Returns a
    line saying where it was interrupted."""
    curve = os.path.join(out_dir, "curve.csv")
    # curve.csv of the default has about 177 bytes per row, 11207 rows.
    for attempt, threshold in enumerate((600_000, 200_000, 20_000)):
        shutil.rmtree(out_dir, ignore_errors=True)
        cmd = case_command(ldemfem, case, out_dir)
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        while p.poll() is None:
            try:
                if os.path.getsize(curve) >= threshold:
                    break
            except OSError:
                pass
            time.sleep(0.005)
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
        _, err = p.communicate()
        summary = os.path.join(out_dir, "summary.json")
        checkpoints = sorted(f for f in os.listdir(out_dir) if f.startswith("checkpoint-")) \
            if os.path.isdir(out_dir) else []
        if p.returncode == 0 and os.path.exists(summary):
            continue  # ended before the signal: again, sooner
        if p.returncode == 0 or os.path.exists(summary) or not checkpoints \
                or "terminated (SIGTERM)" not in err:
            raise RunError("the interrupted run did not stop with a checkpoint "
                           "(exit %d, checkpoints %s): %s" % (p.returncode, checkpoints,
                                                              err.strip()[-600:]))
        with open(curve) as f:
            rows = sum(1 for _ in f) - 1
        run_checked([ldemfem, "--restart", out_dir, "--quiet"], "the restart")
        return "interrupted by SIGTERM at row %d of curve.csv (%s), continued with --restart" % (
            rows, checkpoints[-1])
    raise RunError("the run ended before it could be interrupted (3 attempts)")


def run_case(ldemfem, case, scratch):
    out_dir = os.path.join(scratch, case[0])
    shutil.rmtree(out_dir, ignore_errors=True)
    start = time.time()
    if case[4]:
        note = run_interrupted(ldemfem, case, out_dir)
    else:
        run_checked(case_command(ldemfem, case, out_dir), "the run")
        note = ""
    return out_dir, time.time() - start, note


# --------------------------------------------------------------------------
# What is kept of a run


def summary_subset(path):
    with open(path) as f:
        s = json.load(f)
    kept = {k: s[k] for k in SUMMARY_KEYS if k in s}
    if "model" in kept:
        kept["model"] = {k: v for k, v in kept["model"].items() if k not in MODEL_LEFT_OUT}
    return kept


def flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        key = prefix + k
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        else:
            out[key] = v
    return out


def line_hash(line):
    return hashlib.sha256(line).hexdigest()[:4]


def curve_digest(path):
    with open(path, "rb") as f:
        data = f.read()
    lines = data.splitlines(keepends=True)
    return {
        "lines": len(lines),
        "sha256": hashlib.sha256(data).hexdigest(),
        "hashes": [line_hash(l) for l in lines],
        "sample": {i + 1: l.decode().rstrip("\n") for i, l in enumerate(lines)
                   if i % SAMPLE_EVERY == 0 or i == len(lines) - 1},
        "text": lines,
    }


def write_reference(case_dir, run_dir):
    os.makedirs(case_dir, exist_ok=True)
    d = curve_digest(os.path.join(run_dir, "curve.csv"))
    with open(os.path.join(case_dir, "curve.digest"), "w") as f:
        f.write("# curve.csv of this case (tests/regression/results_guard.py): its line count,\n"
                "# its SHA-256, then a 16-bit hash of every line (the first 4 hex digits of\n"
                "# the SHA-256 of the line with its newline), %d lines per row, unseparated.\n"
                % HASHES_PER_ROW)
        f.write("lines %d\nsha256 %s\n" % (d["lines"], d["sha256"]))
        h = d["hashes"]
        for i in range(0, len(h), HASHES_PER_ROW):
            f.write("".join(h[i:i + HASHES_PER_ROW]) + "\n")
    with open(os.path.join(case_dir, "curve-sample.csv"), "w") as f:
        for n, text in d["sample"].items():
            f.write("%d,%s\n" % (n, text))
    with open(os.path.join(case_dir, "summary.json"), "w") as f:
        json.dump(summary_subset(os.path.join(run_dir, "summary.json")), f, indent=1,
                  sort_keys=True)
        f.write("\n")


def read_reference(case_dir):
    ref = {"hashes": [], "sample": {}}
    with open(os.path.join(case_dir, "curve.digest")) as f:
        for line in f:
            if line.startswith("#"):
                continue
            if line.startswith("lines "):
                ref["lines"] = int(line.split()[1])
            elif line.startswith("sha256 "):
                ref["sha256"] = line.split()[1]
            else:
                row = line.strip()
                ref["hashes"] += [row[i:i + 4] for i in range(0, len(row), 4)]
    with open(os.path.join(case_dir, "curve-sample.csv")) as f:
        for line in f:
            n, text = line.rstrip("\n").split(",", 1)
            ref["sample"][int(n)] = text
    with open(os.path.join(case_dir, "summary.json")) as f:
        ref["summary"] = json.load(f)
    return ref


# --------------------------------------------------------------------------
# Comparing


def describe_value(v):
    return json.dumps(v)


def compare_summaries(now, ref, ignore=()):
    """The differing fields of two summary subsets: a list of lines, first the
    first differing field (in sorted order), at most 4 shown."""
    a, b = flatten(now), flatten(ref)
    keys = sorted(set(a) | set(b))
    diffs = []
    for k in keys:
        if k in ignore:
            continue
        if k not in a:
            diffs.append("%s missing (reference %s)" % (k, describe_value(b[k])))
        elif k not in b:
            diffs.append("%s = %s is new (not in the reference)" % (k, describe_value(a[k])))
        elif a[k] != b[k] or type(a[k]) != type(b[k]):
            text = "%s = %s, reference %s" % (k, describe_value(a[k]), describe_value(b[k]))
            if isinstance(a[k], float) and isinstance(b[k], float) and b[k] != 0:
                text += " (relative %+.3g)" % (a[k] / b[k] - 1)
            diffs.append(text)
    out = diffs[:4]
    if len(diffs) > 4:
        out.append("... and %d more field(s)" % (len(diffs) - 4))
    return diffs, out


def column_changes(now_line, ref_line, header):
    """Per column, where two curve rows differ: name, now, reference."""
    names = header.split(",")
    a, b = now_line.split(","), ref_line.split(",")
    parts = []
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            name = names[i] if i < len(names) else "column %d" % (i + 1)
            try:
                fx, fy = float(x), float(y)
                rel = " (relative %+.3g)" % (fx / fy - 1) if fy != 0 else ""
            except ValueError:
                rel = ""
            parts.append("%s %s, reference %s%s" % (name, x, y, rel))
    if len(a) != len(b):
        parts.append("%d columns, reference %d" % (len(a), len(b)))
    return parts


def compare_curve(now, ref):
    """Lines describing how curve.csv differs from the reference (empty when
    identical)."""
    if now["sha256"] == ref["sha256"] and now["lines"] == ref["lines"]:
        return []
    out = ["curve.csv: %d lines (reference %d), SHA-256 differs" % (now["lines"], ref["lines"])]
    first = None
    for i, (h, r) in enumerate(zip(now["hashes"], ref["hashes"])):
        if h != r:
            first = i + 1
            break
    if first is None:
        if now["lines"] == ref["lines"]:
            out.append("  every line's 16-bit hash matches (a collision): compare by hand")
        else:
            out.append("  the first %d lines are the same; then one file ends"
                       % min(now["lines"], ref["lines"]))
        return out
    text = now["text"][first - 1].decode().rstrip("\n")
    out.append("  first differing line %d: %s" % (first, text[:200]))
    header = ref["sample"].get(1, "")
    if first in ref["sample"]:
        out.append("  reference line %d:     %s" % (first, ref["sample"][first][:200]))
    later = [n for n in sorted(ref["sample"]) if n >= first and n <= now["lines"]]
    for n in later[:1] + later[-1:] if later else []:
        changes = column_changes(now["text"][n - 1].decode().rstrip("\n"), ref["sample"][n], header)
        if changes:
            out.append("  at line %d: %s" % (n, "; ".join(changes[:4])))
        if len(later) == 1:
            break
    return out


def compare_runs_directly(dir_a, dir_b):
    """Byte comparison of two runs' curve.csv and their summary subsets."""
    out = []
    with open(os.path.join(dir_a, "curve.csv"), "rb") as f:
        ca = f.read()
    with open(os.path.join(dir_b, "curve.csv"), "rb") as f:
        cb = f.read()
    if ca != cb:
        la, lb = ca.splitlines(), cb.splitlines()
        n = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
        out.append("curve.csv differs from %s's from line %d" % (os.path.basename(dir_b), n + 1))
    diffs, shown = compare_summaries(summary_subset(os.path.join(dir_a, "summary.json")),
                                     summary_subset(os.path.join(dir_b, "summary.json")),
                                     RANK_DEPENDENT)
    if diffs:
        out.append("summary.json differs from %s's: %s" % (os.path.basename(dir_b), shown[0]))
    return out


def check_case(case, run_dir, ref, scratch):
    """Lines describing every difference of a case (empty: identical)."""
    name, reference = case[0], case[5]
    now = curve_digest(os.path.join(run_dir, "curve.csv"))
    problems = compare_curve(now, ref)
    ignore = RANK_DEPENDENT if case[3] > 1 else ()
    diffs, shown = compare_summaries(summary_subset(os.path.join(run_dir, "summary.json")),
                                     ref["summary"], ignore)
    if diffs:
        problems.append("summary.json: %d field(s) differ: %s" % (len(diffs), shown[0]))
        problems += ["  " + s for s in shown[1:]]
    if case[3] > 1:
        ranks = summary_subset(os.path.join(run_dir, "summary.json"))["model"].get("mpi_ranks")
        if ranks != case[3]:
            problems.append("summary.json says %s MPI ranks, not %d" % (ranks, case[3]))
    if reference != name:
        base = os.path.join(scratch, reference)
        if os.path.isdir(base):
            problems += ["against this run's %s: %s" % (reference, p)
                         for p in compare_runs_directly(run_dir, base)]
    return problems, now["lines"]


# --------------------------------------------------------------------------


def git_head():
    try:
        head = subprocess.run(["git", "-C", ROOT, "log", "-1", "--format=%H %cd (%s)",
                               "--date=short"], stdout=subprocess.PIPE, text=True,
                              check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--", "source",
                                "include", "CMakeLists.txt"], stdout=subprocess.PIPE,
                               text=True).stdout.strip()
        return head + (" plus uncommitted changes to source/, include/ or CMakeLists.txt"
                       if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)"


def main():
    parser = argparse.ArgumentParser(
        description="Run the quick cases and compare (or record) their curve.csv and "
        "summary.json results byte for byte. See the header of this file.")
    parser.add_argument("mode", choices=["compare", "record"])
    parser.add_argument("dir", nargs="?", default=DEFAULT_REFERENCE,
                        help="the reference directory (default tests/regression/reference)")
    parser.add_argument("--ldemfem", default=DEFAULT_LDEMFEM, help="the ldemfem binary")
    parser.add_argument("--scratch", help="where the runs go (default: a temporary directory)")
    parser.add_argument("--cases", help="comma-separated subset of: " + ",".join(CASE_NAMES)
                        + " (compare only)")
    args = parser.parse_args()

    ldemfem = os.path.abspath(args.ldemfem)
    if not os.access(ldemfem, os.X_OK):
        sys.exit("results_guard: no ldemfem binary at %s (build first, or give --ldemfem)"
                 % ldemfem)
    cases = CASES
    if args.cases:
        if args.mode == "record":
            sys.exit("results_guard: record runs every case (no --cases)")
        wanted = args.cases.split(",")
        unknown = [c for c in wanted if c not in CASE_NAMES]
        if unknown:
            sys.exit("results_guard: unknown case(s) %s; the cases: %s"
                     % (",".join(unknown), ",".join(CASE_NAMES)))
        cases = [c for c in CASES if c[0] in wanted]
    os.environ["OMP_NUM_THREADS"] = "1"
    os.environ.setdefault("OMP_WAIT_POLICY", "passive")

    temporary = args.scratch is None
    scratch = tempfile.mkdtemp(prefix="results-guard-") if temporary else os.path.abspath(args.scratch)
    os.makedirs(scratch, exist_ok=True)
    reference_dir = os.path.abspath(args.dir)
    print("results guard: %s, %s against %s" % (args.mode, ldemfem, reference_dir))
    print("runs in %s" % scratch)

    start = time.time()
    failed = []
    fresh = {}
    for case in cases:
        name, reference = case[0], case[5]
        try:
            run_dir, seconds, note = run_case(ldemfem, case, scratch)
        except RunError as e:
            print("%-16s RUN FAILED: %s" % (name, e))
            failed.append(name)
            continue
        if args.mode == "record" and name == reference:
            fresh[name] = run_dir
            print("%-16s ran in %.1f s" % (name, seconds))
            continue
        try:
            if args.mode == "record":
                staged = os.path.join(scratch, "staged-" + reference)
                shutil.rmtree(staged, ignore_errors=True)
                write_reference(staged, fresh[reference])
                ref = read_reference(staged)
            else:
                ref = read_reference(os.path.join(reference_dir, reference))
        except (OSError, KeyError, ValueError) as e:
            print("%-16s NO REFERENCE: %s" % (name, e))
            failed.append(name)
            continue
        problems, lines = check_case(case, run_dir, ref, scratch)
        against = "" if reference == name else " (against %s's reference)" % reference
        if problems:
            print("%-16s DIFFERENT%s, %.1f s" % (name, against, seconds))
            for p in problems:
                print("    " + p)
            failed.append(name)
        else:
            print("%-16s identical%s: curve.csv %d lines, summary.json %d fields; %.1f s%s"
                  % (name, against, lines, len(flatten(ref["summary"])), seconds,
                     "; " + note if note else ""))

    total = time.time() - start
    if args.mode == "record":
        if failed:
            print("results guard: not recorded: %s failed (%.0f s)" % (", ".join(failed), total))
            return 1
        if os.path.isdir(reference_dir):
            for name in os.listdir(reference_dir):
                path = os.path.join(reference_dir, name)
                if os.path.isdir(path):
                    shutil.rmtree(path)
        for name in RECORDED:
            write_reference(os.path.join(reference_dir, name), fresh[name])
        with open(os.path.join(reference_dir, "README.md"), "w") as f:
            f.write("# Reference outputs of the results guard\n\n"
                    "Written by `python3 tests/regression/results_guard.py record` (see its "
                    "header: what is kept, how to compare, when to re-record).\n\n"
                    "Recorded from: %s\n\n" % git_head())
            f.write("| case | command (one OpenMP thread) |\n| --- | --- |\n")
            for case in CASES:
                cmd = " ".join('"%s"' % c if " " in c else c
                               for c in case_command("ldemfem", case, "OUT"))
                cmd = "`%s`" % cmd.replace(ROOT + "/", "")
                if case[4]:
                    cmd += ", SIGTERM after a few thousand rows, `ldemfem --restart OUT --quiet`"
                if case[5] != case[0]:
                    cmd += " (compared with %s's reference)" % case[5]
                f.write("| %s | %s |\n" % (case[0], cmd))
        print("results guard: recorded %s into %s (%.0f s)"
              % (", ".join(RECORDED), reference_dir, total))
        if temporary:
            shutil.rmtree(scratch, ignore_errors=True)
        return 0

    if failed:
        print("results guard: %d of %d case(s) differ: %s (%.0f s); runs kept in %s"
              % (len(failed), len(cases), ", ".join(failed), total, scratch))
        print("If the change is meant to change results, re-record (header of %s) and say "
              "why in the commit." % os.path.relpath(os.path.abspath(__file__), ROOT))
        return 1
    print("results guard: all %d case(s) identical (%.0f s)" % (len(cases), total))
    if temporary:
        shutil.rmtree(scratch, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

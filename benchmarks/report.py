#!/usr/bin/env python3
"""Tables of a benchmarks/run.sh result directory (Markdown on stdout).

Medians over the repetitions rep*/; ratios are ratios of those medians, all
from the same run, and also per repetition (both codes' runs of one size in a
repetition follow each other, so the machine's state changes less between
them than over the run). Standard library only.
"""
import glob
import json
import os
import re
import statistics
import sys


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def fmt(x, scale=1.0, digits=3):
    if x is None:
        return "-"
    return "%.*g" % (digits, x / scale)


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def repetition(path):
    """The repetition number of a path under rep<k>/."""
    return int(re.search(r"rep(\d+)", path).group(1))


def as_lists(by_rep):
    """{key: [value per repetition]} of {key: {repetition: value}}."""
    return {k: [v[r] for r in sorted(v)] for k, v in by_rep.items()}


def step_key(name):
    """The key of step_results() for a benchmark's name, or None."""
    m = re.match(r"BM_StructuredBound/N:(\d+)", name)
    if m:
        return (int(m.group(1)), "bound", 1)
    m = re.match(r"BM_StepBarList/N:(\d+)/damaged_percent:0/threads:(\d+)", name)
    if m:
        return (int(m.group(1)), "list", int(m.group(2)))
    m = re.match(r"BM_Step/N:(\d+)/damaged_percent:(\d+)/threads:(\d+)", name)
    return tuple(int(g) for g in m.groups()) if m else None


def step_results(out):
    """{(N, damaged %, threads): {repetition: bar updates/s}}, the
    per-size constants (bars, nodes, bytes per step) and the benchmarks that
    refused a result (name, repetition and why); the structured bound
    (benchmarks/structured_bound.h) under the key (N, "bound", 1) and the
    bar-list step under (N, "list", threads)."""
    by_rep, consts, refused = {}, {}, []
    for path in sorted(glob.glob(os.path.join(out, "rep[0-9]*", "ldemfem-N*.json"))):
        data = load_json(path)
        if not data:
            continue
        for b in data.get("benchmarks", []):
            if b.get("run_type", "iteration") != "iteration":
                continue
            if b.get("error_occurred"):  # e.g. bars damaged while timed
                refused.append("%s (repetition %d): %s" % (
                    b["name"], repetition(path), b.get("error_message", "")))
                continue
            key = step_key(b["name"])
            if key is None:
                continue
            if isinstance(key[1], int):  # BM_Step (not the bound or bar list)
                consts[key[0]] = (b["bars"], b["nodes"], b["bytes_per_step"])
            by_rep.setdefault(key, {})[repetition(path)] = b["bar_updates_per_s"]
    return by_rep, consts, refused


def triad_results(out):
    bw = {}
    for path in sorted(glob.glob(os.path.join(out, "rep[0-9]*", "triad*.json"))):
        data = load_json(path)
        if not data:
            continue
        for b in data.get("benchmarks", []):
            m = re.match(r"BM_Triad/threads:(\d+)", b["name"])
            if m:
                bw.setdefault(int(m.group(1)), []).append(b["bytes_per_second"])
    return bw


def lammps_results(out):
    """{(N, ranks): {repetition: bar updates/s}}."""
    by_rep = {}
    for path in sorted(glob.glob(os.path.join(out, "rep[0-9]*", "lammps-N*-np*.log"))):
        m = re.search(r"lammps-N(\d+)-np(\d+)\.log$", path)
        n, ranks = int(m.group(1)), int(m.group(2))
        with open(path) as f:
            text = f.read()
        loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", text)
        size = path[:-4] + ".size"
        if not loop or not os.path.exists(size):
            continue
        bonds = int(open(size).read().split()[0])
        by_rep.setdefault((n, ranks), {})[repetition(path)] = (
            bonds * int(loop.group(3)) / float(loop.group(1)))
    return by_rep


def mpi_results(out):
    """{(N, ranks): [bar updates per second, median of each repetition]}
    and the runs without a median (failed, or refused their timings)."""
    rates, refused = {}, []
    for path in sorted(glob.glob(os.path.join(out, "rep[0-9]*", "ldemfem-mpi-N*-np*.json"))):
        has_median = False
        for line in open(path):
            try:
                r = json.loads(line)
            except ValueError:
                continue
            if r.get("median"):
                has_median = True
                rates.setdefault((r["N"], r["ranks"]), []).append(r["bar_updates_per_s"])
        if not has_median:
            refused.append("%s: no median (the run failed, or refused its timings)"
                           % os.path.relpath(path, out))
    return rates, refused


def peak_rss_mib(log):
    """Maximum resident set size of a /usr/bin/time -v log [MiB], or None."""
    if not os.path.exists(log):
        return None
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(log).read())
    return int(m.group(1)) / 1024.0 if m else None


def dry_run(out):
    res = {}
    log = os.path.join(out, "dry700.log")
    res["max_rss_mib"] = peak_rss_mib(log)
    res["run_rss_mib"] = peak_rss_mib(os.path.join(out, "run700.log"))
    res["restart_rss_mib"] = peak_rss_mib(os.path.join(out, "restart700.log"))
    if os.path.exists(log):
        text = open(log).read()
        m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([0-9:.]+)", text)
        if m:
            parts = [float(p) for p in m.group(1).split(":")]
            res["wall_s"] = sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
        m = re.search(r"dry run: .*", text)
        if m:
            res["line"] = m.group(0)
    summary = load_json(os.path.join(out, "dry700", "summary.json"))
    if summary:
        res["setup_s"] = summary.get("setup_seconds")
        res["dt"] = summary.get("time_step")
        res["rate"] = summary.get("displacement_rate")
        res["bars"] = summary.get("model", {}).get("bars")
        res["resident_after_setup_mib"] = summary.get("model", {}).get(
            "resident_bytes_after_setup", 0) / 1048576.0
    return res


def main():
    out = sys.argv[1]
    rates_by_rep, consts, refused = step_results(out)
    lammps_by_rep = lammps_results(out)
    rates, lammps = as_lists(rates_by_rep), as_lists(lammps_by_rep)
    triad = triad_results(out)
    dry = dry_run(out)
    reps = len(glob.glob(os.path.join(out, "rep[0-9]*")))
    loads = []
    for path in sorted(glob.glob(os.path.join(out, "rep[0-9]*", "uptime.txt"))) + [
            os.path.join(out, "uptime-start.txt"), os.path.join(out, "uptime-end.txt")]:
        if os.path.exists(path):
            m = re.search(r"load average: ([0-9.]+)", open(path).read())
            if m:
                loads.append(float(m.group(1)))

    print("# Lattice step benchmark, %s\n" % os.path.basename(out.rstrip("/")))
    if os.path.exists(os.path.join(out, "machine.txt")):
        print("```\n" + open(os.path.join(out, "machine.txt")).read().strip() + "\n```\n")
    if loads:
        print("1-minute load average during the run: %.1f to %.1f (2 cores); "
              "%d repetitions, medians.\n" % (min(loads), max(loads), reps))

    sizes = sorted({k[0] for k in rates} | {k[0] for k in lammps})
    print("## Bar updates per second (10^6/s)\n")
    print("| N | bars | elastic 1T | 10 % dmg 1T | 50 % dmg 1T | elastic 2T | 10 % dmg 2T "
          "| 50 % dmg 2T | LAMMPS 1 rank | LAMMPS 2 ranks | 1T / LAMMPS 1 | 2T / LAMMPS 2 |")
    print("|---:" * 12 + "|")
    for n in sizes:
        r = {k: median(v) for k, v in rates.items() if k[0] == n}
        l1, l2 = median(lammps.get((n, 1), [])), median(lammps.get((n, 2), []))
        e1, e2 = r.get((n, 0, 1)), r.get((n, 0, 2))
        print("| %d | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            n, fmt(consts.get(n, (None,))[0], 1e6) + "M",
            fmt(e1, 1e6), fmt(r.get((n, 10, 1)), 1e6), fmt(r.get((n, 50, 1)), 1e6),
            fmt(e2, 1e6), fmt(r.get((n, 10, 2)), 1e6), fmt(r.get((n, 50, 2)), 1e6),
            fmt(l1, 1e6), fmt(l2, 1e6),
            fmt(e1 / l1 if e1 and l1 else None, digits=2),
            fmt(e2 / l2 if e2 and l2 else None, digits=2)))
    print()
    if any(k[1] == "list" for k in rates):
        print("The same step with the bar forces by the bar list (BM_StepBarList, elastic):\n")
        print("| N | bar list 1T | rows / bar list 1T | bar list 2T | rows / bar list 2T |")
        print("|---:" * 5 + "|")
        for n in sizes:
            row = [str(n)]
            for t in (1, 2):
                b = median(rates.get((n, "list", t), []))
                e = median(rates.get((n, 0, t), []))
                row += [fmt(b, 1e6), fmt(e / b if b and e else None, digits=2)]
            print("| " + " | ".join(row) + " |")
        print()
    if any(k[1] == "bound" for k in rates):
        print("Structured kernel bound (benchmarks/structured_bound.h: the elastic fast path "
              "and node updates of this lattice written for the vector units, one thread):\n")
        print("| N | bound 1T | bound / elastic 1T | bound / LAMMPS 1 |")
        print("|---:" * 4 + "|")
        for n in sizes:
            b = median(rates.get((n, "bound", 1), []))
            e1, l1 = median(rates.get((n, 0, 1), [])), median(lammps.get((n, 1), []))
            print("| %d | %s | %s | %s |" % (
                n, fmt(b, 1e6), fmt(b / e1 if b and e1 else None, digits=2),
                fmt(b / l1 if b and l1 else None, digits=2)))
        print()
    if lammps_by_rep:
        print("The ratios per repetition (elastic; each repetition's runs of a size "
              "follow each other):\n")
        for n in sizes:
            parts = []
            for t in (1, 2):
                ours, theirs = rates_by_rep.get((n, 0, t), {}), lammps_by_rep.get((n, t), {})
                ratios = [ours[k] / theirs[k] for k in sorted(ours) if k in theirs]
                if ratios:
                    parts.append("%dT / LAMMPS %d: %s (median %s)" % (
                        t, t, " ".join(fmt(x, digits=2) for x in ratios),
                        fmt(median(ratios), digits=2)))
            if parts:
                print("- N = %d: %s" % (n, "; ".join(parts)))
        print()
    print("Spread (min-max over repetitions) of the elastic runs:")
    for n in sizes:
        parts = []
        for t in (1, 2):
            v = rates.get((n, 0, t))
            if v:
                parts.append("%dT %s-%s" % (t, fmt(min(v), 1e6), fmt(max(v), 1e6)))
        for p in (1, 2):
            v = lammps.get((n, p))
            if v:
                parts.append("LAMMPS %d %s-%s" % (p, fmt(min(v), 1e6), fmt(max(v), 1e6)))
        print("- N = %d: %s" % (n, ", ".join(parts)))
    print()

    print("## Bandwidth bound\n")
    for t in sorted(triad):
        v = triad[t]
        print("- triad, %d thread%s: %s GB/s (median; %s-%s)" % (
            t, "s" if t > 1 else "", fmt(median(v), 1e9), fmt(min(v), 1e9), fmt(max(v), 1e9)))
    print()
    print("| N | bars | nodes | bytes per step | bound 1T | elastic 1T | of bound | bound 2T "
          "| elastic 2T | of bound |")
    print("|---:" * 10 + "|")
    for n in sizes:
        if n not in consts:
            continue
        bars, nodes, bytes_step = consts[n]
        row = [str(n), fmt(bars, 1e6) + "M", fmt(nodes, 1e6) + "M", fmt(bytes_step, 1e6) + " MB"]
        for t in (1, 2):
            bw = median(triad.get(t, []))
            bound = bw * bars / bytes_step if bw else None
            got = median(rates.get((n, 0, t), []))
            row += [fmt(bound, 1e6), fmt(got, 1e6),
                    ("%.0f %%" % (100 * got / bound)) if bound and got else "-"]
        print("| " + " | ".join(row) + " |")
    print("\n(bound = triad bytes/s x bars / bytes per step; 10^6 bar updates/s)\n")

    mpi, mpi_refused = mpi_results(out)
    refused += mpi_refused
    if mpi:
        print("## Strong scaling over MPI ranks (one thread per rank)\n")
        print("| N | 1 rank | 2 ranks | 2 ranks / 1 rank | spread 1 rank | spread 2 ranks |")
        print("|---:" * 6 + "|")
        for n in sorted({k[0] for k in mpi}):
            one, two = mpi.get((n, 1), []), mpi.get((n, 2), [])
            m1, m2 = median(one), median(two)
            spread = lambda v: ("%s-%s" % (fmt(min(v), 1e6), fmt(max(v), 1e6))) if v else "-"
            print("| %d | %s | %s | %s | %s | %s |" % (
                n, fmt(m1, 1e6), fmt(m2, 1e6),
                ("%.2f" % (m2 / m1)) if m1 and m2 else "-", spread(one), spread(two)))
        print("\n(10^6 bar updates/s, medians over repetitions of the median of 5 timings)\n")

    if dry:
        print("## 700 x 700 x 1 model (ldemfem --dry-run)\n")
        if "line" in dry:
            print("    " + dry["line"] + "\n")
        print("- set-up (summary.json setup_seconds): %s s; whole dry run %s s wall" % (
            fmt(dry.get("setup_s")), fmt(dry.get("wall_s"))))
        print("- peak resident memory (/usr/bin/time -v): %s MiB; resident after set-up %s MiB" % (
            fmt(dry.get("max_rss_mib"), digits=4), fmt(dry.get("resident_after_setup_mib"), digits=4)))
        if dry.get("run_rss_mib"):
            print("- peak resident memory of a short run with checkpoints and a field file: %s MiB; "
                  "of a restart from its checkpoint: %s MiB" % (
                      fmt(dry.get("run_rss_mib"), digits=4), fmt(dry.get("restart_rss_mib"), digits=4)))
        if dry.get("dt") and dry.get("rate") and dry.get("bars"):
            steps = 1.5e-3 / (dry["rate"] * dry["dt"])
            print("- time step %s s, rate %s m/s: %s steps to 1.5 mm" % (
                fmt(dry["dt"]), fmt(dry["rate"]), fmt(steps)))
            n_big = max((n for n in sizes if (n, 0, 1) in rates), default=None)
            for t in (1, 2):
                rate = median(rates.get((700, 0, t), [])) or (
                    median(rates.get((n_big, 0, t), [])) if n_big else None)
                src = "N = 700" if rates.get((700, 0, t)) else "N = %s" % n_big
                if rate:
                    hours = steps * dry["bars"] / rate / 3600
                    print("- at the elastic %dT rate of %s (%s/s): %s h of bar loop" % (
                        t, src, fmt(rate, 1e6) + "e6", fmt(hours)))
        print()

    if refused:
        print("## Refused (an error instead of a rate; not counted)\n")
        for r in refused:
            print("- " + r)
        print()


if __name__ == "__main__":
    main()

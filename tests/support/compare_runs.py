"""Compare two runs' curve.csv and summary.json results to round-off, for the
tests/runs/*.sh scripts of the hybrid (whose runs on other numbers of ranks
agree to round-off, not bit for bit: doc/hybrid.md section 9).

    python3 compare_runs.py REF OTHER [--bound 1e-9]

exits 1 (after printing what differs) unless the columns time, displacement,
damaged_bars and broken_bars are equal, every other column is within
bound x its largest value, and every number of results within bound
(relative; energies and the balance error relative to the external work;
the numbers of results.far_field_strain too), with the same classes and
flags.
"""
import argparse
import csv
import json
import sys

EXACT_COLUMNS = ("time", "displacement", "damaged_bars", "broken_bars")


def compare(ref, other, bound, failures):
    """Append the differences beyond the bound to failures; return the lines
    that describe the comparison."""
    def check(condition, message):
        if not condition:
            failures.append("%s: %s" % (other, message))

    rows = {d: list(csv.reader(open(d + "/curve.csv"))) for d in (ref, other)}
    header = rows[ref][0]
    a = [[float(x) for x in r] for r in rows[ref][1:]]
    b = [[float(x) for x in r] for r in rows[other][1:]]
    check(rows[other][0] == header, "curve.csv columns differ")
    check(len(a) == len(b), "%d rows against %d" % (len(b), len(a)))
    worst = []
    for j, name in enumerate(header):
        diff = max(abs(x[j] - y[j]) for x, y in zip(a, b))
        scale = max(abs(x[j]) for x in a) or 1.0
        if name in EXACT_COLUMNS:
            check(diff == 0, "%s differs (by %g)" % (name, diff))
        else:
            worst.append("%s %.1e" % (name, diff / scale))
            check(diff <= bound * scale, "%s differs by %.2e of its largest value (bound %g)"
                  % (name, diff / scale, bound))
    r1 = json.load(open(ref + "/summary.json"))["results"]
    r = json.load(open(other + "/summary.json"))["results"]
    check(set(r) == set(r1), "results keys differ")
    numbers = []
    for k in sorted(r1):
        x, y = r1[k], r.get(k)
        if k == "far_field_strain" and isinstance(x, dict) and isinstance(y, dict):
            # The far field's strain at the peak is a result like sigma_p (to
            # round-off); the rest of it (reference, flags, message) exactly.
            check(set(x) == set(y), "results.%s keys differ" % k)
            for kk in sorted(x):
                xx, yy = x[kk], y.get(kk)
                if isinstance(xx, float) and isinstance(yy, float):
                    rel = abs(xx - yy) / max(abs(xx), 1e-300)
                    numbers.append("%s.%s %.1e" % (k, kk, rel))
                    check(rel <= bound, "results.%s.%s %r against %r" % (k, kk, yy, xx))
                else:
                    check(xx == yy, "results.%s.%s %s against %s" % (k, kk, yy, xx))
        elif isinstance(x, (bool, str, dict)) or x is None:
            check(x == y, "results.%s %s against %s" % (k, y, x))
        else:
            # Relative, or of the external work for the energies that are
            # small differences (kinetic energy at the end, balance error).
            rel = min(abs(x - y) / max(abs(x), 1e-300),
                      abs(x - y) / abs(r1["external_work"])
                      if k.endswith("energy") or k.endswith("error") else 1.0)
            numbers.append("%s %.1e" % (k, rel))
            check(rel <= bound, "results.%s %r against %r" % (k, y, x))
    return ["  %s against %s: %d rows, %s equal; relative differences: %s"
            % (other, ref, len(b), ", ".join(EXACT_COLUMNS), ", ".join(worst)),
            "  %s: classes and failed equal; results: %s" % (other, ", ".join(numbers))]


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ref")
    ap.add_argument("other")
    ap.add_argument("--bound", type=float, default=1e-9)
    args = ap.parse_args()
    failures = []
    for line in compare(args.ref, args.other, args.bound, failures):
        print(line)
    for f in failures:
        print("  FAIL:", f)
    sys.exit(1 if failures else 0)

#!/usr/bin/python3
"""Compare the measured values of two verification runs (the JSON files each check.py writes):
    tools/compare-verification.py DIR_A DIR_B [--rel 1e-12]
Prints, per case, the largest relative difference of any measured number and the checks whose
pass/fail differs; exits 1 if a pass/fail differs. A number is compared relative to the larger of
the two magnitudes; numbers below 1e-9 of the case's largest magnitude are compared to that floor
(momenta that are zero up to round-off)."""
import json
import os
import sys


def numbers(obj, path=""):
    if isinstance(obj, bool):
        return
    if isinstance(obj, (int, float)):
        yield path, float(obj)
    elif isinstance(obj, dict):
        for k, v in obj.items():
            yield from numbers(v, f"{path}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from numbers(v, f"{path}[{i}]")


def passes(obj):
    return {c.get("name", str(i)): c.get("pass") for i, c in enumerate(obj.get("checks", []))}


def main():
    a, b = sys.argv[1], sys.argv[2]
    rel_bound = float(sys.argv[sys.argv.index("--rel") + 1]) if "--rel" in sys.argv else 1e-12
    worst_all, bad = 0.0, 0
    for f in sorted(os.listdir(a)):
        if not f.endswith(".json") or not os.path.exists(os.path.join(b, f)):
            continue
        ja, jb = json.load(open(os.path.join(a, f))), json.load(open(os.path.join(b, f)))
        na, nb = dict(numbers(ja)), dict(numbers(jb))
        scale = max([abs(v) for v in na.values() if v == v and abs(v) != float("inf")] + [1e-300])
        worst, where = 0.0, ""
        for k, x in na.items():
            y = nb.get(k)
            if y is None or x != x or y != y or x == y:
                continue
            r = abs(x - y) / max(abs(x), abs(y), 1e-9 * scale)
            if r > worst:
                worst, where = r, k
        pa, pb = passes(ja), passes(jb)
        flips = [n for n in pa if pb.get(n) != pa[n]]
        bad += len(flips)
        worst_all = max(worst_all, worst)
        print(f"{f:40s} max rel diff {worst:9.2e} {where[:60]:60s} {'PASS/FAIL CHANGED: ' + ', '.join(flips) if flips else ''}")
    print(f"largest relative difference {worst_all:.2e} (bound {rel_bound:g}); {bad} checks changed pass/fail")
    sys.exit(1 if bad or worst_all > rel_bound else 0)


if __name__ == "__main__":
    main()

"""Shared helpers of the verification cases: run materia, read its output, record results.

Each case lives in verification/<case>/check.py and is run as
    /usr/bin/python3 verification/<case>/check.py [--fast] --materia PATH --results DIR
--fast runs the short version used by `make test`; without it the full case of
verification/TARGETS.md runs (`make verify`). Every check has a tier (TIERS below): "physics", "regression"
or "info". A case exits non-zero when a physics or a regression check is missed (info never fails),
and writes DIR/<case>.json (measured errors, orders, targets, tier, pass/fail) and DIR/<case>.png.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np


def parse_args(description):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--fast", action="store_true", help="the short version run by make test")
    p.add_argument("--materia", default=os.environ.get("MATERIA", "build/release/materia"))
    p.add_argument("--results", default="verification/results")
    p.add_argument("--threads", type=int, default=1)
    a = p.parse_args()
    os.makedirs(a.results, exist_ok=True)
    return a


def run(args, scene, out, sets=(), steps=None, extra=()):
    """Run a scene with --set overrides into `out` (replaced). Returns the output directory."""
    cmd = [args.materia, "run", scene, "--output", out, "--overwrite", "--quiet", "--threads", str(args.threads)]
    for s in sets:
        cmd += ["--set", s]
    if steps is not None:
        cmd += ["--steps", str(steps)]
    cmd += list(extra)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(" ".join(cmd) + "\n" + r.stdout + r.stderr)
        raise SystemExit(f"materia failed with exit code {r.returncode}")
    return out


def csv_rows(out, name):
    """The rows of an output csv file (energy.csv, contact.csv, rigid_bodies.csv) as dicts, comments skipped."""
    with open(os.path.join(out, name)) as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))


def energy(out):
    """energy.csv as a dict of numpy arrays keyed by column name."""
    rows = csv_rows(out, "energy.csv")
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def frames(out):
    """[(time, path)] of particles.pvd."""
    root = ET.parse(os.path.join(out, "particles.pvd")).getroot()
    return [(float(d.get("timestep")), os.path.join(out, d.get("file"))) for d in root.iter("DataSet")]


def read_vtu(path):
    """Points (n x 3) and point-data arrays of a .vtu file, read with VTK."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    pts = vtk_to_numpy(g.GetPoints().GetData())
    pd = g.GetPointData()
    fields = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    return pts, fields


def frame_at(out, t, tol=1e-9):
    """Points and fields of the frame at time t (closest, must be within tol relative)."""
    fr = frames(out)
    best = min(fr, key=lambda f: abs(f[0] - t))
    if abs(best[0] - t) > tol * max(1.0, abs(t)):
        raise SystemExit(f"no frame at t = {t} in {out} (closest {best[0]})")
    return read_vtu(best[1])


def order(errors, hs):
    """Observed convergence orders between successive refinements."""
    e = np.asarray(errors, float)
    h = np.asarray(hs, float)
    return list(np.log(e[:-1] / e[1:]) / np.log(h[:-1] / h[1:]))


# The tier of a check. Physics and regression checks both fail the run when missed (CI catches a change
# of behaviour either way); they are reported apart so that a reader sees which claims are physics.
TIERS = {
    "physics": "a target from physics, verification/TARGETS.md or the case's reference (closed form, conservation "
               "law, the direction of an effect): must hold",
    "regression": "a bound measured from this code's own past output, to catch a change of behaviour: "
                  "not a physics target",
    "info": "printed and recorded, never fails: a known defect or a known miss of a physics target "
            "(asserted elsewhere, or not at all), or a value shown",
}


class Report:
    """Collects checks of one case; write() saves the JSON and returns the exit code.

    check(..., tier="physics" | "regression") asserts; info(...) records a line that never fails.
    """

    def __init__(self, case, args):
        self.case, self.args, self.checks, self.data = case, args, [], {}

    def check(self, name, measured, target, ok, *, tier):
        if tier not in ("physics", "regression"):
            raise ValueError(f"check {name!r}: tier must be 'physics' or 'regression' (use info() for 'info')")
        self.checks.append({"name": name, "tier": tier, "measured": measured, "target": target, "pass": bool(ok)})
        print(f"{'PASS' if ok else 'FAIL'} [{tier}] {self.case}: {name}: {measured} (target {target})")
        return bool(ok)

    def physics(self, name, measured, target, ok):
        return self.check(name, measured, target, ok, tier="physics")

    def regression(self, name, measured, target, ok):
        return self.check(name, measured, target, ok, tier="regression")

    def info(self, name, measured, target=None, holds=None, why=""):
        """A line that never fails. target/holds: the claim it is measured against and whether it holds
        (None: no claim); why: why it is not asserted (a known defect, a known miss, ...)."""
        held = None if holds is None else bool(holds)
        self.checks.append({"name": name, "tier": "info", "measured": measured, "target": target, "holds": held,
                            "why": why, "pass": None})
        verdict = "-" if held is None else "met" if held else "not met"
        claim = "" if target is None else f" (against {target}: {verdict})"
        print(f"INFO [info] {self.case}: {name}: {measured}{claim}" + (f"; {why}" if why else ""))

    def counts(self):
        """{tier: {"pass": n, "fail": n}} for the asserted tiers and {"info": n}."""
        c = {t: {"pass": 0, "fail": 0} for t in ("physics", "regression")}
        c["info"] = 0
        for k in self.checks:
            if k["tier"] == "info":
                c["info"] += 1
            else:
                c[k["tier"]]["pass" if k["pass"] else "fail"] += 1
        return c

    def write(self):
        mode = "fast" if self.args.fast else "full"
        counts = self.counts()
        res = {"case": self.case, "mode": mode, "tiers": TIERS, "counts": counts, "checks": self.checks,
               "data": self.data}
        with open(os.path.join(self.args.results, f"{self.case}{'_fast' if self.args.fast else ''}.json"), "w") as f:
            json.dump(res, f, indent=1, default=float)
        asserted = [c for c in self.checks if c["tier"] != "info"]
        print(f"{self.case} ({mode}): physics {counts['physics']['pass']} pass, {counts['physics']['fail']} fail; "
              f"regression {counts['regression']['pass']} pass, {counts['regression']['fail']} fail; "
              f"info {counts['info']}")
        return 0 if asserted and all(c["pass"] for c in asserted) else 1

    def plot_path(self):
        return os.path.join(self.args.results, f"{self.case}{'_fast' if self.args.fast else ''}.png")


def plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as p
    return p

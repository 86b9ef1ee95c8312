#!/usr/bin/python3
"""The fast kernels against the plain reference path (simulation.kernels = "reference": textbook
P2G, unfused grid update, G2P and the scalar stress update, transfer/reference/).

Every example and verification scene runs N steps both ways; the final particle fields must agree
to a round-off bound: max |fast - reference| <= BOUND * max |reference| per field (position as
displacement from the start; F against 1). Both paths sum the same terms in other orders (local grids and
colours against particle order; vector lanes and batched logarithms against scalar code), so the
difference is round-off, amplified over the steps by the dynamics.

Usage: reference_path_test.py MATERIA [SCENE ...]   (default: every scene; prints a table)
"""
import glob
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "verification", "lib"))
import materia_verify as mv  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
STEPS = 20
# Double precision: measured differences up to about 1e-12 relative over 20 steps (see the table the
# test prints); single-precision scenes round at 6e-8 per operation.
BOUND = {"double": 1e-9, "single": 1e-3}
FIELDS = ("displacement", "velocity", "deformation_gradient", "stress")
# A stress field below this (Pa) is itself round-off (bodies not yet loaded): it is not compared; F
# (compared to 1, the scale of F) shows the strain the stress would come from.
STRESS_FLOOR = 1e-6


def last_frame(out):
    return mv.frames(out)[-1][1]


def fields(path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput().GetPointData()
    return {f: vtk_to_numpy(pd.GetArray(f)).astype(float) for f in FIELDS if pd.GetArray(f) is not None}


def run(materia, scene, out, kernels):
    cmd = [materia, "run", scene, "--output", out, "--overwrite", "--quiet", "--steps", str(STEPS), "--threads", "1",
           "--set", f"simulation.kernels={kernels}", "--set", "output.fields=all"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(" ".join(cmd) + "\n" + r.stdout + r.stderr)


def main():
    materia = sys.argv[1]
    scenes = sys.argv[2:] or sorted(glob.glob(os.path.join(ROOT, "examples", "*", "scene.toml")) +
                                    glob.glob(os.path.join(ROOT, "verification", "*", "scene.toml")))
    failed = 0
    print(f"{'scene':32s} {'field':13s} {'max |fast - ref| / max |ref|':>28s}  bound")
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            name = os.path.basename(os.path.dirname(scene))
            with open(scene) as f:
                precision = "single" if 'precision = "single"' in f.read() else "double"
            outs = {}
            for k in ("fast", "reference"):
                outs[k] = os.path.join(tmp, f"{name}_{k}")
                run(materia, scene, outs[k], k)
            a, b = fields(last_frame(outs["fast"])), fields(last_frame(outs["reference"]))
            for f in FIELDS:
                if f not in b:
                    continue
                scale = max(abs(b[f]).max(), 1e-300)
                if f == "deformation_gradient":
                    scale = 1.0
                if f == "stress" and scale < STRESS_FLOOR:
                    print(f"{name:32s} {f:13s} {'(round-off: max |ref| %.2g Pa)' % scale:>28s}")
                    continue
                rel = abs(a[f] - b[f]).max() / scale
                ok = rel <= BOUND[precision]
                failed += not ok
                print(f"{name:32s} {f:13s} {rel:28.3e}  {BOUND[precision]:g}{'' if ok else '  FAIL'}  (max |ref| {scale:.3g})")
    print(f"{len(scenes)} scenes, {failed} fields beyond the bound")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

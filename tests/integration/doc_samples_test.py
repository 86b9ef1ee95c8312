#!/usr/bin/env python3
"""The documented samples against the binary (issue 27): what README.md and the examples' READMEs show
a user must be what materia prints and does. Each case quotes the text it checks; when the text is
edited the case fails until it is updated with it, and when the binary changes what the text says, the
case fails until the text is corrected.

Usage: doc_samples_test.py MATERIA [CASE]   (run from anywhere; the repository is found from this file)
"""
import csv
import math
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
MATERIA = None
failures = []


def check(cond, msg):
    if not cond:
        failures.append(msg)
        print("FAIL: " + msg)


def read(rel):
    with open(os.path.join(ROOT, rel)) as f:
        return f.read()


def run(args, **kw):
    p = subprocess.run([MATERIA] + args, capture_output=True, text=True, cwd=ROOT, timeout=300, **kw)
    return p.returncode, p.stdout, p.stderr


def quoted(rel, phrase):
    """The doc must still say `phrase` (else the case is out of date with it)."""
    text = " ".join(read(rel).split())
    check(phrase in text, f"{rel} no longer says {phrase!r}: update doc_samples_test.py with the text")


def case_version():
    """README.md's `materia --version` sample has the binary's form (version, commit and build vary)."""
    m = re.search(r"e\.g\.\s*`(materia [^`]*)`", read("README.md"))
    check(m is not None, "README.md: no `materia --version` sample after 'e.g.'")
    if not m:
        return
    sample = m.group(1)
    pattern = re.escape(sample)
    pattern = re.sub(r"\\\(git\\ [0-9a-f]+", r"\\(git\\ ([0-9a-f]+|unknown)", pattern)
    pattern = re.sub(r"materia\\ [0-9.]+", r"materia\\ \\S+", pattern, count=1)
    pattern = re.sub(r"Release\\ build", r"\\S+\\ build", pattern)
    code, out, err = run(["--version"])
    check(code == 0 and re.fullmatch(pattern, out.strip()) is not None,
          f"materia --version printed {out.strip()!r}; README.md shows {sample!r}")


def case_check_sample():
    """README.md's `materia check` sample of example 04, line for line."""
    text = read("README.md")
    m = re.search(r"```\n(examples/04_dam_break/scene\.toml: valid scene[^`]*)```", text)
    check(m is not None, "README.md: no check sample of examples/04_dam_break")
    if not m:
        return
    code, out, err = run(["check", "examples/04_dam_break/scene.toml"])
    check(code == 0, f"materia check examples/04_dam_break/scene.toml: exit {code}: {err}")
    want, got = m.group(1).rstrip("\n").splitlines(), out.rstrip("\n").splitlines()
    for i, (w, g) in enumerate(zip(want, got)):
        check(w == g, f"README.md check sample, line {i + 1}: shows {w!r}, materia prints {g!r}")
    check(len(want) == len(got), f"README.md check sample has {len(want)} lines, materia prints {len(got)}")


def energy(out):
    with open(os.path.join(out, "energy.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def case_example01_try():
    """examples/01_vibrating_bar/README.md's "Try" list: PIC, GIMP and linear as described."""
    rel = "examples/01_vibrating_bar/README.md"
    scene = "examples/01_vibrating_bar/scene.toml"
    with tempfile.TemporaryDirectory() as tmp:
        def variant(name, sets):
            out = os.path.join(tmp, name)
            code, _, err = run(["run", scene, "--output", out, "--quiet"] + sum((["--set", s] for s in sets), []))
            return code, err, energy(out)

        quoted(rel, "The amplitude of v_cm in the fifth period is about a third of the first (0.0215 against "
                    "0.0637 m/s), and 93 % of the energy (kinetic + strain) is gone at t = 50 s.")
        code, err, e = variant("pic", ["simulation.transfer=pic"])
        t = e["time"]
        v = [p / m for p, m in zip(e["momentum_x"], e["mass"])]
        first = max(abs(x) for x, s in zip(v, t) if s <= 10)
        fifth = max(abs(x) for x, s in zip(v, t) if s >= 40)
        E = [k + s for k, s in zip(e["kinetic_energy"], e["strain_energy"])]
        check(code == 0, f"example 01 with PIC: exit {code}: {err}")
        check(abs(fifth - 0.0215) <= 0.001 and abs(first - 0.0637) <= 0.0005,
              f"example 01 with PIC: v_cm amplitude {fifth:.4f} in the fifth period, {first:.4f} in the first")
        check(abs((1 - E[-1] / E[0]) - 0.93) <= 0.01, f"example 01 with PIC: {1 - E[-1] / E[0]:.3f} of the energy lost")

        quoted(rel, "`--set simulation.shape=gimp` (or `cpdi`): about 0.7% error, period 10.002 s.")
        for shape in ("gimp", "cpdi"):
            code, err, e = variant(shape, [f"simulation.shape={shape}"])
            t, v = e["time"], [p / m for p, m in zip(e["momentum_x"], e["mass"])]
            err_max = max(abs(x - 0.063662 * math.cos(0.628319 * s)) for x, s in zip(v, t)) / 0.063662
            zeros = [t[i] - (t[i + 1] - t[i]) * v[i] / (v[i + 1] - v[i]) for i in range(len(v) - 1)
                     if (v[i] > 0) != (v[i + 1] > 0)]
            period = (zeros[-1] - zeros[0]) / ((len(zeros) - 1) / 2)
            check(code == 0 and abs(err_max - 0.007) <= 0.0015 and abs(period - 10.002) <= 0.0015,
                  f"example 01 with {shape}: exit {code}, error {err_max:.4f}, period {period:.4f} s")

        quoted(rel, "linear shape functions fail here, and the run does not say so: it ends with exit 0.")
        quoted(rel, "energy (kinetic + strain) jumps to about 27 times its initial value at t ≈ 13.75 s.")
        code, err, e = variant("linear", ["simulation.shape=linear"])
        E = [k + s for k, s in zip(e["kinetic_energy"], e["strain_energy"])]
        i = max(range(len(E)), key=lambda k: E[k])
        check(code == 0, f"example 01 with linear: exit {code} (the README says 0): {err}")
        check(abs(E[i] / E[0] - 27) <= 1.0 and abs(e["time"][i] - 13.75) <= 0.25,
              f"example 01 with linear: energy peaks at {E[i] / E[0]:.1f} x E0 at t = {e['time'][i]} s")


CASES = {name[5:]: fn for name, fn in sorted(globals().items()) if name.startswith("case_")}


def main(argv):
    global MATERIA
    MATERIA = os.path.abspath(argv[1])
    names = argv[2:] or list(CASES)
    for n in names:
        print(f"doc_samples: {n}")
        CASES[n]()
    if failures:
        print(f"doc_samples: {len(failures)} failures")
        return 1
    print("doc_samples: all documented samples match")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

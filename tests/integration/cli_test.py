#!/usr/bin/python3
"""Integration tests of the `materia` command line (PRODUCT.md, "user-facing contract").

Usage: cli_test.py MATERIA [CASE ...]   (no CASE: run them all). Each case runs in its own
temporary directory, removed when it passes and kept (and printed) when it fails. Exit status 0
when every case passes.
"""
import csv
import json
import math
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

MATERIA = None

SCENE_2D = """format = 1
title = "cli test, 2D"

[simulation]
dimension = 2
end_time = {end_time}
gravity = [0.0, -9.81]
shape = "{shape}"
transfer = "{transfer}"
scheme = "{scheme}"

[grid]
origin = [0.0, 0.0]
size = [1.0, 1.0]
cell_size = {cell_size}
boundary = {{ {boundary} }}

[[material]]
name = "rubber"
model = "neo_hookean"
density = 1000.0
youngs_modulus = 1.0e6
poisson_ratio = 0.3

[[body]]
name = "block"
material = "rubber"
geometry = {{ box = {{ min = [0.3, 0.1], max = [0.7, 0.5] }} }}
velocity = [{velocity}]

[output]
every = {every}
"""

SCENE_3D = """format = 1
title = "cli test, 3D"

[simulation]
dimension = 3
end_time = 1.0
gravity = [0.0, 0.0, -9.81]
shape = "{shape}"
transfer = "{transfer}"
scheme = "{scheme}"

[grid]
origin = [0.0, 0.0, 0.0]
size = [1.0, 1.0, 1.0]
cell_size = 0.1

[[material]]
name = "water"
model = "tait_fluid"
density = 1000.0
bulk_modulus = 2.0e5
viscosity = 1.0e-3

[[material]]
name = "jelly"
model = "linear_elastic"
density = 500.0
youngs_modulus = 1.0e5
poisson_ratio = 0.25

[[body]]
name = "column"
material = "water"
geometry = {{ box = {{ min = [0.0, 0.0, 0.0], max = [0.4, 0.4, 0.5] }} }}

[[body]]
name = "ball"
material = "jelly"
geometry = {{ sphere = {{ center = [0.7, 0.6, 0.4], radius = 0.15 }} }}
velocity = ["-1.0", "0.5 * (Z - 0.4)", "0.0"]

[output]
every = 0.004
"""


def scene_2d(**kw):
    values = dict(end_time=1.0, shape="gimp", transfer="apic", scheme="usl", cell_size=0.05,
                  boundary='x_min = "slip", x_max = "slip", y_min = "fixed", y_max = "slip"',
                  velocity='"0.5 * (Y - 0.3)", "-0.5 * (X - 0.5)"', every=0.002)
    values.update(kw)
    return SCENE_2D.format(**values)


def scene_3d(**kw):
    values = dict(shape="bspline2", transfer="flip", scheme="musl")
    values.update(kw)
    return SCENE_3D.format(**values)


def scene_3d_domain(size, cell_size, column_max, ball):
    """scene_3d in a cubic domain of side `size` (m) and cells `cell_size`, with the column's upper
    corner at column_max (its lower corner stays at the origin) and the ball given as
    "center = [...], radius = r"."""
    return scene_3d().replace("size = [1.0, 1.0, 1.0]", "size = [%r, %r, %r]" % (size, size, size)).replace(
        "cell_size = 0.1", "cell_size = %r" % cell_size).replace(
        "max = [0.4, 0.4, 0.5]", "max = [%r, %r, %r]" % (column_max, column_max, column_max)).replace(
        "center = [0.7, 0.6, 0.4], radius = 0.15", ball)


class Failure(Exception):
    pass


def check(cond, message):
    if not cond:
        raise Failure(message)


def run(args, timeout=300, cwd=None):
    """Run materia with args; returns (exit code, stdout, stderr)."""
    p = subprocess.run([MATERIA] + args, capture_output=True, text=True, timeout=timeout, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def read_json(path):
    with open(path) as f:
        return json.load(f)


def check_output_valid(out, particles=None):
    """particles.pvd parses and lists only existing, complete .vtu files (each a valid XML document
    whose NumberOfPoints matches); no temporary file is left. Returns the listed files."""
    check(os.path.isfile(os.path.join(out, "particles.pvd")), "no particles.pvd in " + out)
    root = ET.parse(os.path.join(out, "particles.pvd")).getroot()
    check(root.tag == "VTKFile" and root.get("type") == "Collection", "particles.pvd is not a VTK collection")
    listed = [d.get("file") for d in root.iter("DataSet")]
    check(listed, "particles.pvd lists no frames")
    times = [float(d.get("timestep")) for d in root.iter("DataSet")]
    check(times == sorted(times), "particles.pvd time steps are not increasing: %s" % times)
    for f in listed:
        path = os.path.join(out, f)
        check(os.path.isfile(path), "particles.pvd lists %s, which does not exist" % f)
        vtu = ET.parse(path).getroot()  # raises on a truncated file
        piece = vtu.find("UnstructuredGrid/Piece")
        check(piece is not None, "%s has no Piece" % f)
        if particles is not None:
            check(int(piece.get("NumberOfPoints")) == particles,
                  "%s has %s points, expected %d" % (f, piece.get("NumberOfPoints"), particles))
    leftovers = [f for f in os.listdir(out) if f.endswith(".tmp")]
    check(not leftovers, "temporary files left behind: %s" % leftovers)
    return listed


# ---- the cases ------------------------------------------------------------------------------

def case_unknown_flag(tmp):
    scene = write(os.path.join(tmp, "scene.toml"), scene_2d())
    for args in (["run", scene, "--bogus"], ["--bogus"], ["frobnicate"], ["run"], ["run", scene, "--threads", "0"]):
        code, _, err = run(args + ["--output", os.path.join(tmp, "out")] if args[0] == "run" else args)
        check(code == 2, "materia %s: exit %d, expected 2 (stderr: %s)" % (" ".join(args), code, err.strip()))
    check(not os.path.exists(os.path.join(tmp, "out")), "a bad command line created the output directory")


def case_missing_scene(tmp):
    missing = os.path.join(tmp, "no_such_scene.toml")
    for sub in ("run", "check"):
        args = [sub, missing] + (["--output", os.path.join(tmp, "out")] if sub == "run" else [])
        code, out, err = run(args)
        check(code == 2, "%s of a missing scene: exit %d, expected 2" % (sub, code))
        check("no_such_scene.toml" in err, "%s: the message does not name the missing file: %r" % (sub, err))
    check(not os.path.exists(os.path.join(tmp, "out")), "a missing scene created the output directory")


def case_bad_scene(tmp):
    out = os.path.join(tmp, "out")
    bad = {
        "unknown_key": scene_2d().replace("density = 1000.0", "densty = 1000.0"),
        "syntax": scene_2d().replace("end_time = 1.0", "end_time = = 1.0"),
        "negative_density": scene_2d().replace("density = 1000.0", "density = -1000.0"),
        "empty_body": scene_2d().replace("min = [0.3, 0.1], max = [0.7, 0.5]", "min = [3.0, 3.0], max = [4.0, 4.0]"),
        "bad_expression": scene_2d(velocity='"2 * X +", "0"'),
        "undefined_variable": scene_2d(velocity='"sin(t)", "0"'),
    }
    expect = {"unknown_key": "densty", "syntax": "scene.toml:6", "negative_density": "density",
              "empty_body": "block", "bad_expression": "bad expression", "undefined_variable": "bad expression"}
    for name, text in bad.items():
        scene = write(os.path.join(tmp, "scene.toml"), text)
        code, _, err = run(["run", scene, "--output", out, "--quiet"])
        check(code == 2, "%s: exit %d, expected 2 (stderr: %s)" % (name, code, err.strip()))
        check(expect[name] in err, "%s: the message does not mention %r: %r" % (name, expect[name], err))
        check(not os.path.exists(out), "%s: a bad scene created the output directory" % name)
        code, _, err = run(["check", scene])
        check(code == 2, "check %s: exit %d, expected 2" % (name, code))


def case_output_directory(tmp):
    scene = write(os.path.join(tmp, "scene.toml"), scene_2d())
    out = os.path.join(tmp, "out")
    os.makedirs(out)
    # The user's own files, some with the extensions materia writes, and a stale frame of an earlier
    # run (particles_000099.vtu) that --overwrite must remove so that no old frame is left behind.
    mine = ["notes.txt", "mydata.vtu", "notes.pvd", "particles_final.vtu", "energy.csv.bak"]
    for name in mine:
        write(os.path.join(out, name), "the user's own file")
    write(os.path.join(out, "particles_000099.vtu"), "a frame of an earlier run")
    code, _, err = run(["run", scene, "--output", out, "--steps", "3", "--quiet"])
    check(code == 2, "a non-empty output directory was not refused (exit %d)" % code)
    check("--overwrite" in err, "the refusal does not mention --overwrite: %r" % err)
    check(sorted(os.listdir(out)) == sorted(mine + ["particles_000099.vtu"]),
          "a refused run changed the directory: %s" % os.listdir(out))
    code, _, err = run(["run", scene, "--output", out, "--steps", "3", "--overwrite"])
    check(code == 0, "--overwrite was refused (exit %d): %s" % (code, err))
    check(os.path.isfile(os.path.join(out, "run.json")), "no run.json after --overwrite")
    for name in mine:
        check(os.path.isfile(os.path.join(out, name)), "--overwrite removed the user's %s" % name)
    check(not os.path.exists(os.path.join(out, "particles_000099.vtu")), "--overwrite left a stale frame")
    check("replaced 1 result files" in err and "kept 5 entries" in err and "mydata.vtu" in err,
          "--overwrite does not say what it replaced and kept: %r" % err)
    check_output_valid(out)
    # An empty existing directory is fine without --overwrite.
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    code, _, err = run(["run", scene, "--output", empty, "--steps", "2", "--quiet"])
    check(code == 0, "an empty output directory was refused (exit %d): %s" % (code, err))


def case_steps(tmp):
    scene = write(os.path.join(tmp, "scene.toml"), scene_2d(every=0.0005))
    for n in (0, 1, 7):
        out = os.path.join(tmp, "out%d" % n)
        code, _, err = run(["run", scene, "--output", out, "--steps", str(n), "--quiet"])
        check(code == 0, "--steps %d: exit %d: %s" % (n, code, err))
        info = read_json(os.path.join(out, "run.json"))
        check(info["steps"] == n, "--steps %d: run.json says steps = %s" % (n, info["steps"]))
        check(info["status"] == "completed", "--steps %d: status %s" % (n, info["status"]))
        check(info["particles"] == 256, "run.json particles = %s, expected 256" % info["particles"])
        listed = check_output_valid(out, info["particles"])
        check(info["frames"] == len(listed), "run.json frames = %s but the pvd lists %d" % (info["frames"], len(listed)))
        check(info["scene"]["simulation"]["shape"] == "gimp", "run.json does not hold the resolved scene")
        with open(os.path.join(out, "energy.csv")) as f:
            rows = f.read().splitlines()
        check(len(rows) >= 2 and rows[0].startswith("time,kinetic_energy"), "energy.csv has no header and rows")


def vtu_files(out):
    return sorted(f for f in os.listdir(out) if f.endswith(".vtu"))


def compare_threads(tmp, text, label, steps):
    scene = write(os.path.join(tmp, label + ".toml"), text)
    outs = []
    for threads in (1, 2):
        out = os.path.join(tmp, "%s_t%d" % (label, threads))
        code, _, err = run(["run", scene, "--output", out, "--steps", str(steps), "--threads", str(threads), "--quiet"])
        check(code == 0, "%s with --threads %d: exit %d: %s" % (label, threads, code, err))
        check(read_json(os.path.join(out, "run.json"))["threads"] == threads, "run.json does not record --threads")
        outs.append(out)
    a, b = (vtu_files(o) for o in outs)
    check(a and a == b, "%s: different frame files with 1 and 2 threads: %s vs %s" % (label, a, b))
    for f in a:
        with open(os.path.join(outs[0], f), "rb") as x, open(os.path.join(outs[1], f), "rb") as y:
            check(x.read() == y.read(), "%s: %s differs between --threads 1 and --threads 2" % (label, f))
    return outs


def case_threads_default(tmp):
    """The default thread count (one per 50,000 particles, at most one per core) and the passive wait
    policy materia chooses when the environment sets none (app/threads.hpp)."""
    scene = write(os.path.join(tmp, "scene.toml"), scene_2d(every=0.0005))
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_NUM_THREADS", "OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}

    def info(extra_env, args=()):
        out = os.path.join(tmp, "out_%d" % len(os.listdir(tmp)))
        p = subprocess.run([MATERIA, "run", scene, "--output", out, "--steps", "1", "--quiet"] + list(args),
                           capture_output=True, text=True, timeout=120, env=dict(env, **extra_env))
        check(p.returncode == 0, "exit %d: %s" % (p.returncode, p.stderr))
        return read_json(os.path.join(out, "run.json"))

    d = info({})  # 256 particles: one thread whatever the cores
    check(d["threads"] == 1 and d["threads_chosen_by"].startswith("one per 50000 particles"),
          "256 particles: %s threads (%s), expected 1 by the default rule" % (d["threads"], d["threads_chosen_by"]))
    check(d["wait_policy"] == "passive (materia's default)", "wait policy %r, expected materia's passive" % d["wait_policy"])
    d = info({"OMP_WAIT_POLICY": "active", "OMP_NUM_THREADS": "2"})
    check(d["threads"] == 2 and d["threads_chosen_by"] == "OMP_NUM_THREADS", "OMP_NUM_THREADS=2 gave %s (%s)" %
          (d["threads"], d["threads_chosen_by"]))
    check(d["wait_policy"] == "active (OMP_WAIT_POLICY)", "the user's OMP_WAIT_POLICY was not kept: %r" % d["wait_policy"])
    d = info({"GOMP_SPINCOUNT": "1000"}, ["--threads", "2"])
    check(d["threads"] == 2 and d["threads_chosen_by"] == "--threads", "--threads 2 gave %s" % d["threads"])
    check(d["wait_policy"] == "GOMP_SPINCOUNT=1000", "GOMP_SPINCOUNT was not kept: %r" % d["wait_policy"])


def case_threads_2d(tmp):
    compare_threads(tmp, scene_2d(cell_size=0.025, every=0.001), "apic_gimp", 40)
    compare_threads(tmp, scene_2d(cell_size=0.025, every=0.001, shape="bspline3", transfer="mls", scheme="usf"),
                    "mls_bspline3", 30)


def case_threads_3d(tmp):
    compare_threads(tmp, scene_3d(), "flip_bspline2", 25)
    compare_threads(tmp, scene_3d(shape="cpdi", transfer="pic", scheme="usl"), "pic_cpdi", 20)
    # The P2G passes with their set-up in vector lanes (transfer/cpu/p2g_linear.hpp, p2g_mls.hpp).
    compare_threads(tmp, scene_3d(shape="linear", transfer="flip", scheme="usl"), "flip_linear", 25)
    compare_threads(tmp, scene_3d(shape="linear", transfer="apic", scheme="usf"), "apic_linear_usf", 20)
    compare_threads(tmp, scene_3d(transfer="mls", scheme="usl"), "mls_bspline2", 25)


def case_threads_energy(tmp):
    # energy.csv is a result too: it should not depend on the thread count either.
    outs = compare_threads(tmp, scene_3d(), "energy", 25)
    with open(os.path.join(outs[0], "energy.csv")) as x, open(os.path.join(outs[1], "energy.csv")) as y:
        check(x.read() == y.read(), "energy.csv differs between --threads 1 and --threads 2")


def last_kinetic_energy(out):
    with open(os.path.join(out, "energy.csv")) as f:
        rows = list(csv.DictReader(f))
    return float(rows[-1]["kinetic_energy"])


def case_threads_single(tmp):
    # The single-precision build keeps the thread-count independence, also in the P2G passes that
    # run in vector lanes (linear FLIP, bspline2 MLS), and ends near the double-precision run.
    text = scene_3d().replace('scheme = "musl"', 'scheme = "musl"\nprecision = "single"')
    out = compare_threads(tmp, text, "single", 20)
    check(read_json(os.path.join(out[0], "run.json"))["precision"] == "single", "run.json does not say single")
    for label, kw in (("linear", dict(shape="linear", transfer="flip", scheme="usl")),
                      ("mls", dict(transfer="mls", scheme="usl"))):
        double = scene_3d(**kw)
        single = double.replace('scheme = "usl"', 'scheme = "usl"\nprecision = "single"')
        d = compare_threads(tmp, double, "double_" + label, 20)[0]
        s = compare_threads(tmp, single, "single_" + label, 20)[0]
        kd, ks = last_kinetic_energy(d), last_kinetic_energy(s)
        check(kd > 0 and abs(ks - kd) <= 1e-4 * kd,
              "%s: kinetic energy after 20 steps %.9g in single against %.9g in double" % (label, ks, kd))


def case_threads_contact(tmp):
    # Multi-field contact, a free rigid body and a mesh obstacle: every output file, contact.csv and
    # rigid_bodies.csv included, is the same with 1 and 2 threads.
    examples = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples")
    with open(os.path.join(examples, "08_free_rigid_body", "scene.toml")) as f:
        wheel = f.read().replace("every = 0.02", "every = 0.0005").replace("center = [0.25, 0.2]",
                                                                         "center = [0.25, 0.162]")
    bowl_dir = os.path.join(examples, "05_ball_in_bowl")
    with open(os.path.join(bowl_dir, "scene.toml")) as f:
        bowl = f.read().replace('mesh = "bowl.stl"', 'mesh = "%s"' % os.path.join(bowl_dir, "bowl.stl"))
    bowl = bowl.replace("center = [0.3, 0.5, 0.45]", "center = [0.3, 0.5, 0.222]").replace("every = 0.02",
                                                                                      "every = 0.0005")
    # Logistic-regression normals and detection (C3's two squares, touching at step ~360).
    c3 = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "verification", "c3_early_contact")
    with open(os.path.join(c3, "scene.toml")) as f:
        squares = f.read().replace('normal = "average"', 'normal = "logistic"').replace(
            'detection = "distance"', 'detection = "logistic"')
    # The penalty deck at h = 0.01 (17,256 particles): its sums span several 4096-particle chunks.
    penalty = re.sub(r'(?m)^method = "grid".*$', 'method = "penalty"', bowl).replace("cell_size = 0.02",
                                                                                  "cell_size = 0.01")
    check(penalty != bowl, "example 05 does not name its obstacle method")
    for label, text, steps in (("wheel", wheel, 60), ("bowl", bowl, 40), ("penalty", penalty, 60),
                               ("logistic", squares, 420)):
        outs = compare_threads(tmp, text, label, steps)
        for name in ("energy.csv", "contact.csv", "rigid_bodies.csv"):
            paths = [os.path.join(o, name) for o in outs]
            if label in ("bowl", "penalty", "logistic") and name == "rigid_bodies.csv":
                continue
            with open(paths[0]) as x, open(paths[1]) as y:
                check(x.read() == y.read(), "%s: %s differs between --threads 1 and --threads 2" % (label, name))
        rows = open(os.path.join(outs[0], "contact.csv")).read().splitlines()[1:]
        check(any(float(r.split(",")[9]) > 0 for r in rows), "%s: no contact happened in the test" % label)


def case_free_rigid_momentum(tmp):
    # Two-way coupling: a free rigid wheel (example 08) hits a free elastic slab in zero gravity,
    # with friction. The contact impulses on the slab and the reactions on the wheel are equal and
    # opposite, so the total momentum (energy.csv counts the wheel as a body) stays at its initial
    # value to round-off while the wheel's velocity changes.
    examples = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples")
    with open(os.path.join(examples, "08_free_rigid_body", "scene.toml")) as f:
        text = f.read()
    for old, new in (("gravity = [0.0, -9.81]", "gravity = [0.0, 0.0]"),
                     ('boundary = { x_min = "slip", x_max = "slip", y_min = "fixed", y_max = "open" }',
                      'boundary = { x_min = "open", x_max = "open", y_min = "open", y_max = "open" }'),
                     ("origin = [0.0, 0.0]", "origin = [-0.2, -0.3]"), ("size = [0.6, 0.4]", "size = [1.0, 0.8]"),
                     ("max = [0.6, 0.1]", "max = [0.5, 0.12]"), ("min = [0.0, 0.0]", "min = [0.1, 0.03]"),
                     ("end_time = 0.3", "end_time = 0.06")):
        check(old in text, "example 08 changed: %r not found" % old)
        text = text.replace(old, new)
    scene = write(os.path.join(tmp, "wheel.toml"), text)
    out = os.path.join(tmp, "out")
    code, _, err = run(["run", scene, "--output", out, "--quiet"], timeout=120)
    check(code == 0, "free rigid wheel on a free slab: exit %d: %s" % (code, err))
    with open(os.path.join(out, "energy.csv")) as f:
        rows = list(csv.DictReader(f))
    p0 = [float(rows[0]["momentum_x"]), float(rows[0]["momentum_y"])]
    scale = (p0[0] ** 2 + p0[1] ** 2) ** 0.5
    drift = max(abs(float(r["momentum_x"]) - p0[0]) + abs(float(r["momentum_y"]) - p0[1]) for r in rows)
    check(drift <= 1e-10 * scale, "total momentum drifts by %g of %g" % (drift, scale))
    with open(os.path.join(out, "rigid_bodies.csv")) as f:
        rb = list(csv.DictReader(f))
    v0, v1 = float(rb[0]["velocity_y"]), float(rb[-1]["velocity_y"])
    check(abs(v1 - v0) > 0.2 * abs(v0), "the wheel's velocity did not change (%g -> %g): no coupling" % (v0, v1))
    # The wheel arrives sliding (0.5 m/s along the slab) and friction spins it up; the contact torque
    # on it and the angular momentum the slab loses balance, so the total angular momentum (the
    # wheel's I omega with the inertia its motion uses, plus the slab's particles and their affine
    # spin) stays at its initial value to round-off (it drifted by 1.9e-4 of 2.744, the part of the
    # spin in the particles' own inertia, while energy.csv summed the wheel's particles).
    l0 = float(rows[0]["angular_momentum_z"])
    l_drift = max(abs(float(r["angular_momentum_z"]) - l0) for r in rows)
    check(l_drift <= 1e-10 * abs(l0), "total angular momentum drifts by %g of %g" % (l_drift, abs(l0)))
    spin = max(abs(float(r["omega_z"])) for r in rb)
    check(spin > 1.0, "friction did not spin the wheel (max |omega| %g rad/s)" % spin)


FREE_RIGID_3D = """format = 1
title = "3D free rigid body hits an elastic block with friction, zero gravity, open faces"
[simulation]
dimension = 3
end_time = 0.05
time_step = { cfl = 0.3 }
shape = "bspline2"
transfer = "apic"
scheme = "usl"
gravity = [0.0, 0.0, 0.0]
[grid]
origin = [-0.2, -0.2, -0.2]
size = [0.8, 0.6, 0.6]
cell_size = 0.02
boundary = { x_min = "open", x_max = "open", y_min = "open", y_max = "open", z_min = "open", z_max = "open" }
[[material]]
name = "foam"
model = "neo_hookean"
density = 200.0
youngs_modulus = 2.0e5
poisson_ratio = 0.3
[[material]]
name = "wood"
model = "linear_elastic"
density = 700.0
youngs_modulus = 1.0e10
poisson_ratio = 0.3
[[body]]
name = "block"
material = "foam"
particles_per_cell = 2
geometry = { box = { min = [0.0, 0.0, 0.0], max = [0.3, 0.2, 0.06] } }
[[body]]
name = "solid"
material = "wood"
particles_per_cell = 2
geometry = GEOMETRY
velocity = [0.5, 0.3, -1.0]
rigid = "free"
[contact]
fields = "body"
friction = 0.5
detection = "distance"
[output]
every = 0.05
energy_every = 0.001
"""


def angular_drift(out):
    """(max over rows of max |L_a - L_a(0)|, |L(0)|) from energy.csv, and max |omega| from rigid_bodies.csv."""
    with open(os.path.join(out, "energy.csv")) as f:
        rows = list(csv.DictReader(l for l in f if not l.startswith("#")))
    l0 = [float(rows[0]["angular_momentum_" + a]) for a in "xyz"]
    drift = max(max(abs(float(r["angular_momentum_" + a]) - l0[k]) for k, a in enumerate("xyz")) for r in rows)
    with open(os.path.join(out, "rigid_bodies.csv")) as f:
        rb = list(csv.DictReader(l for l in f if not l.startswith("#")))
    spin = max(sum(float(r["omega_" + a]) ** 2 for a in "xyz") ** 0.5 for r in rb)
    return drift, sum(x * x for x in l0) ** 0.5, spin


def case_free_rigid_angular_3d(tmp):
    # A free rigid body arrives sliding and sinking into an elastic block in zero gravity; friction
    # spins it about all three axes. A lattice sphere has an isotropic inertia, so Euler's equations
    # have no gyroscopic term and the total angular momentum (the body's c x M V + I omega, the block's
    # particles with their affine spin) is conserved to round-off (measured 9e-16 of 0.097). A box is
    # not isotropic: the explicit update of omega (contact/rigid_body.hpp) conserves it to first order
    # in dt (1.2e-7, 5.3e-8, 2.3e-8 at CFL 0.3, 0.15, 0.075).
    sphere = write(os.path.join(tmp, "sphere.toml"),
                   FREE_RIGID_3D.replace("GEOMETRY", "{ sphere = { center = [0.15, 0.1, 0.12], radius = 0.05 } }"))
    out = os.path.join(tmp, "sphere")
    code, _, err = run(["run", sphere, "--output", out, "--quiet"], timeout=120)
    check(code == 0, "3D free rigid sphere: exit %d: %s" % (code, err))
    drift, l0, spin = angular_drift(out)
    check(spin > 1.0, "friction did not spin the sphere (max |omega| %g rad/s)" % spin)
    check(drift <= 1e-12 * l0, "sphere: total angular momentum drifts by %g of %g" % (drift, l0))
    box = write(os.path.join(tmp, "box.toml"),
                FREE_RIGID_3D.replace("GEOMETRY", "{ box = { min = [0.1, 0.05, 0.08], max = [0.2, 0.12, 0.12] } }"))
    drifts = []
    for cfl in ("0.3", "0.15"):
        out = os.path.join(tmp, "box" + cfl)
        code, _, err = run(["run", box, "--output", out, "--quiet", "--set", "simulation.time_step={cfl=%s}" % cfl],
                           timeout=120)
        check(code == 0, "3D free rigid box, CFL %s: exit %d: %s" % (cfl, code, err))
        drift, l0, spin = angular_drift(out)
        check(spin > 0.2, "friction did not spin the box (max |omega| %g rad/s)" % spin)
        check(drift <= 1e-5 * l0, "box, CFL %s: total angular momentum drifts by %g of %g" % (cfl, drift, l0))
        drifts.append(drift)
    check(drifts[0] > 1.8 * drifts[1], "box: the drift does not fall with dt (%g, %g)" % tuple(drifts))


PENALTY_REST = """format = 1
title = "an elastic block seeded touching a flat penalty obstacle settles under gravity"
[simulation]
dimension = 3
end_time = 0.06
time_step = { cfl = 0.3 }
shape = "bspline2"
transfer = "apic"
scheme = "usl"
gravity = [0.0, 0.0, -9.81]
[grid]
origin = [0.0, 0.0, 0.0]
size = [0.4, 0.4, 0.4]
cell_size = 0.02
boundary = { x_min = "open", x_max = "open", y_min = "open", y_max = "open", z_min = "open", z_max = "open" }
[[material]]
name = "foam"
model = "neo_hookean"
density = 500.0
youngs_modulus = 1.0e5
poisson_ratio = 0.3
[[body]]
name = "block"
material = "foam"
particles_per_cell = 2
geometry = { box = { min = [0.1, 0.1, 0.101], max = [0.3, 0.3, 0.2] } }
[[obstacle]]
name = "floor"
mesh = "floor.stl"
friction = FRICTION
[output]
every = 0.06
energy_every = 0.0005
"""


def write_plane_stl(path, z, lo=-0.5, hi=1.5, extra=()):
    """A binary STL of the plane z over [lo, hi]^2 (two triangles; inside = below), then the
    triangles `extra`."""
    tris = [((lo, lo, z), (hi, lo, z), (hi, hi, z)), ((lo, lo, z), (hi, hi, z), (lo, hi, z))] + list(extra)
    with open(path, "wb") as f:
        f.write(b"plane".ljust(80, b" ") + struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", 0.0, 0.0, 1.0))
            for v in t:
                f.write(struct.pack("<3f", *v))
            f.write(b"\0\0")


def case_obstacle_penalty_rest(tmp):
    # A block seeded with its lowest particles inside the penalty springs' reach (the plane z = 0.1,
    # the particles 1 cm apart, the lowest at 0.1035: 0.35 cm from it, within half their size) is
    # pushed up and settles under gravity on a `method = "penalty"` obstacle. The springs are a force
    # on the grid, so E_mech = kinetic + strain - external_work (gravity's and the springs' work, both
    # by the midpoint rule) starts at 0 and only loses what the settling dissipates: under 1 % of
    # M g s, the energy of lifting the block by one particle size (measured 0.56 % to 0.06 s). At
    # rest it must not drift: from 0.1 to 0.3 s it changes by less than 0.3 % of M g s (the half
    # kicks on the particles this replaced drifted by M g^2 dt / 2 per second, 3.4 % here). No
    # particle is pushed out or ends below half its size over the plane; the springs' impulse
    # balances gravity's and the momentum; the same with friction 0.5.
    write_plane_stl(os.path.join(tmp, "floor.stl"), 0.1)
    # The third run is the capped regime: 8 particles per cell per direction make omega dt = 8 CFL = 2.4
    # for k = rho c0^2 s (unstable above 2), so k is capped at omega dt = 1 and depends on dt; it must
    # stay stable and balance momentum, and its energy is bounded more loosely (5 % of M g s).
    capped = PENALTY_REST.replace("particles_per_cell = 2", "particles_per_cell = 8").replace(
        "min = [0.1, 0.1, 0.101], max = [0.3, 0.3, 0.2]", "min = [0.1, 0.1, 0.1005], max = [0.16, 0.16, 0.14]")
    check(capped.count("particles_per_cell = 8") == 1 and "0.1005" in capped, "the capped deck was not made")
    long = PENALTY_REST.replace("end_time = 0.06", "end_time = 0.3").replace("every = 0.06", "every = 0.3")
    for mu, text, bound in (("0", long, 0.01), ("0.5", long, 0.01), ("0", capped, 0.05)):
        label = mu + ("" if text is long else " (capped)")
        scene = write(os.path.join(tmp, "rest_%s.toml" % label.replace(" ", "_")),
                      text.replace("FRICTION", mu + '\nmethod = "penalty"'))
        out = os.path.join(tmp, "rest_" + label.replace(" ", "_"))
        code, _, err = run(["run", scene, "--output", out, "--quiet"], timeout=120)
        check(code == 0, "block on a penalty floor, friction %s: exit %d: %s" % (label, code, err))
        with open(os.path.join(out, "energy.csv")) as f:
            rows = list(csv.DictReader(l for l in f if not l.startswith("#")))
        e = [float(r["kinetic_energy"]) + float(r["strain_energy"]) - float(r["external_work"]) for r in rows]
        mass = float(rows[-1]["mass"])
        size = 0.02 / (8 if "capped" in label else 2)
        scale = mass * 9.81 * size
        check(max(abs(x) for x in e) < bound * scale,
              "friction %s: max |E_mech| is %.3g of M g s" % (label, max(abs(x) for x in e) / scale))
        if text is long:
            k1 = min(range(len(rows)), key=lambda k: abs(float(rows[k]["time"]) - 0.1))
            check(abs(e[-1] - e[k1]) < 0.003 * scale,
                  "friction %s: E_mech drifts by %.3g of M g s at rest" % (label, (e[-1] - e[k1]) / scale))
        with open(os.path.join(out, "contact.csv")) as f:
            contact = list(csv.DictReader(l for l in f if not l.startswith("#")))
        check(sum(int(r["pushed"]) for r in contact) == 0, "friction %s: particles were pushed out" % label)
        check(all(int(r["nodes"]) > 0 for r in contact[1:]), "friction %s: contact was lost" % label)
        # Momentum balance: the springs' impulse (contact.csv: the mean force over each 0.5 ms row) is
        # gravity's impulse plus the block's momentum at the end.
        impulse = sum(float(r["normal_z"]) for r in contact[1:]) * 0.0005
        expected = mass * 9.81 * float(rows[-1]["time"]) + float(rows[-1]["momentum_z"])
        check(abs(impulse - expected) < 1e-9 * mass * 9.81 * float(rows[-1]["time"]),
              "friction %s: spring impulse %.5g N s, gravity's plus the final momentum %.5g" % (label, impulse, expected))
        frames = check_output_valid(out)
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "verification", "lib"))
        import materia_verify
        z = materia_verify.read_vtu(os.path.join(out, frames[-1]))[0][:, 2]
        check(z.min() > 0.1 and z.min() < 0.105, "friction %s: lowest particle at z = %.5f m" % (label, z.min()))


def case_obstacle_penalty_incline(tmp):
    # The block of obstacle_penalty_rest under gravity tilted by 20 degrees (an incline free of
    # staircases) on a `method = "penalty"` floor. The friction acts on the grid
    # (boundary/penalty.hpp), so "stick" holds the block (a friction kick on the particles alone let
    # it creep at 0.011 m/s). With friction 0.3 it slides at a = g (sin 20 - 0.3 cos 20) =
    # 0.590 m/s^2 (the least-squares slope of the velocity over 0.5-1 s: the block keeps vibrating,
    # +-0.012 m/s about the line; measured +0.9 %, +1.0 % over 0.4-1 s; the grid collider +2.4 %),
    # without at g sin 20.
    write_plane_stl(os.path.join(tmp, "floor.stl"), 0.1)
    theta = math.radians(20.0)
    g = 9.81
    tilted = PENALTY_REST.replace("gravity = [0.0, 0.0, -9.81]",
                                  "gravity = [%r, 0.0, %r]" % (g * math.sin(theta), -g * math.cos(theta)))
    tilted = tilted.replace("size = [0.4, 0.4, 0.4]", "size = [1.2, 0.4, 0.4]").replace("every = 0.06", "every = 1.0")
    tilted = tilted.replace("energy_every = 0.0005", "energy_every = 0.005")
    check(tilted.count("gravity = [3.35") == 1 and "size = [1.2" in tilted, "the incline deck was not made")
    for mu, end in (('"stick"', 0.6), ("0.3", 1.0), ("0", 0.3)):
        label = mu.strip('"')
        scene = write(os.path.join(tmp, "incline_%s.toml" % label),
                      tilted.replace("end_time = 0.06", "end_time = %g" % end)
                      .replace("FRICTION", mu + '\nmethod = "penalty"'))
        out = os.path.join(tmp, "incline_" + label)
        code, _, err = run(["run", scene, "--output", out, "--quiet"], timeout=120)
        check(code == 0, "block on a tilted penalty floor, friction %s: exit %d: %s" % (label, code, err))
        with open(os.path.join(out, "energy.csv")) as f:
            rows = list(csv.DictReader(l for l in f if not l.startswith("#")))
        t = [float(r["time"]) for r in rows]
        v = [float(r["momentum_x"]) / float(r["mass"]) for r in rows]
        if label == "stick":
            # The block vibrates (gravity is applied at once; +-0.014 m/s in the first 0.02 s), so
            # what is asserted is its displacement along the incline, the trapezoid rule over the
            # rows: measured 0.10 mm over 0.6 s, 0.018 mm over the last 0.3 s (the creep was 6.6 mm
            # and 3.2 mm).
            x = [0.0]
            for k in range(len(t) - 1):
                x.append(x[-1] + 0.5 * (v[k] + v[k + 1]) * (t[k + 1] - t[k]))
            half = min(range(len(t)), key=lambda k: abs(t[k] - 0.3))
            check(abs(x[-1]) < 5e-4, "stick: the block moved %.3g m in %g s" % (x[-1], t[-1]))
            check(abs(x[-1] - x[half]) < 1e-4, "stick: the block moved %.3g m after 0.3 s" % (x[-1] - x[half]))
            continue
        fit = [(a, b) for a, b in zip(t, v) if a >= (0.5 if label == "0.3" else 0.1) - 1e-9]
        n = len(fit)
        mt, mv = sum(a for a, _ in fit) / n, sum(b for _, b in fit) / n
        slope = sum((a - mt) * (b - mv) for a, b in fit) / sum((a - mt) ** 2 for a, _ in fit)
        exact = g * (math.sin(theta) - float(mu) * math.cos(theta))
        check(abs(slope / exact - 1) < 0.02, "friction %s: a = %.4f m/s^2, exact %.4f" % (label, slope, exact))


def case_sparse_domain(tmp):
    # A small block in a domain of 1000^3 cells: the sparse grid stores only the blocks near the
    # particles, so the run starts at once and its memory follows the particles.
    text = scene_3d_domain(10.0, 0.01, 0.1, "center = [5.0, 5.0, 5.0], radius = 0.05")
    scene = write(os.path.join(tmp, "scene.toml"), text)
    out = os.path.join(tmp, "out")
    start = time.time()
    code, _, err = run(["run", scene, "--output", out, "--quiet", "--steps", "10"], timeout=120)
    check(code == 0, "a block in a 1000^3-cell domain: exit %d: %s" % (code, err.strip()))
    check(time.time() - start < 60, "10 steps in a 1000^3-cell domain took %.1f s" % (time.time() - start))
    code, text_out, err = run(["check", scene], timeout=30)
    check(code == 0, "check: exit %d: %s" % (code, err))
    gib = re.search(r"memory estimate:\s+([0-9.]+) MiB", text_out)
    check(gib is not None and float(gib.group(1)) < 200, "the estimate is not sparse: %r" % text_out)


def case_particle_leaves_grid(tmp):
    # The block moves up at 20 m/s through an open top face: the run must stop, naming the particle.
    text = scene_2d(boundary='y_max = "open"', velocity='"0.0", "20.0"', every=0.004).replace(
        "gravity = [0.0, -9.81]", "gravity = [0.0, 0.0]")
    scene = write(os.path.join(tmp, "scene.toml"), text)
    out = os.path.join(tmp, "out")
    code, _, err = run(["run", scene, "--output", out, "--quiet"])  # --quiet must not hide the error
    check(code == 1, "a particle leaving the grid: exit %d, expected 1 (stderr: %s)" % (code, err.strip()))
    m = re.search(r"step (\d+) .*particle (\d+) of body '(\w+)' at \(([-+\deE.]+), ([-+\deE.]+)\)", err)
    check(m, "the message does not name the step, particle, body and position: %r" % err)
    step, pid, body, x, y = int(m.group(1)), int(m.group(2)), m.group(3), float(m.group(4)), float(m.group(5))
    check(body == "block", "the message names body %r" % body)
    check(0 <= pid < 256, "particle id %d out of range" % pid)
    check(y > 1.0 and 0.3 <= x <= 0.7, "the reported position (%g, %g) is not outside the top face" % (x, y))
    check(step > 0, "step %d" % step)
    check("left the grid" in err, "the message does not say the particle left the grid: %r" % err)
    info = read_json(os.path.join(out, "run.json"))
    check(info["status"] == "failed", "run.json status %r, expected 'failed'" % info["status"])
    check("particle %d" % pid in info.get("error", ""), "run.json does not record the error")
    check(info["steps"] == step, "run.json steps %s, the message says step %d" % (info["steps"], step))
    with open(os.path.join(out, "log.txt")) as f:
        check("particle %d" % pid in f.read(), "log.txt does not record the error")
    listed = check_output_valid(out, 256)
    check(len(listed) >= 2, "expected frames written before the failure, the pvd lists %s" % listed)
    check(sorted(listed) == vtu_files(out), "frames on disk %s differ from the pvd %s" % (vtu_files(out), listed))


def case_sigterm(tmp):
    # 5e5 frames to the end: past the default limits.frames, raised here (the run is stopped early).
    scene = write(os.path.join(tmp, "scene.toml"),
                  scene_2d(end_time=1000.0, cell_size=0.02, every=0.002) + "\n[limits]\nframes = 1e6\n")
    out = os.path.join(tmp, "out")
    p = subprocess.Popen([MATERIA, "run", scene, "--output", out, "--quiet", "--threads", "1"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    pvd = os.path.join(out, "particles.pvd")
    deadline = time.time() + 30
    try:
        while time.time() < deadline:
            if os.path.isfile(pvd) and len(ET.parse(pvd).getroot().findall(".//DataSet")) >= 3:
                break
            check(p.poll() is None, "the run ended before it was signalled (exit %s)" % p.returncode)
            time.sleep(0.02)
        else:
            raise Failure("no frames appeared within 30 s")
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    check(p.returncode == 128 + signal.SIGTERM, "SIGTERM: exit %d, expected %d" % (p.returncode, 128 + signal.SIGTERM))
    info = read_json(os.path.join(out, "run.json"))
    check(info["status"] == "interrupted", "run.json status %r, expected 'interrupted'" % info["status"])
    listed = check_output_valid(out, info["particles"])
    check(sorted(listed) == vtu_files(out), "frames on disk %s differ from the pvd %s" % (vtu_files(out), listed))
    check(info["frames"] == len(listed), "run.json frames %s, the pvd lists %d" % (info["frames"], len(listed)))
    with open(os.path.join(out, "log.txt")) as f:
        log = f.read()
    check("interrupted" in log, "log.txt does not say the run was interrupted: %r" % log[-300:])


def case_list(tmp):
    expect = {
        "materials": ["linear_elastic", "neo_hookean", "tait_fluid", "linear_in_f", "hencky_1d", "density", "kg/m^3"],
        "shapes": ["linear", "gimp", "cpdi", "bspline2", "bspline3"],
        "transfers": ["pic", "flip", "apic", "mls"],
        "schemes": ["usf", "usl", "musl"],
        "boundaries": ["slip", "fixed", "open", "velocity", "contact"],
    }
    for topic, words in expect.items():
        code, out, err = run(["list", topic])
        check(code == 0, "list %s: exit %d" % (topic, code))
        for w in words:
            check(w in out, "list %s does not mention %r" % (topic, w))
    # Every name `materia list` prints for a closed choice is one the scene reader takes (both read
    # the same name table), and every listed material model reads from a scene of its own.
    scene = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "02_two_disks",
                         "scene.toml")
    for topic, key in (("shapes", "simulation.shape"), ("transfers", "simulation.transfer"),
                       ("schemes", "simulation.scheme"), ("boundaries", "grid.boundary.x_min")):
        _, out, _ = run(["list", topic])
        names = [l.split()[0] for l in out.splitlines()[1:] if l.startswith("  ") and l.split()]
        check(len(names) >= 3, "list %s: no names found in %r" % (topic, out))
        for name in names:
            if name == "velocity":
                continue  # written as a table, { velocity = [...] }
            code, _, err = run(["check", scene, "--set", "%s=%s" % (key, name)])
            check(code == 0, "list %s names %r, which check refuses: %s" % (topic, name, err.strip()[-300:]))
    # The key topics list exactly the keys the reader takes (its "unknown key" message names them).
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples")
    rigid = os.path.join(here, "08_free_rigid_body", "scene.toml")
    with open(os.path.join(here, "05_ball_in_bowl", "scene.toml")) as f:
        bowl = f.read().replace('mesh = "bowl.stl"', 'mesh = "%s"\nnosuch = 1' % os.path.join(here, "05_ball_in_bowl",
                                                                                          "bowl.stl"))
    with open(rigid) as f:
        load = f.read() + '\n[[load]]\nbodies = ["slab"]\nbody_force = [0, 0]\nnosuch = 1\n'
    for topic, args in (("contact", [rigid, "--set", "contact.nosuch=1"]), ("output", [rigid, "--set", "output.nosuch=1"]),
                        ("limits", [rigid, "--set", "limits.nosuch=1"]),
                        ("obstacles", [write(os.path.join(tmp, "bowl.toml"), bowl)]),
                        ("loads", [write(os.path.join(tmp, "load.toml"), load)])):
        _, out, _ = run(["list", topic])
        listed = {l.split()[0] for l in out.splitlines()[1:] if l.startswith("  ") and l.split()}
        code, _, err = run(["check"] + args)
        m = re.search(r"valid: ([^)]*)\)", err)
        check(code == 2 and m, "%s: an unknown key is not refused with the valid keys: %r" % (topic, err))
        valid = {k.strip() for k in m.group(1).split(",")}
        check(listed == valid, "list %s shows %s; the reader takes %s" % (topic, sorted(listed), sorted(valid)))
    code, _, err = run(["list", "matrials"])
    check(code == 2, "list of an unknown topic: exit %d, expected 2" % code)
    check("materials" in err, "no suggestion for an unknown topic: %r" % err)
    code, out, _ = run(["--version"])
    check(code == 0 and out.startswith("materia "), "--version: exit %d, %r" % (code, out))


def case_check(tmp):
    text = scene_2d(velocity='"0.0", "0.0"')
    scene = write(os.path.join(tmp, "scene.toml"), text)
    code, out, err = run(["check", scene])
    check(code == 0, "check: exit %d: %s" % (code, err))
    check(re.search(r"^\s*particles:\s+\d+ in 1 body$", out, re.M), "check: not '... in 1 body':\n%s" % out)

    def number(label):
        m = re.search(r"^\s*%s:\s+([-+\deE.]+)" % label, out, re.M)
        check(m, "check does not print %r:\n%s" % (label, out))
        return float(m.group(1))

    E, nu, rho, h = 1.0e6, 0.3, 1000.0, 0.05
    lam, mu = E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))
    c = ((lam + 2 * mu) / rho) ** 0.5
    check(abs(number("wave speed") - c) < 1e-5 * c, "wave speed %g, expected %g" % (number("wave speed"), c))
    dt = 0.3 * h / c
    check(abs(number("time step") - dt) < 1e-5 * dt, "time step %g, expected %g" % (number("time step"), dt))
    check(number("particles") == 256, "particles %g, expected 256" % number("particles"))
    check(number("memory estimate") > 0, "no memory estimate")
    check(re.search(r"memory estimate:.*(MiB|GiB)", out), "the memory estimate has no unit")
    check(not os.path.exists(os.path.join(tmp, "out")), "check created output")
    # --set reaches check too.
    code, out, err = run(["check", scene, "--set", "grid.cell_size=0.025"])
    check(code == 0, "check --set: exit %d: %s" % (code, err))
    check(number("particles") == 1024, "check --set grid.cell_size=0.025: particles %g, expected 1024" % number("particles"))


def case_check_obstacle(tmp):
    # materia check names each mesh obstacle and the distance field it will sample (the bowl of
    # example 05: 1800 triangles; a lattice at half the cell size, 0.01 m).
    scene = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "05_ball_in_bowl",
                         "scene.toml")
    code, out, err = run(["check", scene], timeout=60)
    check(code == 0, "check of example 05: exit %d: %s" % (code, err))
    check(re.search(r"^\s*obstacle:\s+bowl, 1800 triangles.*friction 0.3, grid collider$", out, re.M),
          "no obstacle line:\n%s" % out)
    # Example 10 reads the same mesh with the penalty method, and check says so.
    ten = os.path.join(os.path.dirname(scene), "..", "10_penalty_obstacle", "scene.toml")
    code10, out10, err10 = run(["check", ten], timeout=60)
    check(code10 == 0 and re.search(r"^\s*obstacle:\s+bowl, 1800 triangles.*penalty springs on the particles$", out10,
                                    re.M), "example 10: exit %d: %s%s" % (code10, out10, err10))
    check("not on rigid" not in out10, "example 10 has no rigid body:\n%s" % out10)
    # Obstacles do not act on rigid bodies: check says so for each one.
    with open(ten) as f:
        text = f.read()
    bowl = os.path.abspath(os.path.join(os.path.dirname(ten), "..", "05_ball_in_bowl", "bowl.stl"))
    text = text.replace('mesh = "../05_ball_in_bowl/bowl.stl"', 'mesh = "%s"' % bowl).replace("[[obstacle]]", """[[body]]
name = "stone"
material = "rubber"
geometry = { sphere = { center = [0.7, 0.5, 0.6], radius = 0.05 } }
rigid = "free"

[contact]
fields = "body"

[[obstacle]]""")
    check(text.count("stone") == 1 and bowl in text, "the rigid-body deck was not made")
    code_r, out_r, err_r = run(["check", write(os.path.join(tmp, "rigid.toml"), text)], timeout=60)
    check(code_r == 0 and re.search(r"^\s*not on rigid\s+stone: an obstacle does not act on rigid bodies", out_r, re.M),
          "a rigid body beside an obstacle: exit %d: %s%s" % (code_r, out_r, err_r))
    m = re.search(r"distance field\s+(\d+) x (\d+) x (\d+) points at ([\deE.+-]+) m, exact within ([\deE.+-]+) m "
                  r"\(([\d.]+) MiB\)", out)
    check(m, "no distance field line:\n%s" % out)
    nx, ny, nz, spacing, band, mib = (int(m.group(1)), int(m.group(2)), int(m.group(3)), float(m.group(4)),
                                      float(m.group(5)), float(m.group(6)))
    check(nx > 1 and ny > 1 and nz > 1 and spacing > 0 and band > spacing, "distance field %s" % m.group(0))
    check(abs(mib - 4.0 * nx * ny * nz / 1048576.0) < 0.06, "distance field memory %g MiB for %d points" % (mib, nx * ny * nz))
    # The memory estimate, made from the scene before anything is built, counts the same field (and
    # the mesh: 1800 triangles of 72 bytes), and its total adds it. Both figures are printed to 0.1 MiB,
    # hence the tolerances; the unit test ContactScene.ObstacleMeshIsScaledTranslatedAndSampled
    # compares the bytes exactly.
    e = re.search(r"memory estimate:\s+([\d.]+) MiB \(grid ([\d.]+) MiB, particles ([\d.]+) MiB, obstacles ([\d.]+) MiB\)", out)
    check(e, "the memory estimate does not count the obstacle:\n%s" % out)
    total, grid_mib, part_mib, obst_mib = (float(e.group(k)) for k in range(1, 5))
    check(abs(obst_mib - (mib + 1800 * 72 / 1048576.0)) < 0.11, "obstacle estimate %g MiB, field %g MiB" % (obst_mib, mib))
    check(abs(total - (grid_mib + part_mib + obst_mib)) < 0.16, "estimate total %g MiB is not its parts' sum" % total)


def case_grid_too_large(tmp):
    # A column of 1e12 cells in a grid of 1e15: the particles and the grid blocks they reach cannot
    # fit. (The grid alone costs nothing: only the blocks near particles are stored, see below.)
    text = scene_3d_domain(1.0e5, 1.0, 1.0e4, "center = [5.0, 5.0, 5.0], radius = 1.5")
    scene = write(os.path.join(tmp, "scene.toml"), text)
    out = os.path.join(tmp, "out")
    start = time.time()
    code, _, err = run(["run", scene, "--output", out, "--quiet"], timeout=30)
    check(code == 2, "a column of 1e12 cells: exit %d, expected 2 (stderr %s)" % (code, err.strip()))
    check(re.search(r"\d+(\.\d+)?(e\+?\d+)? ?[GTP]iB", err), "the message gives no memory estimate: %r" % err)
    check("cell_size" in err, "the message does not say what to change: %r" % err)
    check(not os.path.exists(out), "a refused run created the output directory")
    check(time.time() - start < 10, "the refusal took %.1f s" % (time.time() - start))
    code, _, err = run(["check", scene], timeout=30)
    check(code == 2, "check of a column of 1e12 cells: exit %d, expected 2" % code)
    # The same grid with a small column and ball: nothing is sized by the domain, so check accepts
    # it at once with an estimate that follows the particles.
    text = scene_3d_domain(1.0e5, 1.0, 2.0, "center = [5.0, 5.0, 5.0], radius = 1.5")
    scene = write(os.path.join(tmp, "small.toml"), text)
    start = time.time()
    code, text_out, err = run(["check", scene], timeout=30)
    check(code == 0, "check of a small body in a grid of 1e15 cells: exit %d: %s" % (code, err.strip()))
    mib = re.search(r"memory estimate:\s+([0-9.]+) MiB", text_out)
    check(mib is not None and float(mib.group(1)) < 200, "the estimate is not sparse: %r" % text_out)
    check(time.time() - start < 10, "check took %.1f s" % (time.time() - start))


def refused(tmp, name, text, fragments, timeout=20):
    """`check` and `run` of the scene `text` exit 2 at once with every fragment in the message, and
    the run writes nothing."""
    scene = write(os.path.join(tmp, name + ".toml"), text)
    out = os.path.join(tmp, name + "_out")
    for cmd in (["check", scene], ["run", scene, "--output", out, "--quiet", "--steps", "5"]):
        start = time.time()
        try:
            code, _, err = run(cmd, timeout=timeout)
        except subprocess.TimeoutExpired:
            raise Failure("%s: %s did not end within %d s" % (name, cmd[0], timeout))
        check(code == 2, "%s: %s exit %d, expected 2 (stderr %r)" % (name, cmd[0], code, err.strip()[:300]))
        for f in fragments:
            check(f in err, "%s: %s message lacks %r: %r" % (name, cmd[0], f, err.strip()[:400]))
        check(time.time() - start < 10, "%s: the refusal took %.1f s" % (name, time.time() - start))
    check(not os.path.exists(out), "%s: a refused run created its output directory" % name)


def case_runaway(tmp):
    # Scenes that would never end or would write without end are refused before anything runs.
    base = scene_2d(every=0.01)
    refused(tmp, "energy_every", base + "energy_every = 1e-300\n", ["energy_every", "limits.energy_rows"])
    refused(tmp, "every", base.replace("every = 0.01", "every = 1e-15"), ["[output] every", "limits.frames"])
    stiff = base.replace("youngs_modulus = 1.0e6", "youngs_modulus = 1.0e300").replace(
        "density = 1000.0", "density = 1.0e-300")
    refused(tmp, "stiff", stiff, ["wave speed"])  # c = sqrt(E / rho) overflows
    light = base.replace("density = 1000.0", "density = 1.0e-300")
    refused(tmp, "light", light, ["limits.steps", "density"])
    # A bound the user lowers applies; one they raise lets the scene run.
    refused(tmp, "lowered", base + "\n[limits]\nsteps = 100\n", ["limits.steps = 100"])
    light = base.replace("density = 1000.0", "density = 1.0e-9")  # about 2.5e9 steps
    refused(tmp, "light_default", light, ["limits.steps = 1e+08"])
    scene = write(os.path.join(tmp, "raised.toml"), light + "\n[limits]\nsteps = 1e10\n")
    code, _, err = run(["check", scene], timeout=20)
    check(code == 0, "a raised limits.steps was not honoured: exit %d: %s" % (code, err.strip()[:300]))
    # Every body rigid and at rest: no signal speed, no time step from the CFL condition.
    rigid = base.replace('velocity = [', 'rigid = "fixed"\nvelocity = [').replace(
        '"0.5 * (Y - 0.3)", "-0.5 * (X - 0.5)"', '"0.0", "0.0"')
    rigid = rigid.replace("[[body]]", "[contact]\n\n[[body]]", 1)
    refused(tmp, "rigid", rigid, ["cannot advance", "fixed"])
    fixed = rigid.replace('scheme = "usl"', 'scheme = "usl"\ntime_step = { fixed = 1e-3 }')
    scene = write(os.path.join(tmp, "rigid_fixed.toml"), fixed)
    code, _, err = run(["run", scene, "--output", os.path.join(tmp, "rigid_out"), "--quiet", "--steps", "5"],
                       timeout=30)
    check(code == 0, "a rigid-only scene with a fixed step: exit %d: %s" % (code, err.strip()[:300]))


def case_non_finite(tmp):
    # Values that are not finite are bad input, found by `check` with the key's location.
    base = scene_2d(every=0.01)
    vel = '"0.5 * (Y - 0.3)", "-0.5 * (X - 0.5)"'
    refused(tmp, "nan", base.replace(vel, "nan, 0.0"), ["velocity", "finite"])
    refused(tmp, "inf", base.replace(vel, "inf, 0.0"), ["velocity", "finite"])
    for k, expr in enumerate(["0/0", "1/0", "1e308*1e308"]):
        refused(tmp, "const%d" % k, base.replace(vel, '"%s", "0.0"' % expr), ["velocity", expr, "finite"])
    refused(tmp, "field", base.replace(vel, '"log(X - 0.32)", "0.0"'), ["velocity", "X = (0.3", "finite"])
    wall = base.replace('y_max = "slip"', 'y_max = { velocity = ["0.0", "sqrt(-1 - t)"] }')
    refused(tmp, "wall", wall, ["y_max", "sqrt(-1 - t)", "finite"])
    youngs = base.replace("youngs_modulus = 1.0e6", "youngs_modulus = 1.0e308").replace(
        "poisson_ratio = 0.3", "poisson_ratio = 0.49")  # lambda = E nu / ((1 + nu)(1 - 2 nu)) overflows
    refused(tmp, "youngs", youngs, ["wave speed"])
    kg = base.replace("youngs_modulus = 1.0e6\npoisson_ratio = 0.3", "bulk_modulus = 1.7e308\nshear_modulus = 1.7e308")
    refused(tmp, "kg", kg, ["wave speed"])
    points = base.replace('geometry = { box = { min = [0.3, 0.1], max = [0.7, 0.5] } }',
                          'geometry = { file = "points.csv" }')
    for name, text in [("inf_volume", "x,y,volume\n0.5,0.3,inf\n"), ("junk", "x,y,volume\n0.5,0.3,0.11abc\n"),
                       ("bytes", "x,y,volume\n0.5,\x01\x1b[31m\xff,0.1\n")]:
        with open(os.path.join(tmp, "points.csv"), "w", encoding="latin-1") as f:
            f.write(text)
        refused(tmp, name, points, ["points.csv:2", "not a finite number"])
        code, _, err = run(["check", os.path.join(tmp, name + ".toml")])
        check("\x1b" not in err and "\x01" not in err, "%s: control characters reach the terminal: %r" % (name, err))


def case_names_and_meshes(tmp):
    # Names end up in CSV rows and terminal lines: empty ones, commas, quotes and control
    # characters are refused. STL paths and facets that cannot be used are named.
    base = scene_2d(every=0.01)
    for label, name in [("empty", ""), ("comma", "a,b"), ("quote", 'a\\"b'), ("newline", "a\\nb"),
                        ("escape", "a\\u001b[31m")]:
        refused(tmp, "body_" + label, base.replace('name = "block"', 'name = "%s"' % name), ["[[body]]", "'name'"])
    refused(tmp, "material_comma", base.replace('name = "rubber"', 'name = "rub,ber"').replace(
        'material = "rubber"', 'material = "rub,ber"'), ["[[material]]", "'name'"])
    deck = PENALTY_REST.replace("FRICTION", "0")
    os.makedirs(os.path.join(tmp, "floor.stl"))  # a directory where the mesh should be
    refused(tmp, "stl_directory", deck, ["mesh", "is a directory"])
    os.rmdir(os.path.join(tmp, "floor.stl"))
    # A degenerate facet (three collinear vertices) is left out and counted by check.
    write_plane_stl(os.path.join(tmp, "floor.stl"), 0.1, extra=[((0.0, 0.0, 0.1), (0.5, 0.5, 0.1), (1.0, 1.0, 0.1))])
    scene = write(os.path.join(tmp, "degenerate.toml"), deck)
    code, out, err = run(["check", scene], timeout=60)
    check(code == 0, "a mesh with one degenerate facet: exit %d: %s" % (code, err.strip()[:300]))
    check(re.search(r"obstacle:\s+\S+, 2 triangles", out) and "1 facets of zero area" in out,
          "check does not count the degenerate facet:\n%s" % out)
    refused(tmp, "stl_huge", deck.replace('mesh = "floor.stl"', 'mesh = "floor.stl"\nscale = 1e300'),
            ["mesh", "1e12 m"])


def case_sigint_setup(tmp):
    # SIGINT during the set-up (seeding about 2e6 particles, some seconds) ends the process within a second.
    text = scene_3d_domain(2.0, 0.0125, 0.8, "center = [1.8, 1.8, 1.8], radius = 0.1")
    scene = write(os.path.join(tmp, "scene.toml"), text)
    out = os.path.join(tmp, "out")
    p = subprocess.Popen([MATERIA, "run", scene, "--output", out, "--quiet"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(0.5)
        check(p.poll() is None, "the set-up ended within 0.5 s (exit %s): make the scene larger" % p.returncode)
        p.send_signal(signal.SIGINT)
        start = time.time()
        p.communicate(timeout=10)
        waited = time.time() - start
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    check(p.returncode == 128 + signal.SIGINT, "SIGINT in set-up: exit %d, expected %d" % (p.returncode,
                                                                                       128 + signal.SIGINT))
    check(waited < 1.0, "SIGINT in set-up took %.2f s to end the process" % waited)


CASES = {name[5:]: fn for name, fn in sorted(globals().items()) if name.startswith("case_")}


def main(argv):
    global MATERIA
    if len(argv) < 2:
        print(__doc__)
        return 2
    MATERIA = os.path.abspath(argv[1])
    names = argv[2:] or list(CASES)
    failed = []
    for name in names:
        if name not in CASES:
            print("unknown case %r (cases: %s)" % (name, ", ".join(CASES)))
            return 2
        tmp = tempfile.mkdtemp(prefix="materia_cli_%s_" % name)
        start = time.time()
        try:
            CASES[name](tmp)
        except (Failure, AssertionError, ET.ParseError, json.JSONDecodeError, subprocess.TimeoutExpired, OSError) as e:
            failed.append(name)
            print("FAIL %s (%.1f s): %s\n     files kept in %s" % (name, time.time() - start, e, tmp))
            continue
        print("ok   %s (%.1f s)" % (name, time.time() - start))
        shutil.rmtree(tmp, ignore_errors=True)
    if failed:
        print("%d of %d cases failed: %s" % (len(failed), len(names), ", ".join(failed)))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

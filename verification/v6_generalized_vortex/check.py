#!/usr/bin/env python3
"""V6 generalized vortex (Kamojjala et al. 2015): manufactured large-shear rotation of a neo-Hookean annulus.

Exact motion x = Q(alpha(R, t)) X, alpha = sin(pi t) (4R-3)^2 (4R-5)^2 on 0.75 <= R <= 1.25, driven by
the body force of scene.toml (derived in README.md; re-derived here by finite differences of the exact
motion as a guard against typos). Error measure: the volume-weighted L2 norm of x_p - x(X_p, t) over
the particles, divided by the peak displacement d_peak = 2 sin(1/2) = 0.9589 m (R = 1, t = 0.5).

Full: bspline2 and cpdi (APIC, USL, 6 x 6 particles per cell) on 32, 64, 128 cells across [-1.5, 1.5]^2,
compared at t = 0.5 and t = 1. Targets (verification/TARGETS.md): e <= 2e-2 at 64 cells, order >= 1.5.
Fast: the same two shapes on 32 and 64 cells, compared at t = 0.25 only (targets in README.md).
"""
import os
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
E, NU, RHO0 = 1000.0, 0.3, 1000.0
MU, LAM = E / (2 * (1 + NU)), E * NU / ((1 + NU) * (1 - 2 * NU))
D_PEAK = 2 * np.sin(0.5)
WIDTH = 3.0

FULL = {"cells": [32, 64, 128], "times": [0.5, 1.0], "ppc": 6, "target": 2e-2, "order": 1.5}
# Fast mode, measured (README.md): bspline2 e64 = 3.02e-2, order 1.76; cpdi e64 = 1.33e-2, order 2.04. The e64
# bounds are regression bounds; the order target is verification/TARGETS.md's (physics).
FAST = {"cells": [32, 64], "times": [0.25], "ppc": {"bspline2": 4, "cpdi": 6},
        "target": {"bspline2": 3.5e-2, "cpdi": 1.6e-2}, "order": 1.5}
SHAPES = ["bspline2", "cpdi"]


def exact_position(X, t):
    R = np.hypot(X[:, 0], X[:, 1])
    a = np.sin(np.pi * t) * ((4 * R - 3) * (4 * R - 5)) ** 2
    c, s = np.cos(a), np.sin(a)
    return np.stack([c * X[:, 0] - s * X[:, 1], s * X[:, 0] + c * X[:, 1]], axis=1)


def body_force_fd(X, Y, t, h=1e-4):
    """b = a - div(P)/rho0 by central differences of the exact motion (independent of the README algebra)."""
    def x(X, Y, t):
        return exact_position(np.array([[X, Y]]), t)[0]

    def P(X, Y):
        d = 1e-5
        F = np.column_stack([(x(X + d, Y, t) - x(X - d, Y, t)) / (2 * d), (x(X, Y + d, t) - x(X, Y - d, t)) / (2 * d)])
        Fit = np.linalg.inv(F).T
        return MU * (F - Fit) + LAM * np.log(np.linalg.det(F)) * Fit

    acc = (x(X, Y, t + h) - 2 * x(X, Y, t) + x(X, Y, t - h)) / h**2
    div = (P(X + h, Y)[:, 0] - P(X - h, Y)[:, 0]) / (2 * h) + (P(X, Y + h)[:, 1] - P(X, Y - h)[:, 1]) / (2 * h)
    return acc - div / RHO0


def check_body_force(rep):
    with open(SCENE, "rb") as f:
        bf = tomllib.load(f)["load"][0]["body_force"]
    env = {"sqrt": np.sqrt, "sin": np.sin, "cos": np.cos, "pi": np.pi}
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(40):
        R, th, t = rng.uniform(0.76, 1.24), rng.uniform(0, 2 * np.pi), rng.uniform(0.01, 0.99)
        X, Y = R * np.cos(th), R * np.sin(th)
        b_scene = np.array([eval(e.replace("^", "**"), dict(env, X=X, Y=Y, t=t)) for e in bf])
        b_fd = body_force_fd(X, Y, t)
        worst = max(worst, np.linalg.norm(b_scene - b_fd) / max(1.0, np.linalg.norm(b_fd)))
    rep.physics("scene body force vs finite-difference momentum balance (relative)", worst, "<= 1e-5", worst <= 1e-5)


def position_error(out, t):
    pts, f = mv.frame_at(out, t)
    x = pts[:, :2]
    X = x - f["displacement"][:, :2]
    V0 = f["volume"] / f["J"]
    e = np.linalg.norm(x - exact_position(X, t), axis=1)
    return float(np.sqrt(np.sum(V0 * e**2) / np.sum(V0)) / D_PEAK)


def main():
    args = mv.parse_args(__doc__)
    rep = mv.Report("v6_generalized_vortex", args)
    check_body_force(rep)
    cfg = FAST if args.fast else FULL
    suffix = "_fast" if args.fast else ""
    t_end = max(cfg["times"])
    errors = {}
    for shape in SHAPES:
        ppc = cfg["ppc"][shape] if isinstance(cfg["ppc"], dict) else cfg["ppc"]
        for n in cfg["cells"]:
            out = os.path.join(args.results, f"v6_generalized_vortex{suffix}_{shape}_{n}")
            sets = [f"simulation.shape={shape}", f"grid.cell_size={WIDTH / n!r}", f"simulation.end_time={t_end}",
                    f"output.every={min(cfg['times'])}", f"body.annulus.particles_per_cell={ppc}"]
            try:
                mv.run(args, SCENE, out, sets=sets)
                stopped = None
            except SystemExit as ex:  # the run failed part-way: its frames so far are valid
                stopped = str(ex)
            for t in cfg["times"]:
                try:
                    err = position_error(out, t)
                except (SystemExit, FileNotFoundError):
                    err = float("inf")
                errors[(shape, n, t)] = err
                print(f"  {shape:8s} {n:4d} cells ppc {ppc}  t = {t:4.2f}  e = {err:.4e}"
                      + (f"   (run stopped: {stopped})" if stopped and not np.isfinite(err) else ""))
            rep.data[f"{shape}_{n}_stopped"] = stopped
    n_ref = 64
    for shape in SHAPES:
        target = cfg["target"][shape] if isinstance(cfg["target"], dict) else cfg["target"]
        for t in cfg["times"]:
            es = [errors[(shape, n, t)] for n in cfg["cells"]]
            rep.data[f"{shape}_t{t}_errors"] = dict(zip(map(str, cfg["cells"]), es))
            e64 = errors[(shape, n_ref, t)]
            rep.check(f"{shape} t = {t}: position L2 error / d_peak at {n_ref} cells", e64, f"<= {target:g}",
                      e64 <= target, tier="regression" if args.fast else "physics")  # fast: measured bound
            with np.errstate(all="ignore"):
                orders = mv.order(es, [WIDTH / n for n in cfg["cells"]]) if all(np.isfinite(es)) else [float("nan")]
            rep.data[f"{shape}_t{t}_orders"] = orders
            o = min(orders)
            rep.physics(f"{shape} t = {t}: observed order {cfg['cells']} (min over refinements)", o,
                        f">= {cfg['order']}", np.isfinite(o) and o >= cfg["order"])

    plt = mv.plt()
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    hs = np.array([WIDTH / n for n in cfg["cells"]])
    for shape in SHAPES:
        for t in cfg["times"]:
            es = np.array([errors[(shape, n, t)] for n in cfg["cells"]])
            ok = np.isfinite(es)
            ax.loglog(hs[ok], es[ok], "o-", label=f"{shape}, t = {t}")
    if not isinstance(cfg["target"], dict):
        ax.axhline(cfg["target"], color="k", ls=":", lw=0.8, label="target at 64 cells")
    ax.loglog(hs, 0.5 * (hs / hs[-1]) ** 1.5 * max(1e-3, min(errors.values())), "k--", lw=0.8, label="slope 1.5")
    ax.set_xlabel("cell size h (m)")
    ax.set_ylabel("position L2 error / peak displacement")
    ax.set_title("V6 generalized vortex, APIC, USL")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

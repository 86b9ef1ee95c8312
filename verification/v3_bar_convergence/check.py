#!/usr/bin/env python3
"""V3 of verification/TARGETS.md: large-amplitude fixed-free bar (linear_in_f) and convergence orders.

Exact: u(X, t) = (v0/omega1) sin(beta1 X) sin(omega1 t). Error: the L2 (RMS, volume-weighted over the
particles, X = position - displacement) displacement error at t = T1 = 10 s divided by the peak tip
displacement v0/omega1. Refinement at fixed 2 particles per cell and CFL 0.1 (FLIP, USL).
Full: v0/c = 0.05, 0.1, 0.2; 25, 50, 100, 200 cells; gimp, cpdi, bspline2, bspline3 asserted against
verification/TARGETS.md (error at 50 cells <= 1%, every successive order >= 1.7); linear run and recorded
(grid-crossing error: it inverts particles or does not converge), not asserted.
--fast: v0/c = 0.1, 25, 50, 100 cells: the error at 50 cells, the errors falling with h and the orders
of cpgimp, cpdi and bspline3 against verification/TARGETS.md (physics), measured orders (regression).
"""
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
L, C = 25.0, 10.0
BETA = np.pi / (2 * L)
OMEGA = BETA * C
T1 = 4 * L / C  # 10 s
SHAPES = ("gimp", "cpgimp", "cpdi", "bspline2", "bspline3")

# Full: verification/TARGETS.md. Fast (v0/c = 0.1, 25/50/100 cells), measured: e(50) = 1.20e-3 gimp, 9.16e-4 cpdi,
# 1.55e-3 bspline2, 1.48e-3 bspline3; orders cpgimp 1.99 2.00, cpdi 1.99 1.99, bspline3 2.00 1.98 (physics:
# >= 1.7 of verification/TARGETS.md; regression: >= 1.9 for cpdi and bspline3); gimp 1.61 0.19 and bspline2 1.61
# 0.61 (information: they stall, see README.md). Every smooth shape's error falls with h (physics).
FULL = {"ratios": (0.05, 0.1, 0.2), "cells": (25, 50, 100, 200), "e50": 0.01, "order": 1.7,
        "order_shapes": SHAPES}
FAST = {"ratios": (0.1,), "cells": (25, 50, 100), "e50": 0.01, "order": 1.9,
        "order_shapes": ("cpdi", "bspline3"), "physics_order_shapes": ("cpgimp", "cpdi", "bspline3")}


def exact_u(X, t, v0):
    return (v0 / OMEGA) * np.sin(BETA * X) * np.sin(OMEGA * t)


def run_case(args, tag, shape, ratio, cells):
    """Run; returns (output dir, None) or (output dir, failure message) when materia stops early."""
    v0 = ratio * C
    h = L / cells
    out = os.path.join(args.results, "v3_bar_convergence_runs", f"{tag}_{shape}_{ratio}_{cells}")
    sets = [f"simulation.shape={shape}", f"grid.cell_size={h}",
            f'body.bar.velocity=["{v0}*sin(pi/50*X)"]']
    if shape != "linear":
        return mv.run(args, SCENE, out, sets=sets), None
    cmd = [args.materia, "run", SCENE, "--output", out, "--overwrite", "--quiet", "--threads", str(args.threads)]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        msg = (r.stdout + r.stderr).strip().splitlines()
        return out, msg[0] if msg else f"exit code {r.returncode}"
    return out, None


def l2_error(out, t, v0):
    pts, f = mv.frame_at(out, t)
    x = pts[:, 0]
    u = f["displacement"][:, 0]
    X = x - u
    vol0 = f["volume"] / f["J"] if "volume" in f and "J" in f else np.ones_like(X)
    e = u - exact_u(X, t, v0)
    return float(np.sqrt(np.sum(vol0 * e**2) / np.sum(vol0)) / (v0 / OMEGA)), X, u


def main():
    args = mv.parse_args(__doc__)
    tag = "fast" if args.fast else "full"
    tg = FAST if args.fast else FULL
    rep = mv.Report("v3_bar_convergence", args)
    cells = list(tg["cells"])
    hs = [L / n for n in cells]
    i50 = cells.index(50)
    results = {}
    profiles = {}
    for ratio in tg["ratios"]:
        v0 = ratio * C
        for shape in SHAPES + ("linear",):
            errs, fails = [], []
            for n in cells:
                out, fail = run_case(args, tag, shape, ratio, n)
                if fail:
                    errs.append(None)
                    fails.append(f"{n} cells: {fail}")
                    continue
                e, X, u = l2_error(out, T1, v0)
                errs.append(e)
                if n == 50:
                    profiles[(shape, ratio)] = l2_error(out, T1 / 4, v0)[1:]
            ok_errs = all(e is not None for e in errs)
            orders = mv.order(errs, hs) if ok_errs else []
            results[(shape, ratio)] = (errs, orders)
            key = f"{shape}_v0c{ratio}"
            rep.data[key] = {"cells": cells, "errors": errs, "orders": orders, "failures": fails}
            if shape == "linear":
                rep.info(f"linear v0/c={ratio}: L2 errors at {cells} cells; orders {[round(o, 2) for o in orders]}",
                         errs, why="cell-crossing error of the linear shape (a known defect: errors do not fall, "
                         "particles may invert)" + (f"; failures {fails}" if fails else ""))
                continue
            rep.physics(f"{key}: L2 error / (v0/omega1) at T1, 50 cells", errs[i50], f"<= {tg['e50']}",
                        errs[i50] is not None and errs[i50] <= tg["e50"])
            if not args.fast:
                rep.physics(f"{key}: orders {cells}", [round(o, 3) for o in orders], f"each >= {tg['order']}",
                            ok_errs and min(orders) >= tg["order"])
                continue
            # Fast: the direction (no constant), verification/TARGETS.md's order where this grid meets it, and the
            # measured orders (regression); gimp and bspline2 stall at 2 ppc (README.md): information.
            rep.physics(f"{key}: L2 error falls with each refinement, {cells} cells", errs, "e(25) > e(50) > e(100)",
                        ok_errs and all(b < a for a, b in zip(errs, errs[1:])))
            shown = [round(o, 3) for o in orders]
            if shape in FAST["physics_order_shapes"]:
                rep.physics(f"{key}: orders {cells} (verification/TARGETS.md order)", shown, f"each >= {FULL['order']}",
                            ok_errs and min(orders) >= FULL["order"])
            else:
                rep.info(f"{key}: orders {cells}", shown, f"each >= {FULL['order']}",
                         ok_errs and min(orders) >= FULL["order"],
                         why="known miss at 2 particles per cell (README.md); asserted in full mode")
            if shape in tg["order_shapes"]:
                rep.regression(f"{key}: orders {cells}", shown, f"each >= {tg['order']}",
                               ok_errs and min(orders) >= tg["order"])

    plt = mv.plt()
    nr = len(tg["ratios"])
    fig, ax = plt.subplots(2, nr, figsize=(5.5 * nr, 9), squeeze=False)
    for j, ratio in enumerate(tg["ratios"]):
        a = ax[0][j]
        for shape in SHAPES + ("linear",):
            errs, orders = results[(shape, ratio)]
            pts = [(h, e) for h, e in zip(hs, errs) if e is not None]
            if pts:
                lab = shape + (f" (p = {orders[-1]:.2f})" if orders else " (failed at some h)")
                a.loglog(*zip(*pts), "o-", label=lab)
        href = np.array(hs)
        a.loglog(href, 1e-2 * (href / 0.5) ** 2, "k--", lw=0.8, label="slope 2 (1% at h = 0.5)")
        a.set_xlabel("h (m)")
        a.set_ylabel("L2 displacement error / (v0/omega1) at T1")
        a.set_title(f"v0/c = {ratio}")
        a.legend(fontsize=8)
        b = ax[1][j]
        v0 = ratio * C
        for shape in SHAPES + ("linear",):
            if (shape, ratio) in profiles:
                X, u = profiles[(shape, ratio)]
                b.plot(X, u, ".", ms=3, label=f"{shape} (50 cells)")
        Xs = np.linspace(0, L, 200)
        b.plot(Xs, exact_u(Xs, T1 / 4, v0), "k-", lw=0.8, label="exact")
        b.set_xlabel("X (m)")
        b.set_ylabel(f"u(X, T1/4) (m)")
        b.legend(fontsize=8)
    fig.suptitle("V3 large-amplitude bar, linear_in_f, FLIP USL, 2 particles per cell, CFL 0.1")
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

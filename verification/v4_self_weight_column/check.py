"""V4: elastic column under self-weight (verification/TARGETS.md), 1D, linear_in_f.

Static solution for P = E (F - 1), base fixed, top free, gravity g downward:
  sigma(X) = -rho0 g (L - X),  u(X) = -(rho0 g / E) (L X - X^2 / 2),  u_top = -rho0 g L^2 / (2 E) = -1.000.
Full: 60 cells of h = 1 (grid [0, 60], column [0, 50]), 2 particles per cell, gravity ramped to 800 over
2 s and held to 3 s with grid velocity damping 50 1/s. Fast: 30 cells of h = 2, ramp 1 s, end 1.5 s.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
CASE = "v4_self_weight_column"
L, RHO0, G, E = 50.0, 1.0, 800.0, 1.0e6
UTOP = -RHO0 * G * L**2 / (2 * E)
SCALE = 0.01 * RHO0 * G * L  # 1% of rho0 g L = 400 Pa
SHAPES = ["linear", "gimp", "cpgimp", "bspline2", "bspline3", "cpdi"]
SMOOTH = ["gimp", "cpgimp", "bspline2", "bspline3", "cpdi"]

# Targets. Full: verification/TARGETS.md V4 (stress target for GIMP and the B-splines; CPDI is reported).
# Fast: the coarse, short run's own bounds, measured (u_top -0.99975 .. -1.00008, stress error at most
# 1.68% (GIMP), 1.04% (CPDI), 0.70% (bspline2), 0.49% (bspline3), linear 46%) and set with some margin:
# regression; physics in fast mode: u_top in verification/TARGETS.md's band and below 0, the mean stress < 0.
FULL = {"utop_tol": 0.02, "stress_tol": 1.0, "stress_shapes": ["gimp", "cpgimp", "bspline2", "bspline3"]}
FAST = {"utop_tol": 0.005, "stress_tol": 2.0, "stress_shapes": SMOOTH}
LINEAR_SPIKE = 10.0  # linear shape functions show grid-crossing spikes (measured 46-47%): information only


def main():
    args = mv.parse_args(__doc__)
    fast = args.fast
    sets = ["grid.cell_size=2.0", "simulation.gravity_ramp=1.0", "simulation.end_time=1.5"] if fast else []
    t_end = 1.5 if fast else 3.0
    tgt = FAST if fast else FULL
    rep = mv.Report(CASE, args)
    work = os.path.join(args.results, CASE + ("_fast" if fast else "") + "_runs")
    res = {}
    for shape in SHAPES:
        out = mv.run(args, SCENE, os.path.join(work, shape), sets + [f"simulation.shape={shape}"])
        pts, f = mv.frame_at(out, t_end)
        x = pts[:, 0]
        X = x - f["displacement"][:, 0]
        sig = f["stress"][:, 0]
        exact = -RHO0 * G * (L - X)
        err = (sig - exact) / SCALE  # in % of rho0 g L
        top = int(np.argmax(X))
        res[shape] = {"X": X, "sigma": sig, "err": err, "utop": float(x[top] - X[top]),
                      "max_err": float(np.max(np.abs(err))), "at": float(X[np.argmax(np.abs(err))])}
        rep.data[shape] = {"u_top": res[shape]["utop"], "max_stress_error_percent": res[shape]["max_err"],
                           "at_X": res[shape]["at"]}
    mode = "fast" if fast else "full"
    for shape in SMOOTH:
        u = res[shape]["utop"]
        if fast:  # the verification/TARGETS.md band and the sign of gravity (physics); the measured band (regression)
            rep.physics(f"{shape}: u_top has the sign of gravity (downward) ({mode})", round(u, 5), "< 0", u < 0)
            rep.physics(f"{shape}: u_top, verification/TARGETS.md band ({mode})", round(u, 5), f"{UTOP} +- {FULL['utop_tol']}",
                        abs(u - UTOP) <= FULL["utop_tol"])
            rep.regression(f"{shape}: u_top ({mode})", round(u, 5), f"{UTOP} +- {tgt['utop_tol']}",
                           abs(u - UTOP) <= tgt["utop_tol"])
        else:
            rep.physics(f"{shape}: u_top ({mode})", round(u, 5), f"{UTOP} +- {tgt['utop_tol']}",
                        abs(u - UTOP) <= tgt["utop_tol"])
    for shape in tgt["stress_shapes"]:
        e = res[shape]["max_err"]
        rep.check(f"{shape}: max |sigma_p - sigma(X_p)| / (rho0 g L) in % ({mode})", round(e, 3),
                  f"<= {tgt['stress_tol']}", e <= tgt["stress_tol"], tier="regression" if fast else "physics")
    if fast:  # gravity compresses the whole column: the mean stress is that of the exact solution's sign
        for shape in SMOOTH:
            ms = float(np.mean(res[shape]["sigma"]))
            rep.physics(f"{shape}: mean particle stress sigma_xx is compressive ({mode})", round(ms, 2), "< 0", ms < 0)
    if not fast:
        rep.data["cpdi_note"] = "CPDI is not named by the V4 stress target; reported in data only"
    # The linear shape's grid-crossing spikes are a known defect: recorded, never asserted (a linear shape
    # that got better must not fail the case).
    e = res["linear"]["max_err"]
    rep.info("linear: grid-crossing stress spikes, max error in %", round(e, 2), f"> {LINEAR_SPIKE} (spikes shown)",
             e > LINEAR_SPIKE, why="a known defect of the linear shape, shown, not asserted")

    p = mv.plt()
    fig, ax = p.subplots(1, 2, figsize=(12, 4.5))
    Xs = np.linspace(0, L, 200)
    ax[0].plot(Xs, -RHO0 * G * (L - Xs), "k-", label="exact")
    for shape in SHAPES:
        ax[0].plot(res[shape]["X"], res[shape]["sigma"], ".", ms=4, label=shape)
        ax[1].plot(res[shape]["X"], res[shape]["err"], ".-", ms=3, lw=0.7, label=shape)
    ax[0].set(xlabel="X", ylabel="sigma_xx", title=f"V4 column, t = {t_end} ({mode})")
    ax[1].axhline(1, color="k", lw=0.5), ax[1].axhline(-1, color="k", lw=0.5)
    ax[1].set(xlabel="X", ylabel="(sigma_p - sigma(X_p)) / (rho0 g L)  [%]", ylim=(-5, 5),
              title="stress error (linear clipped: spikes)")
    ax[0].legend(), ax[1].legend()
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=110)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

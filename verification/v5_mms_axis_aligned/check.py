"""V5: manufactured solution with axis-aligned displacement (Kamojjala et al. 2015), 2D plane strain.

u_i = A sin(pi X_i) sin(c pi t + phi_i), phi = (0, pi), c = sqrt(E / rho0) = 100, unit square with slip
walls, neo-Hookean E = 1e4, nu = 0.3, rho0 = 1, body force of scene.toml (derived in README.md),
t_end = 2 / c. Error: volume-weighted L2 norm over particles of the position error at t_end, over A.
FLIP (ratio 1), USL, 2 particles per cell and direction, fixed dt = t_end / ceil(t_end / (0.1 h / c_p))
(CFL 0.1 on the P-wave speed c_p = sqrt((lambda + 2 mu) / rho0)).
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
CASE = "v5_mms_axis_aligned"
E, NU, RHO0 = 1.0e4, 0.3, 1.0
C = math.sqrt(E / RHO0)
CP = math.sqrt(E * (1 - NU) / ((1 + NU) * (1 - 2 * NU)) / RHO0)
T_END = 2.0 / C
PHI = (0.0, math.pi)
AMP_TOKEN = "1.0e-4"  # the amplitude literal of scene.toml

# (A, shapes, cells per side, targets). Full: verification/TARGETS.md V5. Fast: verification/TARGETS.md's order for each
# amplitude (physics) and the coarse runs' own bounds (regression),
# measured (A = 1e-4, N = 8, 16, 32: orders 2.02-2.07, errors at N = 32 of 1.25e-2 (bspline2) and
# 6.1e-3 (GIMP, CPDI); A = 0.05, N = 8, 16: orders 2.03 (GIMP), 2.05 (CPDI), errors at N = 16 of
# 3.60e-2 and 3.74e-2), set with some margin.
FULL = [
    {"A": 1.0e-4, "shapes": ["bspline2", "gimp", "cpdi"], "N": [8, 16, 32, 64], "order": 1.8},
    {"A": 0.05, "shapes": ["gimp", "cpgimp", "cpdi"], "N": [8, 16, 32, 64], "order": 1.5, "err_at": 32, "err": 1.0e-2},
]
FAST = [
    {"A": 1.0e-4, "shapes": ["bspline2", "gimp", "cpdi"], "N": [8, 16, 32], "order": 1.9,
     "err_at": 32, "err": {"bspline2": 1.4e-2, "gimp": 7.0e-3, "cpdi": 7.0e-3}},
    {"A": 0.05, "shapes": ["gimp", "cpdi"], "N": [8, 16], "order": 1.9, "err_at": 16, "err": 4.2e-2},
]


def scene_for(A, work):
    text = open(SCENE).read()
    assert text.count(AMP_TOKEN) == 14, "scene.toml spells the amplitude 1.0e-4 14 times (2 comments, 2 velocities, 10 in b)"
    path = os.path.join(work, f"scene_A{A:g}.toml")
    with open(path, "w") as f:
        f.write(text.replace(AMP_TOKEN, repr(A)))
    return path


def error(args, scene, work, shape, N, A):
    h = 1.0 / N
    steps = math.ceil(T_END / (0.1 * h / CP))
    dt = T_END / steps
    out = mv.run(args, scene, os.path.join(work, f"A{A:g}_{shape}_{N}"),
                 [f"simulation.shape={shape}", f"grid.cell_size={h!r}", f"simulation.time_step={{fixed={dt!r}}}"])
    pts, f = mv.frame_at(out, T_END)
    u = f["displacement"][:, :2]
    X = pts[:, :2] - u
    exact = np.stack([A * np.sin(np.pi * X[:, i]) * np.sin(C * np.pi * T_END + PHI[i]) for i in range(2)], axis=1)
    d = u - exact  # position error x - x_exact = u - u_exact
    V = f["volume"]
    return math.sqrt(np.sum(V * np.sum(d * d, axis=1)) / np.sum(V)) / A


def main():
    args = mv.parse_args(__doc__)
    fast = args.fast
    mode = "fast" if fast else "full"
    rep = mv.Report(CASE, args)
    work = os.path.join(args.results, CASE + ("_fast" if fast else "") + "_runs")
    os.makedirs(work, exist_ok=True)
    series = []
    for study in FAST if fast else FULL:
        A = study["A"]
        scene = scene_for(A, work)
        for shape in study["shapes"]:
            errs = [error(args, scene, work, shape, N, A) for N in study["N"]]
            orders = mv.order(errs, [1.0 / N for N in study["N"]])
            series.append((A, shape, study["N"], errs))
            rep.data[f"A={A:g} {shape}"] = {"N": study["N"], "error": errs, "orders": orders}
            print(f"A = {A:g} {shape}: errors {['%.4e' % e for e in errs]} orders {['%.3f' % o for o in orders]}")
            span = f"N={study['N'][0]}..{study['N'][-1]}"
            if fast:  # verification/TARGETS.md's order for this amplitude (physics), the measured one (regression)
                phys = next(f["order"] for f in FULL if f["A"] == A)
                rep.physics(f"A={A:g} {shape}: min order {span}, verification/TARGETS.md order ({mode})",
                            round(min(orders), 3), f">= {phys}", min(orders) >= phys)
            rep.check(f"A={A:g} {shape}: min order {span} ({mode})", round(min(orders), 3), f">= {study['order']}",
                      min(orders) >= study["order"], tier="regression" if fast else "physics")
            if "err_at" in study:
                lim = study["err"][shape] if isinstance(study["err"], dict) else study["err"]
                e = errs[study["N"].index(study["err_at"])]
                rep.check(f"A={A:g} {shape}: error at N={study['err_at']} ({mode})", float("%.4e" % e),
                          f"<= {lim}", e <= lim, tier="regression" if fast else "physics")

    p = mv.plt()
    fig, ax = p.subplots(figsize=(6.5, 5))
    for A, shape, Ns, errs in series:
        ax.loglog(Ns, errs, "o-" if A < 1e-3 else "s--", label=f"{shape}, A = {A:g}")
    Ns = np.array(series[0][2], float)
    ax.loglog(Ns, series[0][3][0] * (Ns[0] / Ns) ** 2, "k:", label="slope 2")
    ax.set(xlabel="cells per side N", ylabel="L2 position error / A", title=f"V5 MMS axis-aligned ({mode})")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=110)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

"""V5: manufactured solution with axis-aligned displacement (Kamojjala et al. 2015), 2D plane strain and 3D.

u_i = A sin(pi X_i) sin(c pi t + phi_i), c = sqrt(E / rho0) = 100, unit square (scene.toml, phi = (0, pi))
or unit cube (scene_3d.toml, phi = (0, pi, pi)) with slip walls, neo-Hookean E = 1e4, nu = 0.3, rho0 = 1,
body force of the scene (derived in README.md), t_end = 2 / c. Error: volume-weighted L2 norm over
particles of the position error at t_end, over A. FLIP (ratio 1) or MLS (bspline2 + transfer mls), USL,
2 particles per cell and direction, fixed dt = t_end / ceil(t_end / (0.1 h / c_p)) (CFL 0.1 on the
P-wave speed c_p = sqrt((lambda + 2 mu) / rho0)).
2D: A = 1e-4 (bspline2, gimp, cpdi, bspline2/MLS) and A = 0.05 (gimp, cpdi; cpgimp in full mode).
3D (A = 1e-4, bspline2 FLIP and bspline2/MLS, N = 4, 8, 16; full adds N = 32 for FLIP): the order of
verification/TARGETS.md, the three components' errors equal (the solution is symmetric under
permutations and reflections of the axes, so a wrong z-component shows), and regression bounds on the
error at N = 16 and on the ratio of the 3D error to the 2D one.
"""
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
SCENE_3D = os.path.join(HERE, "scene_3d.toml")
CASE = "v5_mms_axis_aligned"
E, NU, RHO0 = 1.0e4, 0.3, 1.0
C = math.sqrt(E / RHO0)
CP = math.sqrt(E * (1 - NU) / ((1 + NU) * (1 - 2 * NU)) / RHO0)
T_END = 2.0 / C
PHI = {2: (0.0, math.pi), 3: (0.0, math.pi, math.pi)}
AMP_TOKEN = "1.0e-4"  # the amplitude literal of the scenes
# 2D: 2 comments, 2 velocities, 10 in b; 3D: 2 comments, 3 velocities, 18 in b (6 per component).
AMP_COUNT = {SCENE: 14, SCENE_3D: 23}

# A variant is a shape, or "shape/transfer" (the default transfer is the scenes' flip).
# (A, variants, cells per side, targets). Full: verification/TARGETS.md V5. Fast: verification/TARGETS.md's
# order for each amplitude (physics) and the coarse runs' own bounds (regression),
# measured (A = 1e-4, N = 8, 16, 32: orders 2.02-2.07 (FLIP), 2.06-2.18 (MLS), errors at N = 32 of
# 1.25e-2 (bspline2), 6.1e-3 (GIMP, CPDI), 4.46e-3 (bspline2/MLS); A = 0.05, N = 8, 16: orders 2.03 (GIMP),
# 2.05 (CPDI), errors at N = 16 of 3.60e-2 and 3.74e-2), set with some margin.
FULL = [
    {"A": 1.0e-4, "shapes": ["bspline2", "gimp", "cpdi", "bspline2/mls"], "N": [8, 16, 32, 64], "order": 1.8},
    {"A": 0.05, "shapes": ["gimp", "cpgimp", "cpdi"], "N": [8, 16, 32, 64], "order": 1.5, "err_at": 32, "err": 1.0e-2},
]
FAST = [
    {"A": 1.0e-4, "shapes": ["bspline2", "gimp", "cpdi", "bspline2/mls"], "N": [8, 16, 32], "order": 1.9,
     "err_at": 32, "err": {"bspline2": 1.4e-2, "gimp": 7.0e-3, "cpdi": 7.0e-3, "bspline2/mls": 5.0e-3}},
    {"A": 0.05, "shapes": ["gimp", "cpdi"], "N": [8, 16], "order": 1.9, "err_at": 16, "err": 4.2e-2},
]
# 3D, A = 1e-4. Physics: verification/TARGETS.md's order (1.8) and the symmetry of the three components
# (max |e_i / e_j - 1| <= SYM_TOL; round-off: measured <= 1e-12). Regression (measured: errors at N = 16
# 6.243e-2 (bspline2), 2.369e-2 (bspline2/MLS); the 3D error is sqrt(3/2) times the 2D one at the same N
# to within 2.3e-8 (bspline2) and 1.6e-7 (MLS), see README.md): error at N = 16 and
# |e_3D / (sqrt(3/2) e_2D) - 1| at N = 8, 16.
SYM_TOL = 1.0e-9
RATIO_TOL = 1.0e-5
FAST_3D = {"A": 1.0e-4, "shapes": ["bspline2", "bspline2/mls"], "N": [4, 8, 16], "order": 1.8,
           "err_at": 16, "err": {"bspline2": 7.0e-2, "bspline2/mls": 2.7e-2}}
FULL_3D = {"A": 1.0e-4, "shapes": ["bspline2", "bspline2/mls"], "N": {"bspline2": [4, 8, 16, 32],
                                                                      "bspline2/mls": [4, 8, 16]},
           "order": 1.8, "err_at": 16, "err": {"bspline2": 7.0e-2, "bspline2/mls": 2.7e-2}}


def scene_for(A, work, src=SCENE):
    text = open(src).read()
    n = AMP_COUNT[src]
    assert text.count(AMP_TOKEN) == n, f"{os.path.basename(src)} spells the amplitude 1.0e-4 {n} times"
    path = os.path.join(work, f"{os.path.splitext(os.path.basename(src))[0]}_A{A:g}.toml")
    with open(path, "w") as f:
        f.write(text.replace(AMP_TOKEN, repr(A)))
    return path


def error(args, scene, work, variant, N, A, dim=2):
    """(total error, [error of each component]) at t_end, each over A."""
    shape, _, transfer = variant.partition("/")
    h = 1.0 / N
    steps = math.ceil(T_END / (0.1 * h / CP))
    dt = T_END / steps
    sets = [f"simulation.shape={shape}", f"grid.cell_size={h!r}", f"simulation.time_step={{fixed={dt!r}}}"]
    if transfer:
        sets.append(f"simulation.transfer={transfer}")
    tag = ("" if dim == 2 else "3d_") + f"A{A:g}_{variant.replace('/', '_')}_{N}"
    out = mv.run(args, scene, os.path.join(work, tag), sets)
    pts, f = mv.frame_at(out, T_END)
    u = f["displacement"][:, :dim]
    X = pts[:, :dim] - u
    exact = np.stack([A * np.sin(np.pi * X[:, i]) * np.sin(C * np.pi * T_END + PHI[dim][i]) for i in range(dim)],
                     axis=1)
    d = u - exact  # position error x - x_exact = u - u_exact
    V = f["volume"]
    total = math.sqrt(np.sum(V * np.sum(d * d, axis=1)) / np.sum(V)) / A
    return total, [math.sqrt(np.sum(V * d[:, i] ** 2) / np.sum(V)) / A for i in range(dim)]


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
            errs = [error(args, scene, work, shape, N, A)[0] for N in study["N"]]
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

    # 3D: the same manufactured solution in the unit cube (scene_3d.toml).
    study = FAST_3D if fast else FULL_3D
    A = study["A"]
    scene = scene_for(A, work, SCENE_3D)
    for shape in study["shapes"]:
        Ns = study["N"][shape] if isinstance(study["N"], dict) else study["N"]
        runs = [error(args, scene, work, shape, N, A, dim=3) for N in Ns]
        errs = [r[0] for r in runs]
        comps = [r[1] for r in runs]
        orders = mv.order(errs, [1.0 / N for N in Ns])
        asym = [max(c) / min(c) - 1 for c in comps]
        series.append((A, "3D " + shape, Ns, errs))
        d = {"N": Ns, "error": errs, "orders": orders, "component_errors": comps, "component_asymmetry": asym}
        print(f"3D A = {A:g} {shape}: errors {['%.4e' % e for e in errs]} orders {['%.3f' % o for o in orders]} "
              f"component asymmetry {['%.1e' % a for a in asym]}")
        span = f"N={Ns[0]}..{Ns[-1]}"
        rep.physics(f"3D A={A:g} {shape}: min order {span}, verification/TARGETS.md order ({mode})",
                    round(min(orders), 3), f">= {study['order']}", min(orders) >= study["order"])
        rep.physics(f"3D A={A:g} {shape}: max over N of max_i,j |e_i / e_j - 1|, the x, y, z components' errors "
                    f"(equal by the symmetry of the solution) ({mode})", float("%.3e" % max(asym)),
                    f"<= {SYM_TOL:g}", max(asym) <= SYM_TOL)
        lim = study["err"][shape]
        e = errs[Ns.index(study["err_at"])]
        rep.regression(f"3D A={A:g} {shape}: error at N={study['err_at']} ({mode})", float("%.4e" % e),
                       f"<= {lim}", e <= lim)
        two_d = rep.data.get(f"A={A:g} {shape}")
        if two_d:  # the 2D twin at the same N: each 3D component carries the 2D one's error
            common = [N for N in Ns if N in two_d["N"]]
            dev = [errs[Ns.index(N)] / (math.sqrt(1.5) * two_d["error"][two_d["N"].index(N)]) - 1 for N in common]
            d["ratio_to_2d_minus_1"] = dict(zip(common, dev))
            rep.regression(f"3D A={A:g} {shape}: max |e_3D / (sqrt(3/2) e_2D) - 1| at N={common} ({mode})",
                           float("%.3e" % max(abs(x) for x in dev)), f"<= {RATIO_TOL:g}",
                           max(abs(x) for x in dev) <= RATIO_TOL)
        rep.data[f"3D A={A:g} {shape}"] = d

    p = mv.plt()
    fig, ax = p.subplots(figsize=(6.5, 5))
    for A, shape, Ns, errs in series:
        style = "^-." if shape.startswith("3D") else "o-" if A < 1e-3 else "s--"
        ax.loglog(Ns, errs, style, label=f"{shape}, A = {A:g}")
    Ns = np.array(series[0][2], float)
    ax.loglog(Ns, series[0][3][0] * (Ns[0] / Ns) ** 2, "k:", label="slope 2")
    ax.set(xlabel="cells per side N", ylabel="L2 position error / A", title=f"V5 MMS axis-aligned ({mode})")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=110)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

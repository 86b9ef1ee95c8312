#!/usr/bin/env python3
"""C4 block sliding down a rigid incline with Coulomb friction (multi-velocity-field contact).

An elastic block (0.1 m x 0.05 m, E = 1e7, rho = 1000) on a rigid floor, gravity tilted by
theta = 30 deg, from rest. Slip (mu < tan theta = 0.5774): a = g (sin theta - mu cos theta),
displacement a t^2 / 2; stick (mu >= tan theta): the block must not move.
Targets: mu = 0.3 and mu = 0 (a = g sin theta): v(t) / (a t) within 2 % for t >= 0.05 s and the
displacement at t = 0.3 s within 2 %; stick (mu = 0.7): |mean displacement along the incline| <
1e-3 m at t = 0.3 s and |mean velocity| < 1e-3 m/s; mu = 0.6, 4 % above tan theta, is a second
stick case with the same targets.
The stick runs apply gravity over a ramp of RAMP s (simulation.gravity_ramp): applied suddenly, the
unstressed elastic block's compression mode makes its normal force swing between 0 and twice its
weight, so even the continuum block slips while the force is low, and the rigid-block reference
(static friction holds) does not apply. The sudden-load stick run is kept as information.
Fast: h = 0.01 m. Full: h = 0.01 m and 0.005 m, the same targets at both. Both to t = 0.3 s.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
G, THETA = 9.81, np.pi / 6
T0, T_END = 0.05, 0.3
V_TOL, X_TOL = 0.02, 0.02                   # slip: v/(a t), displacement (relative)
STICK_X, STICK_V = 1e-3, 1e-3               # stick: m, m/s
# Gravity ramp of the stick runs (s): about 12 periods 4 H / c_p = 1.7 ms of the block's compression
# mode (H = 0.05 m, plane-strain c_p = 116 m/s), so the load is quasi-static.
RAMP = 0.02
# (name, mu, gravity ramp in s)
RUNS = [("slip_mu0.3", 0.3, 0.0), ("frictionless", 0.0, 0.0), ("stick_mu0.7", 0.7, RAMP), ("mu0.6", 0.6, RAMP),
        ("stick_mu0.7_sudden", 0.7, 0.0)]


def accel(mu):
    """Exact acceleration along the incline (0 when friction holds the block)."""
    return max(0.0, G * (np.sin(THETA) - mu * np.cos(THETA)))


def analyse(out, mu):
    a = accel(mu)
    pts0, f0 = mv.frame_at(out, 0.0)
    b0 = f0["body"].astype(int) == 0
    m_block = f0["mass"][b0].sum()
    x0 = (f0["mass"][b0] * pts0[b0, 0]).sum() / m_block
    pts, f = mv.frame_at(out, T_END)
    b = f["body"].astype(int) == 0
    m = f["mass"][b]
    x_end = (m * pts[b, 0]).sum() / m.sum()
    v_end = (m[:, None] * f["velocity"][b, :2]).sum(0) / m.sum()
    e = mv.energy(out)
    t = e["time"]
    v = e["momentum_x"] / m_block         # the rigid floor has zero velocity: all momentum is the block's
    k = t >= T0 - 1e-9
    r = {"mu": mu, "a_exact": a, "block_mass": m_block, "displacement": x_end - x0,
         "displacement_exact": 0.5 * a * T_END**2, "velocity_end": v_end.tolist(),
         "v_abs_max_after_t0": float(np.abs(v[k]).max()), "series": {"t": t, "v": v}}
    if a > 0:
        ratio = v[k] / (a * t[k])
        r["v_ratio_dev_max"] = float(np.abs(ratio - 1).max())
        r["v_ratio_min"], r["v_ratio_max"] = float(ratio.min()), float(ratio.max())
        r["displacement_rel_err"] = (x_end - x0) / r["displacement_exact"] - 1
        r["a_fit"] = float(np.polyfit(t[k], v[k], 1)[0])
    return r


def main():
    args = mv.parse_args(__doc__)
    rep = mv.Report("c4_incline_block", args)
    hs = [0.01] if args.fast else [0.01, 0.005]
    suffix = "_fast" if args.fast else ""
    res = {}                                  # (h, name): result
    for h in hs:
        for name, mu, ramp in RUNS:
            out = os.path.join(args.results, f"c4_incline_block{suffix}_h{h}_{name}")
            mv.run(args, SCENE, out,
                   sets=[f"grid.cell_size={h}", f"contact.friction={mu}", f"simulation.gravity_ramp={ramp}"])
            res[(h, name)] = analyse(out, mu)
    rep.data = {"cell_sizes": hs, "tan_theta": np.tan(THETA),
                **{f"h{h}_{k}": {kk: vv for kk, vv in r.items() if kk != "series"} for (h, k), r in res.items()}}
    rep.data["series"] = {f"h{h}_{k}": {kk: vv.tolist() for kk, vv in r["series"].items()} for (h, k), r in res.items()}

    for h in hs:
        for name in ("slip_mu0.3", "frictionless"):
            r = res[(h, name)]
            rep.physics(f"h = {h}: {name} (mu = {r['mu']}): max |v/(a t) - 1|, t = 0.05..0.3 s, a = {r['a_exact']:.4f} m/s^2",
                        r["v_ratio_dev_max"], f"<= {V_TOL}", r["v_ratio_dev_max"] <= V_TOL)
            rep.physics(f"h = {h}: {name} (mu = {r['mu']}): displacement at t = 0.3 s (m), exact {r['displacement_exact']:.6f}",
                        r["displacement"], f"within {X_TOL:.0%} (error {r['displacement_rel_err']:+.2e})",
                        abs(r["displacement_rel_err"]) <= X_TOL)
        for name in ("stick_mu0.7", "mu0.6"):
            s = res[(h, name)]
            what = f"h = {h}: stick (mu = {s['mu']}, gravity ramp {RAMP} s)"
            rep.physics(f"{what}: |mean displacement along the incline| at t = 0.3 s (m)", abs(s["displacement"]),
                        f"< {STICK_X}", abs(s["displacement"]) < STICK_X)
            rep.physics(f"{what}: |mean velocity| at t = 0.3 s (m/s)", float(np.linalg.norm(s["velocity_end"])),
                        f"< {STICK_V}", np.linalg.norm(s["velocity_end"]) < STICK_V)
    if args.fast:  # the direction of friction, no constant: with mu = 0.3 it slides slower than without
        for h in hs:
            a, b = res[(h, "slip_mu0.3")], res[(h, "frictionless")]
            va, vb = float(np.linalg.norm(a["velocity_end"])), float(np.linalg.norm(b["velocity_end"]))
            rep.physics(f"h = {h}: friction slows the block: displacement at 0.3 s (m), mu = 0.3 (left) below mu = 0 "
                        "(right)", [a["displacement"], b["displacement"]], "0 < left < right",
                        0 < a["displacement"] < b["displacement"])
            rep.physics(f"h = {h}: friction slows the block: speed at 0.3 s (m/s), mu = 0.3 (left) below mu = 0 (right)",
                        [va, vb], "0 < left < right", 0 < va < vb)
    for (h, name), r in res.items():
        extra = (f", v/(a t) {r['v_ratio_min']:.4f}..{r['v_ratio_max']:.4f}, fitted a {r['a_fit']:.4f} "
                 f"(exact {r['a_exact']:.4f})" if "a_fit" in r else "")
        print(f"INFO c4_incline_block: h = {h}: {name}: displacement {r['displacement']:.6g} m (exact "
              f"{r['displacement_exact']:.6g}), speed at 0.3 s {np.linalg.norm(r['velocity_end']):.3g} m/s, max |v| after "
              f"0.05 s {r['v_abs_max_after_t0']:.3g} m/s{extra}")
    for h in hs:
        c = res[(h, "stick_mu0.7_sudden")]
        rep.info(f"h = {h}: mu = 0.7, gravity applied at once: |mean displacement| at t = 0.3 s (m)",
                 abs(c["displacement"]), f"< {STICK_X}", abs(c["displacement"]) < STICK_X,
                 why="the rigid-block reference does not apply (the block's normal force oscillates down to 0); "
                 f"speed at 0.3 s {np.linalg.norm(c['velocity_end']):.3g} m/s")

    plt = mv.plt()
    fig, ax = plt.subplots(1, 3, figsize=(17, 4.5))
    tt = np.linspace(0, T_END, 50)
    styles = {0.01: "o", 0.005: "x"}
    for i, (name, mu, _) in enumerate(RUNS):
        a = accel(mu)
        if a > 0:
            ax[0].plot(tt, a * tt, "-", lw=0.8, color=f"C{i}", label=f"a t = {a:.4f} t")
        for h in hs:
            s_ = res[(h, name)]["series"]
            ax[0].plot(s_["t"], s_["v"], styles[h], ms=2.5, color=f"C{i}", label=f"{name}, h = {h}")
            if a == 0:
                ax[2].plot(s_["t"], 1e3 * s_["v"], styles[h] + "-", ms=2.5, lw=0.6, color=f"C{i}", label=f"{name}, h = {h}")
            if a > 0:
                k = s_["t"] >= T0 - 1e-9
                ax[1].plot(s_["t"][k], s_["v"][k] / (a * s_["t"][k]), styles[h] + "-", ms=2.5, lw=0.6, color=f"C{i}",
                           label=f"{name}, h = {h}")
    ax[0].axhline(0, color="k", lw=0.5)
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("mean velocity along the incline (m/s)")
    ax[0].legend(fontsize=7)
    ax[0].set_title(f"C4 block on a 30 deg incline (stick: mu = 0.7 and 0.6, gravity ramp {RAMP} s; sudden: information)")
    ax[1].axhspan(1 - V_TOL, 1 + V_TOL, color="gray", alpha=0.2, label="target +- 2 %")
    ax[1].set_xlabel("t (s)")
    ax[1].set_ylabel("v / (a t)")
    ax[1].legend(fontsize=8)
    ax[2].axhspan(-1e3 * STICK_V, 1e3 * STICK_V, color="gray", alpha=0.2, label="stick target +- 1 mm/s")
    ax[2].set_xlabel("t (s)")
    ax[2].set_ylabel("mean velocity (mm/s), mu >= tan 30 = 0.577")
    ax[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

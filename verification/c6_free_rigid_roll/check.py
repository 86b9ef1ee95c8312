#!/usr/bin/env python3
"""C6 free rigid cylinder, sliding to rolling: the spin a free rigid body gets from contact friction.

A rigid solid cylinder (R = 0.06 m, I = m R^2 / 2) is set down on a stiff elastic slab moving at
v0 = 1 m/s without spin, with Coulomb friction mu. While it slips, the friction impulse J (per unit
mass, along -x at the contact line, a distance R below the centre) gives
    v = v0 - J,   omega R = 2 J    (rigid-body mechanics: m dv = -dJ m, I d omega = R m dJ),
so v + omega R / 2 = v0 throughout the slip (the angular momentum about the contact line), and it
rolls (v = omega R) once J = v0 / 3:
    v_roll = 2/3 v0,   omega R / v = 1 after that,
whatever the normal force does (the wheel settles under a gravity ramp and still bounces a little).
Coulomb: while it slips, tangential / normal impulse = mu. Without friction it must not spin at all.
Reference: the classical sliding-to-rolling transition of a bowling ball or billiard ball (e.g. any
rigid-body dynamics text; here derived above).

Full: h = 0.005 m (ring spacing 2.5 mm), the targets below; fast: h = 0.01 m (the scene), what that
grid meets with a margin as regression bounds, and the direction of friction as physics (README.md).
Measured from rigid_bodies.csv and contact.csv (rows every 2 ms); the rolling window is 0.06 s from
the first row where the slip speed v - omega R falls below 1 % of v0.
"""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "lib"))
import materia_verify as mv  # noqa: E402

sys.path.insert(0, os.path.join(HERE, "..", "..", "examples", "06_rolling_cylinder"))
import make_cylinder  # noqa: E402

CASE = "c6_free_rigid_roll"
SCENE = os.path.join(HERE, "scene.toml")
R, V0, SLAB_TOP, X0 = 0.06, 1.0, 0.1, 0.15
WINDOW = 0.06  # s of rolling compared with 2/3 v0


def scene_for(results, h):
    """The scene at cell size h, with a ring-seeded wheel of spacing h / 2 set h / 20 above the slab."""
    if h == 0.01:
        return SCENE, []
    csv_name = f"{CASE}_wheel_h{h}.csv"
    make_cylinder.ring_disk(os.path.join(results, csv_name), (X0, SLAB_TOP + R + h / 20), R, h / 2)
    with open(SCENE) as f:
        text = f.read()
    text = text.replace('geometry = { file = "wheel.csv" }', f'geometry = {{ file = "{csv_name}" }}')
    path = os.path.join(results, f"{CASE}_scene_h{h}.toml")
    with open(path, "w") as f:
        f.write(text)
    return path, [f"grid.cell_size={h}"]


def analyse(out, mu):
    rb = mv.csv_rows(out, "rigid_bodies.csv")
    t = np.array([float(r["time"]) for r in rb])
    v = np.array([float(r["velocity_x"]) for r in rb])
    w_r = -np.array([float(r["omega_z"]) for r in rb]) * R  # rolling to +x spins clockwise (omega_z < 0)
    res = {"t": t, "v": v, "wR": w_r, "omega_abs_max": float(np.abs(w_r).max() / R)}
    ct = mv.csv_rows(out, "contact.csv")
    tc = np.array([float(r["time"]) for r in ct])
    fn = np.array([np.hypot(float(r["normal_x"]), float(r["normal_y"])) for r in ct])
    ft = np.array([np.hypot(float(r["tangential_x"]), float(r["tangential_y"])) for r in ct])
    if mu == 0:
        res["v_dev_max"] = float(np.abs(v / V0 - 1).max())
        res["tangential_over_normal"] = float(ft.sum() / fn.sum()) if fn.sum() > 0 else None
        return res
    slip = v - w_r
    rolling = np.nonzero(slip < 0.01 * V0)[0]
    if len(rolling) == 0:
        res["t_roll"] = None
        return res
    k0 = rolling[0]
    res["t_roll"] = float(t[k0])
    win = (t >= t[k0]) & (t <= t[k0] + WINDOW)
    res["v_roll_over_exact"] = float(v[win].mean() / (2 / 3 * V0))
    res["wR_over_v"] = float((w_r[win] / v[win]).mean())
    res["wR_over_v_dev_max"] = float(np.abs(w_r[win] / v[win] - 1).max())
    # Slip phase: from the first contact force to 10 ms before rolling.
    touching = tc[fn > 0]
    t_touch = float(touching[0]) if len(touching) else 0.0
    s = (t > t_touch) & (t <= t[k0] - 0.01)
    res["invariant_dev_max"] = float(np.abs((v[s] + w_r[s] / 2) / V0 - 1).max()) if s.any() else None
    sc = (tc > t_touch) & (tc <= t[k0] - 0.01)
    res["tangential_over_normal"] = float(ft[sc].sum() / fn[sc].sum()) if fn[sc].sum() > 0 else None
    res["window_complete"] = bool(t[k0] + WINDOW <= t[-1] + 1e-9)
    res["t_touch"] = t_touch
    return res


def main():
    args = mv.parse_args(__doc__)
    fast = args.fast
    h = 0.01 if fast else 0.005
    suffix = "_fast" if fast else ""
    rep = mv.Report(CASE, args)
    scene, base = scene_for(args.results, h)
    res = {}
    for mu in (0.3, 0.0):
        out = os.path.join(args.results, f"{CASE}{suffix}_mu{mu}")
        mv.run(args, scene, out, sets=base + [f"contact.friction={mu}"])
        res[mu] = analyse(out, mu)

    # Targets: 3 % on the rolling speed and omega R / v (as C1's velocity target), Coulomb to 2 %, the
    # slip invariant to 3 %. Fast (h = 0.01): what that grid meets with a margin, as regression bounds (tier
    # "regression"); the Coulomb ratio, no spin without friction and the direction of friction stay physics.
    tol = 0.05 if fast else 0.03
    grid = "regression" if fast else "physics"  # the tier of the bounds that fast mode takes from its grid
    r = res[0.3]
    rep.physics("mu = 0.3 reaches rolling (slip speed v - omega R < 1 % of v0) within 0.3 s", r["t_roll"],
                "a time", r["t_roll"] is not None)
    if r["t_roll"] is not None:
        rep.physics(f"mu = 0.3: the {WINDOW} s rolling window ends before the run does", r["window_complete"], True,
                    r["window_complete"])
        rep.check(f"mu = 0.3: rolling speed / (2/3 v0), mean over {WINDOW} s from the onset", r["v_roll_over_exact"],
                  f"1 +- {tol}", abs(r["v_roll_over_exact"] - 1) <= tol, tier=grid)
        rep.check(f"mu = 0.3: omega R / v, mean over the same {WINDOW} s", r["wR_over_v"], f"1 +- {tol}",
                  abs(r["wR_over_v"] - 1) <= tol, tier=grid)
        # Row by row, the small hops make friction act in bursts: full mode asserts the 3 % at every row;
        # fast mode (6.8 % measured at h = 0.01) a regression bound of 10 %.
        m_tol = 0.10 if fast else 0.03
        rep.check(f"mu = 0.3: max |omega R / v - 1| at the rows of the same {WINDOW} s", r["wR_over_v_dev_max"],
                  f"<= {m_tol}", r["wR_over_v_dev_max"] <= m_tol, tier=grid)
        rep.check("mu = 0.3: max |(v + omega R / 2) / v0 - 1| while it slips (angular momentum about the contact)",
                  r["invariant_dev_max"], f"<= {tol}", r["invariant_dev_max"] is not None and r["invariant_dev_max"] <= tol,
                  tier=grid)
        # The contact law caps the ratio at mu, so this catches sticking while it should slip.
        rep.physics("mu = 0.3: tangential / normal contact impulse while it slips", r["tangential_over_normal"],
                    "0.3 +- 2 %",
                    r["tangential_over_normal"] is not None and abs(r["tangential_over_normal"] / 0.3 - 1) <= 0.02)
    f0 = res[0.0]
    rep.physics("mu = 0: tangential / normal contact impulse", f0["tangential_over_normal"], "<= 1e-12",
                f0["tangential_over_normal"] is not None and f0["tangential_over_normal"] <= 1e-12)
    # Without friction it must not spin: omega R stays below 1 % of v0 (rolling, it reaches 67 %); the
    # discrete normals of the disk's nodes are not exactly radial, so the normal force has a small arm.
    rep.physics("mu = 0: max |omega| R / v0 (no spin without friction)", f0["omega_abs_max"] * R / V0, "<= 0.01",
                f0["omega_abs_max"] * R / V0 <= 0.01)
    # And it keeps its speed. The wheel hops on the slab (it is airborne between impacts at the grid
    # scale), and each landing has a horizontal part: full mode asserts 3 %; fast mode (h = 0.01, 8.5 %
    # measured) a regression bound of 10 %, not a physics target.
    v_tol = 0.10 if fast else 0.03
    rep.check("mu = 0: max |v / v0 - 1| over 0.3 s", f0["v_dev_max"], f"<= {v_tol}", f0["v_dev_max"] <= v_tol,
              tier=grid)
    if fast:  # the direction of friction, no constant: it slows the wheel and spins it up
        rep.physics("friction slows the wheel: v at 0.3 s (m/s), mu = 0.3 (left) below mu = 0 (right)",
                    [float(r["v"][-1]), float(f0["v"][-1])], "0 < left < right", 0 < r["v"][-1] < f0["v"][-1])
        rep.physics("friction spins the wheel: omega R at 0.3 s with mu = 0.3 (left) above max |omega| R with mu = 0 "
                    "(right) (m/s)", [float(r["wR"][-1]), f0["omega_abs_max"] * R], "left > right",
                    r["wR"][-1] > f0["omega_abs_max"] * R)
    if r["t_roll"] is not None:
        t_exact = 0.01 + V0 / (3 * 0.3 * 9.81)  # with the normal force m g (t - ramp / 2): INFO only
        print(f"INFO {CASE}: h = {h}: first contact {r['t_touch']:.3f} s, rolling from {r['t_roll']:.3f} s "
              f"(with a constant normal force m g: {t_exact:.3f} s), v/v_exact {r['v_roll_over_exact']:.4f}, "
              f"omega R / v {r['wR_over_v']:.4f}, at 0.3 s v = {r['v'][-1]:.4f} m/s, omega R = {r['wR'][-1]:.4f} m/s")

    rep.data = {"cell_size": h, "v0": V0, "R": R,
                "runs": {str(k): {kk: (vv.tolist() if isinstance(vv, np.ndarray) else vv) for kk, vv in v.items()}
                         for k, v in res.items()}}
    p = mv.plt()
    fig, ax = p.subplots(figsize=(7, 4))
    ax.plot(r["t"], r["v"], label="v (mu = 0.3)")
    ax.plot(r["t"], r["wR"], label="omega R (mu = 0.3)")
    ax.plot(r["t"], r["v"] + r["wR"] / 2, ":", label="v + omega R / 2")
    ax.axhline(2 / 3 * V0, color="k", lw=0.8, ls="--", label="2/3 v0")
    ax.plot(f0["t"], f0["v"], label="v (mu = 0)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("m/s")
    ax.set_title(f"C6 free rigid cylinder, sliding to rolling, h = {h} m")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

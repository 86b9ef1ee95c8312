#!/usr/bin/env python3
"""C1 cylinder rolling on an incline (Bardenhagen et al. 2001), multi-velocity-field contact.

Solid cylinder R = 0.1 m (I = m R^2 / 2), E = 1e7, rho = 1000, on a rigid floor, gravity tilted by
theta = 45 deg, Coulomb mu, from rest. No slip when mu >= tan(theta)/3: a = (2/3) g sin(theta).
Slip otherwise: a = g (sin(theta) - mu cos(theta)), angular acceleration 2 mu g cos(theta) / R, so
omega R / v_c = 2 mu cos / (sin - mu cos) = 2 mu / (1 - mu) at 45 deg.
Targets (verification/TARGETS.md), from t = 0.1 s on: v_c(t) / (a t) = 1.00 +- 0.03 for mu = 0.1 (slip) and
mu = 0.5 (no slip); in the slip case omega R / v_c within 5 % of 2 mu / (1 - mu) = 0.2222. A single
velocity field cannot slip: show it (deformable floor, one field; omega R / v_c must differ from
0.2222 by more than 50 %).
The cylinder is seeded on concentric rings (make_cylinder.ring_disk of example 06: a particle file
written next to the results), so that its surface is round; scene.toml's lattice-seeded cylinder
ends in flat facets and slides without spinning enough (run as information in full mode).
Full: h = 0.005 m, asserts the verification/TARGETS.md targets. Fast: h = 0.01 m, asserts the velocity targets
and the direction of friction (more friction: less acceleration, more spin) as physics, and what this
grid meets with a margin as regression bounds (README.md). Both to t = 0.4 s, contact.detection = "distance";
detection = "nodes" (mu = 0.5) is run and recorded as information.
"""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

# The ring-seeded disk of example 06 (make_cylinder.ring_disk). A lattice-seeded disk ends in flat
# facets (the bottom row of particles is about 2 sqrt(2 R s) wide: 6 cm at s = 5 mm), on which the
# normal pressure can shift by mu R to balance the friction torque, so it slides like a block and
# spins too little.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples",
                                "06_rolling_cylinder"))
import make_cylinder  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
G, THETA, R = 9.81, np.pi / 4, 0.1
T0, T_END, EVERY = 0.1, 0.4, 0.02           # compare from t = 0.1 s, at every frame
MU_SLIP, MU_ROLL = 0.1, 0.5                 # tan(45)/3 = 0.333 separates them


def exact(mu):
    """(slips?, a, omega R / v_c) of the rigid cylinder."""
    if mu < np.tan(THETA) / 3:
        a = G * (np.sin(THETA) - mu * np.cos(THETA))
        return True, a, 2 * mu * G * np.cos(THETA) / a
    return False, 2.0 / 3.0 * G * np.sin(THETA), 1.0


def series(out):
    """Per frame: t, v_c (m/s, along the incline = +x), omega (rad/s) of the cylinder (body 0)."""
    rows = []
    for t, _ in mv.frames(out):
        pts, f = mv.frame_at(out, t)
        b = f["body"].astype(int) == 0
        x, v, m = pts[b, :2], f["velocity"][b, :2], f["mass"][b]
        xc = (m[:, None] * x).sum(0) / m.sum()
        vc = (m[:, None] * v).sum(0) / m.sum()
        r, dv = x - xc, v - vc
        w = (m * (r[:, 0] * dv[:, 1] - r[:, 1] * dv[:, 0])).sum() / (m * (r**2).sum(1)).sum()
        rows.append((t, vc[0], w))
    s = np.array(rows)
    return {"t": s[:, 0], "vc": s[:, 1], "omega": s[:, 2]}


def contact_ratio(out, t0):
    """Mean |tangential| / |normal| contact force on the cylinder from the floor for t > t0."""
    with open(os.path.join(out, "contact.csv")) as f:
        rows = [r for r in csv.DictReader(l for l in f if not l.startswith("#"))
                if r["body"] == "cylinder" and r["other"] == "floor" and float(r["time"]) > t0 + 1e-9]
    fn = np.array([np.hypot(float(r["normal_x"]), float(r["normal_y"])) for r in rows])
    ft = np.array([np.hypot(float(r["tangential_x"]), float(r["tangential_y"])) for r in rows])
    return ft.mean() / fn.mean(), fn.mean()


def analyse(out, mu):
    slip, a, wr = exact(mu)
    s = series(out)
    k = s["t"] >= T0 - 1e-9
    t, vc, w = s["t"][k], s["vc"][k], s["omega"][k]
    ratio_v = vc / (a * t)
    ratio_w = -w * R / vc                      # rolling in +x turns clockwise: omega < 0
    alpha = np.polyfit(t, w, 1)[0]             # angular acceleration fitted from t = 0.1 s on
    fit = float((vc * -w * R).sum() / (vc * vc).sum())  # least-squares omega R / v_c (robust where v_c ~ 0)
    return {"mu": mu, "slips": slip, "a_exact": a, "wR_over_vc_exact": wr,
            "v_ratio_dev_max": float(np.abs(ratio_v - 1).max()),
            "v_ratio_min": float(ratio_v.min()), "v_ratio_max": float(ratio_v.max()),
            "wR_over_vc_min": float(ratio_w.min()), "wR_over_vc_max": float(ratio_w.max()),
            "wR_over_vc_end": float(ratio_w[-1]), "wR_over_vc_fit": fit,
            "a_fit": float(np.polyfit(t, vc, 1)[0]),
            "wR_dev_max": float(np.abs(ratio_w / wr - 1).max()),
            "alpha_fit": float(-alpha), "alpha_exact": 2 * mu * G * np.cos(THETA) / R if slip else a / R,
            "series": s}


def ring_scene(results, h):
    """scene.toml with the cylinder read from a ring-seeded particle file (2 x 2 per cell spacing)."""
    os.makedirs(results, exist_ok=True)
    csv_name = f"c1_cylinder_rings_h{h}.csv"
    make_cylinder.ring_disk(os.path.join(results, csv_name), (0.15, 0.15), R, h / 2)
    with open(SCENE) as f:
        text = f.read()
    lattice = "geometry = { sphere = { center = [0.15, 0.15], radius = 0.1 } }"
    assert lattice in text
    path = os.path.join(results, f"c1_scene_rings_h{h}.toml")
    with open(path, "w") as f:
        f.write(text.replace(lattice, f'geometry = {{ file = "{csv_name}" }}  # ring-seeded (check.py)'))
    return path


def main():
    args = mv.parse_args(__doc__)
    rep = mv.Report("c1_rolling_cylinder", args)
    h = 0.01 if args.fast else 0.005
    suffix = "_fast" if args.fast else ""
    base = [f"grid.cell_size={h}"]
    rings = ring_scene(args.results, h)
    runs = {  # name: (mu, scene, overrides)
        "slip_mu0.1": (MU_SLIP, rings, [f"contact.friction={MU_SLIP}"]),
        "roll_mu0.5": (MU_ROLL, rings, [f"contact.friction={MU_ROLL}"]),
        "single_field": (MU_SLIP, rings, ["contact.fields=single", "body.floor.rigid=false",
                                          "grid.boundary.y_min=fixed"]),
    }
    if not args.fast:  # information: the lattice-seeded cylinder, the shared-node gate, Nairn's 0.8-cell cutoff
        runs["lattice_slip_mu0.1"] = (MU_SLIP, SCENE, [f"contact.friction={MU_SLIP}"])
        runs["lattice_roll_mu0.5"] = (MU_ROLL, SCENE, [f"contact.friction={MU_ROLL}"])
        runs["nodes_mu0.5"] = (MU_ROLL, rings, [f"contact.friction={MU_ROLL}", "contact.detection=nodes"])
        runs["slip_mu0.1_offset0.8"] = (MU_SLIP, rings, [f"contact.friction={MU_SLIP}", "contact.surface_offset=0.8"])
        runs["roll_mu0.5_offset0.8"] = (MU_ROLL, rings, [f"contact.friction={MU_ROLL}", "contact.surface_offset=0.8"])
    res = {}
    for name, (mu, scene, sets) in runs.items():
        out = os.path.join(args.results, f"c1_rolling_cylinder{suffix}_{name}")
        mv.run(args, scene, out, sets=base + sets)
        res[name] = analyse(out, mu)
        if name != "single_field":
            res[name]["friction_over_normal"], res[name]["normal_force"] = contact_ratio(out, T0)
    rep.data = {"cell_size": h, "t0": T0, "t_end": T_END, "normal_force_exact": 1000 * np.pi * R**2 * G * np.cos(THETA),
                **{k: {kk: (vv.tolist() if isinstance(vv, np.ndarray) else vv) for kk, vv in r.items() if kk != "series"}
                   for k, r in res.items()}}
    rep.data["series"] = {k: {kk: vv.tolist() for kk, vv in r["series"].items()} for k, r in res.items()}

    sl, ro, si = res["slip_mu0.1"], res["roll_mu0.5"], res["single_field"]
    wr = sl["wR_over_vc_exact"]
    # Fast (h = 0.01, ring-seeded cylinder) measured: max |v_c/(a t) - 1| 0.12 % (slip), 1.07 % (no
    # slip); omega R / v_c 0.2075-0.2324 (slip: 6.6 % from exact), fitted 0.994 (no slip). Fast asserts the
    # verification/TARGETS.md velocity target (physics) and, as regression bounds, the tighter slip velocity bound
    # and the looser omega R / v_c band this grid meets; plus the direction of friction (physics).
    v_tol = 0.03                                      # verification/TARGETS.md, both cases
    for what, r_ in (("slip (mu = 0.1)", sl), ("no slip (mu = 0.5)", ro)):
        rep.physics(f"{what}: max |v_c/(a t) - 1|, t = 0.1..0.4 s, a = {r_['a_exact']:.4f}",
                    r_["v_ratio_dev_max"], f"<= {v_tol}", r_["v_ratio_dev_max"] <= v_tol)
    if args.fast:
        v_tol_slip = 0.01
        rep.regression(f"slip (mu = 0.1): max |v_c/(a t) - 1|, t = 0.1..0.4 s, a = {sl['a_exact']:.4f}",
                       sl["v_ratio_dev_max"], f"<= {v_tol_slip}", sl["v_ratio_dev_max"] <= v_tol_slip)
    w_tol = 0.10 if args.fast else 0.05  # fast: what h = 0.01 meets with a margin; full: the target
    rep.check(f"slip (mu = 0.1): max |(omega R / v_c) / {wr:.4f} - 1| at every frame, t = 0.1..0.4 s", sl["wR_dev_max"],
              f"<= {w_tol} (measured omega R / v_c {sl['wR_over_vc_min']:.4f}..{sl['wR_over_vc_max']:.4f})",
              sl["wR_dev_max"] <= w_tol, tier="regression" if args.fast else "physics")
    rep.physics("no slip (mu = 0.5): omega R / v_c fitted over t = 0.1..0.4 s", ro["wR_over_vc_fit"],
                "1 +- 0.03 (rolls)", abs(ro["wR_over_vc_fit"] - 1) <= 0.03)
    dev = abs(si["wR_over_vc_fit"] / wr - 1)
    rep.physics(f"single field cannot slip: |(omega R / v_c) / {wr:.4f} - 1|, omega R / v_c fitted over t = 0.1..0.4 s",
                dev, f"> 0.5 (omega R / v_c = {si['wR_over_vc_fit']:.3f}; 1 = no slip)",
                dev > 0.5 and si["wR_over_vc_fit"] > 0)
    if args.fast:  # the direction of friction, no constant
        rep.physics("more friction, less acceleration: fitted a (t >= 0.1 s), mu = 0.5 (left) below mu = 0.1 (right)",
                    [ro["a_fit"], sl["a_fit"]], "0 < left < right", 0 < ro["a_fit"] < sl["a_fit"])
        rep.physics("more friction, more spin: fitted omega R / v_c, mu = 0.1 (left) below mu = 0.5 (right)",
                    [sl["wR_over_vc_fit"], ro["wR_over_vc_fit"]], "0 < left < right",
                    0 < sl["wR_over_vc_fit"] < ro["wR_over_vc_fit"])
    for name, r in res.items():
        print(f"INFO c1_rolling_cylinder: {name}: v_c/(a t) {r['v_ratio_min']:.4f}..{r['v_ratio_max']:.4f}, fitted a "
              f"{r['a_fit']:.4f} (exact {r['a_exact']:.4f}); omega R / v_c {r['wR_over_vc_min']:.4f}..{r['wR_over_vc_max']:.4f}, "
              f"fitted {r['wR_over_vc_fit']:.4f} (exact {r['wR_over_vc_exact']:.4f})"
              + (f"; friction / normal force {r['friction_over_normal']:.4f}, normal {r['normal_force']:.2f} N/m"
                 if "normal_force" in r else ""))
    print(f"INFO c1_rolling_cylinder: slip: angular acceleration fitted on t = 0.1..0.4 s {sl['alpha_fit']:.3f} rad/s^2 "
          f"(exact {sl['alpha_exact']:.3f}); m g cos(theta) = {rep.data['normal_force_exact']:.2f} N/m")
    vs = si["series"]
    k = vs["t"] >= T0 - 1e-9
    si["vc_abs_max"] = rep.data["single_field"]["vc_abs_max"] = float(np.abs(vs["vc"][k]).max())
    print(f"INFO c1_rolling_cylinder: single field: |v_c| <= {si['vc_abs_max']:.4f} m/s for t >= 0.1 s "
          f"(slip solution a t = {sl['a_exact'] * T0:.3f} m/s at 0.1 s): the floor holds the cylinder, which rocks on it")

    plt = mv.plt()
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    tt = np.linspace(0, T_END, 50)
    colours = {"slip_mu0.1": "C0", "roll_mu0.5": "C1", "nodes_mu0.5": "C2", "single_field": "C3",
               "slip_mu0.1_offset0.8": "C4", "roll_mu0.5_offset0.8": "C5", "lattice_slip_mu0.1": "C6",
               "lattice_roll_mu0.5": "C7"}
    for name, r in res.items():
        s = r["series"]
        ax[0].plot(s["t"], s["vc"], "o", ms=3, color=colours[name], label=name)
        k = s["t"] >= 0.02 - 1e-9
        ax[1].plot(s["t"][k], -s["omega"][k] * R / s["vc"][k], "o-", ms=3, color=colours[name],
                   lw=0.5 if name == "single_field" else 1.2,
                   label=name + (" (v_c ~ 0: per frame noisy; fitted %.2f)" % r["wR_over_vc_fit"] if name == "single_field" else ""))
    ax[0].plot(tt, sl["a_exact"] * tt, "C0-", lw=0.8, label=f"a t, slip ({sl['a_exact']:.3f} m/s^2)")
    ax[0].plot(tt, ro["a_exact"] * tt, "C1-", lw=0.8, label=f"a t, no slip ({ro['a_exact']:.3f} m/s^2)")
    ax[0].axvline(T0, color="gray", ls=":", lw=0.8)
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("v_c (m/s)")
    ax[0].legend(fontsize=8)
    ax[0].set_title(f"C1 cylinder on a 45 deg incline, h = {h} m")
    ax[1].axhline(wr, color="C0", lw=0.8, label=f"exact slip {wr:.4f}")
    ax[1].axhspan(0.95 * wr, 1.05 * wr, color="C0", alpha=0.15)
    ax[1].axhline(1.0, color="C1", lw=0.8, label="rolling 1")
    ax[1].axvline(T0, color="gray", ls=":", lw=0.8)
    ax[1].set_ylim(-0.1, 1.5)
    ax[1].set_xlabel("t (s)")
    ax[1].set_ylabel("-omega R / v_c")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

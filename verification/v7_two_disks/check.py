#!/usr/bin/env python3
"""V7 two elastic disks (Sulsky, Chen & Schreyer 1994), one velocity field.

Targets (verification/TARGETS.md): KE0 = 2.5133 J/m; total momentum zero to round-off; total energy
within 3 % of KE0 up to t = 3.5 s with MUSL and FLIP (Sulsky's original velocity update, flip_ratio = 1);
the disks rebound and separate. APIC and the FLIP/PIC blend (0.99) are run too and recorded
(information, not asserted: they dissipate more; see README.md).
Full: h = 0.01 m (100 cells). Fast: h = 0.02 m (50 cells). Both to t = 3.5 s.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
KE0_EXACT = 2 * 0.5 * 1000.0 * np.pi * 0.2**2 * (0.1**2 + 0.1**2)  # 2.5133 J/m
T_END = 3.5
T_CONTACT = (0.6 * np.sqrt(2) - 0.4) / (0.2 * np.sqrt(2))            # 1.586 s
ENERGY_TOL = 0.03
P_DISK = 1000.0 * np.pi * 0.2**2 * 0.1 * np.sqrt(2)                  # |momentum| of one disk
P_TOL_REL = 1e-12                                                    # round-off: ~4500 eps of one disk's momentum

PRIMARY = ("musl_flip", ["simulation.scheme=musl", "simulation.transfer=flip", "simulation.flip_ratio=1.0"])
INFO = [("musl_apic", ["simulation.scheme=musl", "simulation.transfer=apic"]),
        ("musl_flip0.99", ["simulation.scheme=musl", "simulation.transfer=flip", "simulation.flip_ratio=0.99"])]


def min_gap(a, b):
    """Smallest distance between a point of a and a point of b (chunked brute force)."""
    best = np.inf
    for k in range(0, len(a), 500):
        d = np.linalg.norm(a[k:k + 500, None, :] - b[None, :, :], axis=2)
        best = min(best, d.min())
    return best


def analyse(out):
    e = mv.energy(out)
    E = e["total_energy"]
    pts, f = mv.frame_at(out, T_END)
    b = f["body"].astype(int)
    x1, x2 = pts[b == 0, :2], pts[b == 1, :2]
    v1 = f["velocity"][b == 0, :2].mean(0)
    ke = e["kinetic_energy"]
    drop = np.argmax(ke < ke[0] * (1 - 1e-6))   # first row where the single field couples the disks
    return {
        "ke0": ke[0],
        "energy_min_rel": E.min() / ke[0] - 1,
        "energy_max_rel": E.max() / ke[0] - 1,
        "energy_dev_max": np.abs(E / ke[0] - 1).max(),
        "momentum_max": max(np.abs(e["momentum_x"]).max(), np.abs(e["momentum_y"]).max()),
        "gap_end": min_gap(x1, x2),
        "disk1_velocity_end": v1.tolist(),
        "first_interaction_time": e["time"][drop],
        "series": e,
    }


def main():
    args = mv.parse_args(__doc__)
    rep = mv.Report("v7_two_disks", args)
    h = 0.02 if args.fast else 0.01
    ke0_tol = 0.01 if args.fast else 0.005
    suffix = "_fast" if args.fast else ""
    res = {}
    for name, sets in [PRIMARY] + INFO:
        out = os.path.join(args.results, f"v7_two_disks{suffix}_{name}")
        mv.run(args, SCENE, out, sets=sets + [f"grid.cell_size={h}"])
        res[name] = analyse(out)
    rep.data = {"cell_size": h, "ke0_exact": KE0_EXACT, "t_contact_exact": T_CONTACT,
                **{k: {kk: vv for kk, vv in r.items() if kk != "series"} for k, r in res.items()}}
    r = res[PRIMARY[0]]
    rep.physics("KE0 (J/m) vs 2.5133 (seeded disk area)", r["ke0"], f"within {ke0_tol:.1%}",
                abs(r["ke0"] / KE0_EXACT - 1) <= ke0_tol)
    rep.physics("max |total momentum| (kg m/s per m)", r["momentum_max"], f"<= {P_TOL_REL:g} x {P_DISK:.3f}",
                r["momentum_max"] <= P_TOL_REL * P_DISK)
    rep.physics("MUSL+FLIP max |E(t)/KE0 - 1| to t = 3.5 s", r["energy_dev_max"], f"<= {ENERGY_TOL}",
                r["energy_dev_max"] <= ENERGY_TOL)
    along = (r["disk1_velocity_end"][0] + r["disk1_velocity_end"][1]) / np.sqrt(2)
    rep.physics("disk 1 rebounds: its mean velocity along (1,1)/sqrt2 at t = 3.5 s (m/s)", along, "< 0", along < 0)
    rep.physics("disks separate: smallest particle gap at t = 3.5 s (m)", r["gap_end"], f"> 2 h = {2 * h}",
                r["gap_end"] > 2 * h)
    for name, _ in INFO:
        q = res[name]
        rep.info(f"{name}: max |E/KE0 - 1| to t = 3.5 s", q["energy_dev_max"], f"<= {ENERGY_TOL}",
                 q["energy_dev_max"] <= ENERGY_TOL, why="the target is for FLIP (flip_ratio 1); these transfers "
                 f"dissipate at the impact (first order in h); max |P| = {q['momentum_max']:.2e}, gap at 3.5 s = "
                 f"{q['gap_end']:.3f} m")

    plt = mv.plt()
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    e = r["series"]
    ax[0].plot(e["time"], e["kinetic_energy"], label="kinetic")
    ax[0].plot(e["time"], e["strain_energy"], label="strain")
    for name in res:
        ax[0].plot(res[name]["series"]["time"], res[name]["series"]["total_energy"], label=f"total, {name}")
    ax[0].axhline(KE0_EXACT * (1 - ENERGY_TOL), color="k", ls=":", lw=0.8)
    ax[0].axvline(T_CONTACT, color="gray", ls="--", lw=0.8, label="contact 1.586 s")
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("energy (J/m)")
    ax[0].legend(fontsize=8)
    ax[0].set_title(f"V7 two disks, bspline2, h = {h} m")
    for t in (0.0, 1.8, T_END):
        pts, f = mv.frame_at(os.path.join(args.results, f"v7_two_disks{suffix}_{PRIMARY[0]}"), t)
        ax[1].scatter(pts[:, 0], pts[:, 1], s=0.3, label=f"t = {t} s")
    ax[1].set_aspect("equal")
    ax[1].set_xlim(0, 1)
    ax[1].set_ylim(0, 1)
    ax[1].legend(markerscale=10)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""C2 two elastic disks with contact: V7 with one velocity field per disk and frictionless
multi-velocity-field contact (Bardenhagen et al. 2000) instead of one shared field.

Targets (verification/TARGETS.md): the disks must not stick; frictionless contact conserves energy within 3 %.
Asserted for the primary variant, USF + FLIP (flip_ratio = 1) with detection "nodes":
KE0 = 2.5133 J/m (seeded area); total momentum <= 1e-10 of one disk's; max |E/KE0 - 1| <= 0.03 to
t = 3.5 s with E = kinetic + strain (NOT the total_energy column: its dissipated_energy counts the
nodal kinetic energy the contact corrections remove, see README.md); rebound and separation
(gap > 2 h at 3.5 s); no sticking: contact is released, and
against the single-field run of the same scene (contact.fields = "single", i.e. V7) the rebound
is not later and not slower (the largest attractive force is an info line: the law cannot produce one,
so it would test nothing). Other schemes, transfers and "distance" detection are run and printed
(INFO, not asserted). Full: h = 0.01 m (and the primary at 0.02 m, INFO). Fast: h = 0.02 m, the same
targets (all physics), and: no tangential force in the frictionless contact, momentum conserved to
round-off by every variant.
"""
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
CASE = "c2_two_disks_contact"
KE0_EXACT = 2 * 0.5 * 1000.0 * np.pi * 0.2**2 * (0.1**2 + 0.1**2)  # 2.5133 J/m
T_END = 3.5
T_CONTACT = (0.6 * np.sqrt(2) - 0.4) / (0.2 * np.sqrt(2))            # 1.586 s, geometric touch
V0 = 0.1 * np.sqrt(2)                                                # disk 1's speed along (1,1)/sqrt2
ENERGY_TOL = 0.03
P_DISK = 1000.0 * np.pi * 0.2**2 * V0                                # |momentum| of one disk, 17.77
P_TOL_REL = 1e-10
ATTRACT_TOL = 1e-6     # largest attractive contact force allowed, relative to the peak push
FREE_TOL = 0.04        # s (two frames): rebound completed no later than with one field
SPEED_TOL = 0.98       # rebound speed at least 98 % of the single-field run's
FREE_BAND = 0.002      # |v - v_end| <= 0.002 V0 from t_free on: the rebound is complete
IMPULSE_TOL = 1e-6     # contact.csv impulse on disk 1 against its momentum change (an identity: round-off)
RELEASE_AFTER = 3.0    # s: no contact node after this time

FLIP = ["simulation.transfer=flip", "simulation.flip_ratio=1.0"]
APIC = ["simulation.transfer=apic"]
PRIMARY = ("usf_flip_nodes", ["simulation.scheme=usf"] + FLIP + ["contact.detection=nodes"])
SINGLE = ("usf_flip_single_field", ["simulation.scheme=usf"] + FLIP + ["contact.fields=single"])
INFO = [("usf_flip_distance", ["simulation.scheme=usf"] + FLIP + ["contact.detection=distance"]),
        ("usf_flip_logistic", ["simulation.scheme=usf"] + FLIP + ["contact.detection=logistic",
                                                                "contact.normal=logistic"]),
        ("musl_flip_nodes", ["simulation.scheme=musl"] + FLIP + ["contact.detection=nodes"]),
        ("musl_flip_distance", ["simulation.scheme=musl"] + FLIP + ["contact.detection=distance"]),
        ("usl_flip_nodes", ["simulation.scheme=usl"] + FLIP + ["contact.detection=nodes"]),
        ("usf_apic_nodes", ["simulation.scheme=usf"] + APIC + ["contact.detection=nodes"]),
        ("musl_apic_nodes", ["simulation.scheme=musl"] + APIC + ["contact.detection=nodes"]),
        ("usl_apic_nodes", ["simulation.scheme=usl"] + APIC + ["contact.detection=nodes"])]
HISTORY = ["output.every=0.02"]  # frames for disk 1's velocity history (primary and single field)


def min_gap(a, b):
    """Smallest distance between a point of a and a point of b (chunked brute force)."""
    best = np.inf
    for k in range(0, len(a), 500):
        d = np.linalg.norm(a[k:k + 500, None, :] - b[None, :, :], axis=2)
        best = min(best, d.min())
    return best


def disk1_velocity(pts, f):
    """Mass-weighted mean velocity of disk 1 along (1,1)/sqrt2 (m/s)."""
    b = f["body"].astype(int)
    m = f["mass"][b == 0]
    v = (f["velocity"][b == 0, :2] * m[:, None]).sum(0) / m.sum()
    return float((v[0] + v[1]) / np.sqrt(2))


def contact_series(out):
    """contact.csv rows of the force on disk 1 from disk 2: time, force along (1,1)/sqrt2, nodes."""
    path = os.path.join(out, "contact.csv")
    if not os.path.exists(path):
        return None
    with open(path) as fh:
        rows = [r for r in csv.DictReader(l for l in fh if not l.startswith("#")) if r["body"] == "disk1"]
    t = np.array([float(r["time"]) for r in rows])
    fa = np.array([(float(r["normal_x"]) + float(r["normal_y"])) / np.sqrt(2) for r in rows])
    ft = np.array([np.hypot(float(r["tangential_x"]), float(r["tangential_y"])) for r in rows])
    n = np.array([int(r["nodes"]) for r in rows])
    return t, fa, ft, n


def analyse(out, history=False):
    e = mv.energy(out)
    ke = e["kinetic_energy"]
    E = ke + e["strain_energy"]
    pts, f = mv.frame_at(out, T_END)
    b = f["body"].astype(int)
    r = {
        "ke0": ke[0],
        "energy_dev_max": np.abs(E / ke[0] - 1).max(),
        "energy_min_rel": E.min() / ke[0] - 1,
        "energy_max_rel": E.max() / ke[0] - 1,
        "total_energy_column_dev_max": np.abs(e["total_energy"] / ke[0] - 1).max(),
        "dissipated_end_over_ke0": e["dissipated_energy"][-1] / ke[0],
        "momentum_max": max(np.abs(e["momentum_x"]).max(), np.abs(e["momentum_y"]).max()),
        "gap_end": min_gap(pts[b == 0, :2], pts[b == 1, :2]),
        "disk1_velocity_end": disk1_velocity(pts, f),
        "ke_end_over_ke0": ke[-1] / ke[0],
        "first_interaction_time": e["time"][np.argmax(ke < ke[0] * (1 - 1e-6))],
        "series": e,
    }
    cs = contact_series(out)
    if cs is not None:
        t, fa, ft, n = cs
        on = t[n > 0]
        r["contact_first"] = on.min() if len(on) else None
        r["contact_last"] = on.max() if len(on) else None
        r["push_peak"] = -fa.min()                      # N/m, disk 2 pushing disk 1 back along -(1,1)
        r["attraction_max"] = max(fa.max(), 0.0)        # N/m, > 0 would pull disk 1 towards disk 2
        r["tangential_max"] = ft.max()
        imp = -fa * np.diff(t, prepend=0.0)
        r["impulse_total"] = imp.sum()                  # N s/m on disk 1 along -(1,1)/sqrt2
        r["impulse_before_touch_fraction"] = imp[t <= T_CONTACT].sum() / imp.sum()
        # Disk 1's momentum change along -(1,1)/sqrt2 from its velocities at t = 0 and at the end: what the
        # contact.csv impulse must add up to (every contact pass that changes the particles' momentum recorded).
        p0, f0 = mv.frame_at(out, 0.0)
        m1 = f["mass"][b == 0].sum()
        r["disk1_momentum_change"] = m1 * (disk1_velocity(p0, f0) - r["disk1_velocity_end"])
        r["impulse_over_momentum_change"] = r["impulse_total"] / r["disk1_momentum_change"]
        r["contact_series"] = (t, fa, n)
    if history:
        fr = mv.frames(out)
        ts = np.array([t for t, _ in fr])
        vs = np.array([disk1_velocity(*mv.read_vtu(p)) for _, p in fr])
        off = np.abs(vs - vs[-1]) > FREE_BAND * V0
        r["t_free"] = ts[np.nonzero(off)[0].max() + 1] if off.any() else ts[0]
        r["t_slowing"] = ts[np.argmax(vs < vs[0] - FREE_BAND * V0)]
        r["velocity_history"] = (ts, vs)
    return r


def strip(r):
    return {k: v for k, v in r.items() if k not in ("series", "contact_series", "velocity_history")}


def main():
    args = mv.parse_args(__doc__)
    rep = mv.Report(CASE, args)
    h = 0.02 if args.fast else 0.01
    ke0_tol = 0.01 if args.fast else 0.005
    suffix = "_fast" if args.fast else ""
    res = {}
    runs = [(PRIMARY, True), (SINGLE, True)] + [(v, False) for v in INFO]
    for (name, sets), hist in runs:
        out = os.path.join(args.results, f"{CASE}{suffix}_{name}")
        mv.run(args, SCENE, out, sets=sets + [f"grid.cell_size={h}"] + (HISTORY if hist else []))
        res[name] = analyse(out, history=hist)
    if not args.fast:  # the primary at the fast cell size: how the energy error scales with h
        out = os.path.join(args.results, f"{CASE}_{PRIMARY[0]}_h0.02")
        mv.run(args, SCENE, out, sets=PRIMARY[1] + ["grid.cell_size=0.02"])
        res[PRIMARY[0] + "_h0.02"] = analyse(out)
    rep.data = {"cell_size": h, "ke0_exact": KE0_EXACT, "t_contact_exact": T_CONTACT,
                **{k: strip(r) for k, r in res.items()}}

    r, s = res[PRIMARY[0]], res[SINGLE[0]]
    rep.physics("KE0 (J/m) vs 2.5133 (seeded disk area)", r["ke0"], f"within {ke0_tol:.1%}",
                abs(r["ke0"] / KE0_EXACT - 1) <= ke0_tol)
    rep.physics("USF+FLIP, nodes: max |total momentum| (kg m/s per m)", r["momentum_max"],
                f"<= {P_TOL_REL:g} x {P_DISK:.3f}", r["momentum_max"] <= P_TOL_REL * P_DISK)
    rep.physics("USF+FLIP, nodes: max |(KE + strain)/KE0 - 1| to t = 3.5 s", r["energy_dev_max"],
                f"<= {ENERGY_TOL}", r["energy_dev_max"] <= ENERGY_TOL)
    rep.physics("disk 1 rebounds: mean velocity along (1,1)/sqrt2 at t = 3.5 s (m/s)", r["disk1_velocity_end"],
                "< 0", r["disk1_velocity_end"] < 0)
    rep.physics("disks separate: smallest particle gap at t = 3.5 s (m)", r["gap_end"], f"> 2 h = {2 * h}",
                r["gap_end"] > 2 * h)
    # Info, not a check: the contact law only removes approaching normal velocity (Bardenhagen et al. 2000), so
    # a force that pulls the disks together cannot come out of it; the lines below that can fail are the release
    # (no contact node late in the run) and the rebound against the single-field run.
    rep.info("largest attractive contact force on disk 1 / peak push", r["attraction_max"] / r["push_peak"],
             f"<= {ATTRACT_TOL:g}", r["attraction_max"] <= ATTRACT_TOL * r["push_peak"],
             why="holds by construction (the law can only remove approaching velocity); shown, not asserted")
    rep.physics("no sticking: last contact node (s)", r["contact_last"], f"< {RELEASE_AFTER} (released)",
                r["contact_last"] is not None and r["contact_last"] < RELEASE_AFTER)
    rep.physics("no sticking: rebound complete (disk 1 velocity within 0.2 % of V0 of its final value) at t (s)",
                r["t_free"], f"<= single field's {s['t_free']:.2f} + {FREE_TOL}", r["t_free"] <= s["t_free"] + FREE_TOL)
    ratio = r["disk1_velocity_end"] / s["disk1_velocity_end"]
    rep.physics("no sticking: rebound speed / single field's", ratio, f">= {SPEED_TOL}", ratio >= SPEED_TOL)
    if args.fast:  # conservation and frictionlessness over every variant run, no measured constant
        rep.physics("frictionless contact: largest tangential contact force on disk 1 / peak push", r["tangential_max"]
                    / r["push_peak"], "<= 1e-12 (round-off)", r["tangential_max"] <= 1e-12 * r["push_peak"])
        names = [PRIMARY[0]] + [n for n, _ in INFO]
        worst = max(names, key=lambda n: res[n]["momentum_max"])
        p_max = res[worst]["momentum_max"]
        rep.physics(f"every contact variant ({len(names)} runs): max |total momentum| (kg m/s per m; largest: {worst})",
                    p_max, f"<= {P_TOL_REL:g} x {P_DISK:.3f}", p_max <= P_TOL_REL * P_DISK)
    # contact.csv against the velocities: the impulse it books on disk 1 is disk 1's momentum change, for every
    # scheme and transfer (issue 22: USF's start-of-step pass was not booked, USF + APIC gave 0.885 of it).
    names = [PRIMARY[0]] + [n for n, _ in INFO]
    worst = max(names, key=lambda n: abs(res[n]["impulse_over_momentum_change"] - 1))
    dev = abs(res[worst]["impulse_over_momentum_change"] - 1)
    rep.physics(f"every contact variant ({len(names)} runs): contact.csv impulse on disk 1 / its momentum change, "
                f"largest |ratio - 1| ({worst})", dev, f"<= {IMPULSE_TOL:g}", dev <= IMPULSE_TOL)
    print(f"INFO {CASE}: single field (V7, USF+FLIP): max |E/KE0 - 1| = {s['energy_dev_max']:.4f}, "
          f"rebound {s['disk1_velocity_end']:.4f} m/s, complete at {s['t_free']:.2f} s, KE first drops at "
          f"{s['first_interaction_time']:.2f} s; contact: {r['disk1_velocity_end']:.4f} m/s, {r['t_free']:.2f} s, "
          f"{r['first_interaction_time']:.2f} s (geometric touch {T_CONTACT:.3f} s)")
    print(f"INFO {CASE}: {PRIMARY[0]}: first/last contact node {r['contact_first']:.2f}/{r['contact_last']:.2f} s, "
          f"peak push {r['push_peak']:.2f} N/m, impulse {r['impulse_total']:.2f} N s/m, "
          f"{r['impulse_before_touch_fraction']:.1%} of it before the geometric touch; total_energy column off by "
          f"{r['total_energy_column_dev_max']:.3f} KE0 (dissipated_energy = {r['dissipated_end_over_ke0']:.3f} KE0 "
          f"at 3.5 s)")
    for name in [n for n, _ in INFO] + ([PRIMARY[0] + "_h0.02"] if not args.fast else []):
        q = res[name]
        print(f"INFO {CASE}: {name}: max |E/KE0 - 1| = {q['energy_dev_max']:.4f}, "
              f"max |P| / P_disk = {q['momentum_max'] / P_DISK:.2e}, gap at 3.5 s = {q['gap_end']:.3f} m, "
              f"rebound {q['disk1_velocity_end']:.4f} m/s, first contact node {q['contact_first']:.2f} s "
              f"({q['impulse_before_touch_fraction']:.1%} of the impulse before touch), "
              f"dissipated_energy {q['dissipated_end_over_ke0']:.3f} KE0")

    plt = mv.plt()
    fig, ax = plt.subplots(1, 3, figsize=(18, 5))
    e = r["series"]
    ax[0].plot(e["time"], e["kinetic_energy"], label="kinetic (primary)")
    ax[0].plot(e["time"], e["strain_energy"], label="strain (primary)")
    for name, q in res.items():
        if name.endswith("_h0.02"):
            continue
        E = q["series"]["kinetic_energy"] + q["series"]["strain_energy"]
        ax[0].plot(q["series"]["time"], E, lw=2 if name == PRIMARY[0] else 0.8, label=f"KE + strain, {name}")
    ax[0].axhline(r["ke0"] * (1 - ENERGY_TOL), color="k", ls=":", lw=0.8)
    ax[0].axhline(r["ke0"] * (1 + ENERGY_TOL), color="k", ls=":", lw=0.8, label="KE0 +- 3 %")
    ax[0].axvline(T_CONTACT, color="gray", ls="--", lw=0.8, label="touch 1.586 s")
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("energy (J/m)")
    ax[0].set_ylim(0, 1.15 * r["ke0"])
    ax[0].legend(fontsize=7)
    ax[0].set_title(f"C2 two disks with contact, bspline2, h = {h} m")
    for name, q, st in ((PRIMARY[0], r, "-"), (SINGLE[0], s, "--")):
        ax[1].plot(*q["velocity_history"], st, label=f"disk 1 velocity, {name}")
    ax[1].axvline(T_CONTACT, color="gray", ls="--", lw=0.8)
    ax[1].set_xlabel("t (s)")
    ax[1].set_ylabel("disk 1 velocity along (1,1)/sqrt2 (m/s)")
    tw = ax[1].twinx()
    t, fa, _ = r["contact_series"]
    tw.plot(t, -fa, "r", lw=0.8, label=f"contact push on disk 1, {PRIMARY[0]}")
    tw.set_ylabel("contact push on disk 1 (N/m)", color="r")
    ax[1].legend(fontsize=8, loc="lower left")
    tw.legend(fontsize=8, loc="upper right")
    for t in (0.0, 1.8, T_END):
        pts, _ = mv.frame_at(os.path.join(args.results, f"{CASE}{suffix}_{PRIMARY[0]}"), t)
        ax[2].scatter(pts[:, 0], pts[:, 1], s=0.3, label=f"t = {t} s")
    ax[2].set_aspect("equal")
    ax[2].set_xlim(0, 1)
    ax[2].set_ylim(0, 1)
    ax[2].legend(markerscale=10)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

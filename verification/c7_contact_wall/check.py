#!/usr/bin/env python3
"""C7 one-sided contact walls ([grid] boundary FACE = "contact"): a body pressed on the face is
pushed back by springs on its particles and may leave it again (boundary/contact_walls.hpp).

1. An elastic bar (L = 1 m, rho = 1, E = 1e4 Pa: c = 100 m/s; linear_in_f, the linear wave
   equation) moving at v0 = 1 m/s touches the wall at t = 0.01 s. The 1D solution: a compression
   wave runs to the free end and back, the wall force is rho c v0 = 100 Pa for 2L/c = 0.02 s, and the
   bar leaves at +v0 with no strain. Targets (issue 22): the contact duration within 2 % of 2L/c and
   the rebound velocity (centre of mass, momentum / mass after separation) within 2 % of v0, for
   bspline2, gimp and cpdi (FLIP, USL). Fast: h = 0.005 m (200 cells along the bar); full: 0.0025 m,
   and the rebound error measured at 0.01, 0.005, 0.0025 m for its order.
   The same bar hitting the x_max face (the mirror image) must rebound alike.
2. An elastic disk (r = 0.1 m, 1 m/s, no gravity) thrown at the wall: contact must not start before
   the particles' own domains reach the face (a slip wall acts from the first node layer, about a
   cell early), and the disk must leave the wall. Restitution and energy are recorded.
3. An elastic block sliding at 1 m/s on a floor { contact = 0.3 } under gravity (ramped over
   0.02 s): v(t) = v0 - mu g_eff(t) within 1 % of v0 at every row to 0.25 s, and the floor's
   tangential / normal impulse = mu within 2 %; on a frictionless "contact" floor v stays v0 within
   0.1 %.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
BAR, DISK, SLIDE = (os.path.join(HERE, f) for f in ("bar.toml", "disk.toml", "slide.toml"))
MU, G, RAMP = 0.3, 9.81, 0.02
L, C, V0, T_TOUCH = 1.0, 100.0, 1.0, 0.01
DURATION = 2 * L / C
TOL = 0.02
ROW = 0.0002  # s, energy_every of bar.toml: the resolution of the measured duration


def bar_result(out, sign=1):
    rows = mv.csv_rows(out, "contact.csv")
    t = np.array([float(r["time"]) for r in rows])
    f = sign * np.array([float(r["normal_x"]) for r in rows])
    on = np.nonzero(np.abs(f) > 0)[0]
    e = mv.energy(out)
    # A row is the mean force over the interval before its time: contact spans from the start of
    # the first loaded interval to the end of the last.
    start, end = t[on[0]] - ROW, t[on[-1]]
    return {"start": start, "duration": end - start, "force_max": f.max(),
            "rebound": sign * e["momentum_x"][-1] / e["mass"][-1],
            "energy_end": e["total_energy"][-1] / e["total_energy"][0], "series": (t, f)}


def disk_result(out):
    e = mv.energy(out)
    vy = e["momentum_y"] / e["mass"]
    moved = np.nonzero(np.abs(vy + V0) > 1e-6)[0]
    pts, f = mv.frame_at(out, 0.0)
    half = 0.5 * np.sqrt(f["volume"].min()) if "volume" in f else None
    pts_end, _ = mv.frame_at(out, e["time"][-1])
    return {"first_change": e["time"][moved[0]], "lowest0": pts[:, 1].min(), "half": half,
            "rebound": vy[-1] / V0, "energy_end": e["total_energy"][-1] / e["total_energy"][0],
            "lowest_end": pts_end[:, 1].min(), "series": (e["time"], vy)}


def main():
    args = mv.parse_args(__doc__)
    rep = mv.Report("c7_contact_wall", args)
    suffix = "_fast" if args.fast else ""
    h = 0.005 if args.fast else 0.0025
    bars = {}
    for shape in ("bspline2", "gimp", "cpdi"):
        out = os.path.join(args.results, f"c7_contact_wall{suffix}_bar_{shape}")
        mv.run(args, BAR, out, sets=[f"grid.cell_size={h}", f"simulation.shape={shape}"])
        bars[shape] = bar_result(out)
    for shape, r in bars.items():
        rep.physics(f"bar, {shape}, h = {h}: contact duration / (2L/c)", round(r["duration"] / DURATION, 4),
                    f"within {TOL:.0%} (rows of {ROW} s)", abs(r["duration"] / DURATION - 1) <= TOL)
        rep.physics(f"bar, {shape}, h = {h}: rebound velocity / v0", round(r["rebound"] / V0, 4), f"within {TOL:.0%}",
                    abs(r["rebound"] / V0 - 1) <= TOL)
        rep.physics(f"bar, {shape}: contact starts at the touch, t = {T_TOUCH} s", r["start"],
                    f"{T_TOUCH} +- one row", abs(r["start"] - T_TOUCH) <= ROW * 1.001)
        rep.info(f"bar, {shape}: peak wall force / (rho c v0)", round(r["force_max"] / (C * V0), 3),
                 why="the Gibbs overshoot of a step wave; it shrinks with h")
        rep.info(f"bar, {shape}: total energy after the rebound / E0", round(r["energy_end"], 4))
    out = os.path.join(args.results, f"c7_contact_wall{suffix}_bar_x_max")
    mv.run(args, BAR, out, sets=[f"grid.cell_size={h}", "grid.boundary.x_min=open", "grid.boundary.x_max=contact",
                                 "body.bar.geometry.box.min=[0.49]", "body.bar.geometry.box.max=[1.49]",
                                 'body.bar.velocity=["1.0"]'])
    mirrored = bar_result(out, sign=-1)
    rep.physics(f"bar on the x_max face, h = {h}: rebound velocity / v0 (the mirror image of bspline2's)",
                round(mirrored["rebound"] / V0, 4), f"within {TOL:.0%}; = bspline2 on x_min to 1e-9",
                abs(mirrored["rebound"] / V0 - 1) <= TOL and abs(mirrored["rebound"] - bars["bspline2"]["rebound"]) <= 1e-9)
    errors = {}
    if not args.fast:
        for hh in (0.01, 0.005, 0.0025):
            out = os.path.join(args.results, f"c7_contact_wall_bar_h{hh}")
            mv.run(args, BAR, out, sets=[f"grid.cell_size={hh}"])
            errors[hh] = abs(bar_result(out)["rebound"] / V0 - 1)
        hs = sorted(errors, reverse=True)
        orders = [np.log(errors[a] / errors[b]) / np.log(a / b) for a, b in zip(hs, hs[1:])]
        rep.info("bar, bspline2: rebound velocity error at h = 0.01, 0.005, 0.0025 m",
                 [round(errors[x], 5) for x in hs], why="orders " + ", ".join(f"{o:.2f}" for o in orders))

    disks = {}
    hd = 0.01
    for wall in ("contact", "slip"):
        out = os.path.join(args.results, f"c7_contact_wall{suffix}_disk_{wall}")
        mv.run(args, DISK, out, sets=[f"grid.cell_size={hd}", f"grid.boundary.y_min={wall}"])
        disks[wall] = disk_result(out)
    d = disks["contact"]
    spacing = hd / 2  # particles_per_cell = 2
    touch = (d["lowest0"] - spacing / 2) / V0  # the lowest particles' domains reach y = 0
    interval = 0.001  # energy_every of disk.toml
    rep.physics("disk: the velocity first changes (s) no earlier than the particles touch the wall", d["first_change"],
                f">= {touch:.4f} s - one row", d["first_change"] >= touch - interval * 0.001)
    rep.physics("disk: ... and within one row after", d["first_change"], f"<= {touch:.4f} + {interval} s",
                d["first_change"] <= touch + interval * 1.001)
    rep.physics("disk leaves the wall: rebound velocity / v0 at t = 0.25 s", round(d["rebound"], 4), "> 0.9",
                d["rebound"] > 0.9)
    rep.physics("disk leaves the wall: lowest particle at t = 0.25 s (m)", d["lowest_end"], "> 2 h",
                d["lowest_end"] > 2 * hd)
    rep.info("disk: total energy after the bounce / E0", round(d["energy_end"], 4),
             why="the springs' bounce loses a few % at h = 0.01 (4.7 % at h = 0.005): first order in h, as the "
                 "penalty obstacles of C5")
    s = disks["slip"]
    rep.info("disk on a slip wall: the velocity first changes at (s)", s["first_change"],
             f"the touch at {touch:.4f} s", s["first_change"] >= touch - interval * 0.001,
             why="a slip wall holds its node layer from the first particle in the stencil: about a cell early")
    slides = {}
    for mu, wall in ((MU, "{contact = 0.3}"), (0.0, "contact")):
        out = os.path.join(args.results, f"c7_contact_wall{suffix}_slide_mu{mu}")
        mv.run(args, SLIDE, out, sets=[f"grid.boundary.y_min={wall}"])
        e = mv.energy(out)
        t, v = e["time"], e["momentum_x"] / e["mass"]
        g_t = G * np.where(t < RAMP, t * t / (2 * RAMP), RAMP / 2 + (t - RAMP))  # the integral of the ramped g
        rows = mv.csv_rows(out, "contact.csv")
        jn = sum(float(r["normal_y"]) for r in rows)
        jt = sum(abs(float(r["tangential_x"])) for r in rows)
        slides[mu] = {"max_dev": float(np.abs(v - (1.0 - mu * g_t)).max()), "ratio": jt / jn if jn > 0 else None,
                      "v_end": float(v[-1])}
    q = slides[MU]
    rep.physics("block sliding on { contact = 0.3 }: max |v - (v0 - mu g t)| / v0 to 0.25 s", round(q["max_dev"], 5),
                "<= 0.01", q["max_dev"] <= 0.01)
    rep.physics("... the floor's tangential / normal impulse", round(q["ratio"], 4), f"{MU} +- 2 %",
                abs(q["ratio"] / MU - 1) <= 0.02)
    rep.physics("block sliding on a frictionless \"contact\" floor: max |v - v0| / v0", round(slides[0.0]["max_dev"], 6),
                "<= 0.001", slides[0.0]["max_dev"] <= 0.001)
    rep.data = {"cell_size_bar": h, "slides": slides, "mirrored_bar": mirrored["rebound"], "bars": {k: {kk: vv for kk, vv in v.items() if kk != "series"}
                                             for k, v in bars.items()},
                "rebound_errors": errors, "disks": {k: {kk: vv for kk, vv in v.items() if kk != "series"}
                                                     for k, v in disks.items()}}

    plt = mv.plt()
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for shape, r in bars.items():
        ax[0].plot(r["series"][0], r["series"][1] / (C * V0), label=shape)
    ax[0].axvspan(T_TOUCH, T_TOUCH + DURATION, color="gray", alpha=0.2, label="1D solution")
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("wall force / (rho c v0)")
    ax[0].set_title(f"C7 bar on a contact wall, h = {h} m")
    ax[0].legend(fontsize=8)
    for wall, r in disks.items():
        ax[1].plot(r["series"][0], r["series"][1], label=f"{wall} wall")
    ax[1].axvline(touch, color="gray", ls="--", lw=0.8, label="touch")
    ax[1].set_xlabel("t (s)")
    ax[1].set_ylabel("disk v_y (m/s)")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

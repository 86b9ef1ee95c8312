#!/usr/bin/env python3
"""V1 of verification/TARGETS.md: axial vibration of an elastic bar (fixed-free), linear_in_f, v0 = 0.1.

Full: 50 cells (h = 0.5, 2 particles per cell, CFL 0.1), 5 periods, for every shape with a smooth
stencil (gimp, cpdi, bspline2, bspline3) x transfer (flip, apic) x scheme (usl, musl), and MLS-MPM
(transfer mls, whose internal force comes from the affine matrix: bspline2, bspline3 x usl, musl),
20 variants. Targets of
verification/TARGETS.md for each: max |v_cm - exact| <= 2% of 0.063662, period 10.00 +- 0.05 s, total energy
within 1% of 0.0625. PIC (bspline2, USL) is run to show its damping. The same matrix at 25 cells is
recorded in the results JSON (not asserted: FLIP there sits at 2.2-4.2%, see README.md).
--fast: 25 cells, gimp and bspline2 x flip and apic, and bspline2 and bspline3 x mls, USL, 5 periods: energy
(1 %) and the period band of verification/TARGETS.md (physics), the v_cm error and a tighter period band measured
at 25 cells (regression), and the v_cm error of bspline2/FLIP and bspline2/MLS falling from 25 to 50 cells
(physics: two more runs).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
L, C, V0 = 25.0, 10.0, 0.1
OMEGA = np.pi / (2 * L) * C
AMP = 2 * V0 / np.pi          # 0.063662
E0 = V0**2 * L / 4            # 0.0625

# Full targets (verification/TARGETS.md) and fast regression bounds (25 cells, measured: v_cm error gimp/flip 2.18%,
# gimp/apic 1.11%, bspline2/flip 3.40%, bspline2/apic 1.94%; period error <= 0.011 s; energy <= 0.73%).
# MLS (measured at 25 cells: v_cm error bspline2 1.61%, bspline3 2.04%; period error <= 0.006 s; energy <= 0.58%)
# is held to the same bounds.
FULL = {"vcm": 0.02, "period": 0.05, "energy": 0.01}
FAST = {"vcm": 0.04, "period": 0.02, "energy": 0.01}
MLS_SHAPES = ("bspline2", "bspline3")  # transfer = "mls" needs a B-spline (its D^-1 is 4/h^2 or 3/h^2)


def simulate(args, cells, shape, transfer, scheme, tag):
    out = os.path.join(args.results, "v1_axial_bar_runs", f"{tag}_{cells}_{shape}_{transfer}_{scheme}")
    mv.run(args, SCENE, out, sets=[f"grid.cell_size={L / cells}", f"simulation.shape={shape}",
                                   f"simulation.transfer={transfer}", f"simulation.scheme={scheme}"])
    e = mv.energy(out)
    return e["time"], e["momentum_x"] / e["mass"], e["total_energy"]


def fit_period(t, v):
    """Period (s) of the best fit a cos(w t) + b sin(w t) + c to v(t) (golden-section search on w)."""
    def resid(w):
        m = np.c_[np.cos(w * t), np.sin(w * t), np.ones_like(t)]
        c = np.linalg.lstsq(m, v, rcond=None)[0]
        return np.sum((m @ c - v) ** 2)
    lo, hi = 0.95 * OMEGA, 1.05 * OMEGA
    g = (np.sqrt(5) - 1) / 2
    for _ in range(80):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        if resid(a) < resid(b):
            hi = b
        else:
            lo = a
    return 2 * np.pi / (0.5 * (lo + hi))


def measure(t, v, etot):
    return {"vcm_error": float(np.max(np.abs(v - AMP * np.cos(OMEGA * t))) / AMP),
            "period": float(fit_period(t, v)),
            "energy_error": float(np.max(np.abs(etot - E0)) / E0),
            "amplitude_last_period": float(np.max(np.abs(v[t >= t[-1] - 10.0])) / AMP)}


def main():
    args = mv.parse_args(__doc__)
    tag = "fast" if args.fast else "full"
    tg = FAST if args.fast else FULL
    rep = mv.Report("v1_axial_bar", args)
    if args.fast:
        asserted = [(25, s, t, "usl") for s in ("gimp", "bspline2") for t in ("flip", "apic")]
        asserted += [(25, s, "mls", "usl") for s in MLS_SHAPES]
        info = []
    else:
        combos = [(s, t, k) for s in ("gimp", "cpdi", "bspline2", "bspline3") for t in ("flip", "apic")
                  for k in ("usl", "musl")]
        combos += [(s, "mls", k) for s in MLS_SHAPES for k in ("usl", "musl")]  # MLS needs a B-spline
        asserted = [(50,) + c for c in combos]
        info = [(25,) + c for c in combos]
    series = {}
    for cfg in asserted + info:
        t, v, et = simulate(args, *cfg, tag)
        m = measure(t, v, et)
        name = "{}cells_{}_{}_{}".format(*cfg)
        rep.data[name] = m
        series[cfg] = (t, v, et)
        if cfg in asserted and args.fast:  # fast: the v_cm and period bounds are this code's measured values
            rep.regression(f"{name}: max |v_cm - exact| / 0.063662", m["vcm_error"], f"<= {tg['vcm']}",
                           m["vcm_error"] <= tg["vcm"])
            rep.physics(f"{name}: period (s), verification/TARGETS.md band", m["period"], f"10.00 +- {FULL['period']}",
                        abs(m["period"] - 10.0) <= FULL["period"])
            rep.regression(f"{name}: period (s)", m["period"], f"10.00 +- {tg['period']}",
                           abs(m["period"] - 10.0) <= tg["period"])
            rep.physics(f"{name}: max |E - 0.0625| / 0.0625", m["energy_error"], f"<= {tg['energy']}",
                        m["energy_error"] <= tg["energy"])
        elif cfg in asserted:
            rep.physics(f"{name}: max |v_cm - exact| / 0.063662", m["vcm_error"], f"<= {tg['vcm']}",
                        m["vcm_error"] <= tg["vcm"])
            rep.physics(f"{name}: period (s)", m["period"], f"10.00 +- {tg['period']}",
                        abs(m["period"] - 10.0) <= tg["period"])
            rep.physics(f"{name}: max |E - 0.0625| / 0.0625", m["energy_error"], f"<= {tg['energy']}",
                        m["energy_error"] <= tg["energy"])
        else:
            print(f"INFO v1_axial_bar: {name}: v_cm error {m['vcm_error']:.4f}, period {m['period']:.4f} s, "
                  f"energy error {m['energy_error']:.4f}")
    if args.fast:
        # The direction of refinement, no measured constant: two configurations again at 50 cells
        # (FLIP, and MLS, whose force comes from the affine matrix instead of the shape gradients).
        for transfer in ("flip", "mls"):
            cfg = (50, "bspline2", transfer, "usl")
            t, v, et = simulate(args, *cfg, tag)
            m50 = measure(t, v, et)
            rep.data[f"50cells_bspline2_{transfer}_usl"] = m50
            e25 = rep.data[f"25cells_bspline2_{transfer}_usl"]["vcm_error"]
            rep.physics(f"bspline2 {transfer.upper()} USL: max |v_cm - exact| / 0.063662 falls with refinement, "
                        "[25, 50 cells]", [e25, m50["vcm_error"]], "50 cells < 25 cells", m50["vcm_error"] < e25)
    # PIC damps: the amplitude of v_cm over the last period and the energy left after 5 periods.
    pic_cells = 25 if args.fast else 50
    t_pic, v_pic, e_pic = simulate(args, pic_cells, "bspline2", "pic", "usl", tag)
    pm = measure(t_pic, v_pic, e_pic)
    pm["energy_left"] = float(e_pic[-1] / E0)
    rep.data[f"{pic_cells}cells_bspline2_pic_usl"] = pm
    rep.physics(f"PIC damps ({pic_cells} cells, bspline2, USL): energy left after 5 periods / E0",
                pm["energy_left"], "< 0.9 (damped)", pm["energy_left"] < 0.9)

    plt = mv.plt()
    fig, ax = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    main_cfg = asserted[0] if args.fast else (50, "bspline2", "flip", "usl")
    shown = [main_cfg, (main_cfg[0], "gimp", "apic", "usl")] if not args.fast else asserted[:2]
    shown.append((main_cfg[0], "bspline2", "mls", "usl"))
    for cfg in shown:
        t, v, et = series[cfg]
        label = "{} cells {} {} {}".format(*cfg)
        ax[0].plot(t, v, label=label)
        ax[1].plot(t, et / E0, label=label)
        ax[2].plot(t, (v - AMP * np.cos(OMEGA * t)) / AMP, label=label)
    ax[0].plot(t, AMP * np.cos(OMEGA * t), "k--", lw=0.8, label="exact (2 v0/pi) cos(omega1 t)")
    tp, vp, ep = t_pic, v_pic, e_pic
    ax[0].plot(tp, vp, ":", label=f"{pic_cells} cells bspline2 PIC usl (damped)")
    ax[1].plot(tp, ep / E0, ":", label=f"{pic_cells} cells bspline2 PIC usl (damped)")
    for y in (-tg["vcm"], tg["vcm"]):
        ax[2].axhline(y, color="k", lw=0.6, ls="--")
    ax[0].set_ylabel("v_cm (m/s)")
    ax[1].set_ylabel("E / 0.0625")
    ax[1].set_ylim(0, 1.05)
    ax[2].set_ylabel("(v_cm - exact) / 0.063662")
    ax[2].set_xlabel("t (s)")
    for a in ax:
        a.legend(loc="lower left", fontsize=8)
    ax[0].set_title("V1 axial vibration of a fixed-free bar (target band dashed in the bottom panel)")
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=110)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""V8 spinning disk: angular momentum of a free neo-Hookean disk spinning at 2 rad/s.

APIC and MLS (with the affine term in L) conserve it to round-off: |L(t)/L(0) - 1| <= 1e-10 over
10 turns in double precision. PIC loses it (the disk spins down): shown and asserted.
FLIP (flip_ratio 1.0 and 0.99, no affine term) loses kinetic energy and angular momentum under the rigid
rotation: the losses after 1 and 10 turns are info lines (they would fail if the code got better),
with regression bounds from the measured losses (they fail if FLIP loses more) and one physics direction:
blending in 1 % PIC loses more kinetic energy in one turn than pure FLIP.
Full: 50 cells (h = 0.02 m), 10 turns. Fast: 25 cells (h = 0.04 m), 10 turns.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
TURNS = 10
T_END = TURNS * np.pi            # omega = 2 rad/s: one turn is pi s
TOL_CONSERVED = 1e-10            # verification/TARGETS.md V8, double precision
PIC_LOSS_MIN = 0.5               # PIC must visibly lose L: |L/L0 - 1| at the end above this
FLIP_RATIOS = (1.0, 0.99)
# Regression bounds on FLIP's losses (1 - KE/KE0, 1 - L/L0), measured with margin (README.md), keyed by
# (flip_ratio, turns): fast h = 0.04 (measured 1.0: 0.1030, 0.0611 after 1 turn; 0.99: 0.2852, 0.1590 after
# 0.1 turn), full h = 0.02 (1.0: 0.0312, 0.0174 after 1 turn; 0.99: 0.1391, 0.0728 after 0.1 turn). flip_ratio
# 0.99 is bounded at 0.1 turn: after one turn it has lost 77-96 % of KE, too close to all for a bound.
FLIP_BOUND = {
    0.04: {(1.0, 1): (0.12, 0.07), (0.99, 0.1): (0.33, 0.185)},
    0.02: {(1.0, 1): (0.036, 0.02), (0.99, 0.1): (0.16, 0.085)},
}


def main():
    args = mv.parse_args(__doc__)
    rep = mv.Report("v8_spinning_disk", args)
    h = 0.04 if args.fast else 0.02
    rep.data.update({"cell_size": h, "turns": TURNS, "end_time": T_END})
    curves = {}
    for transfer in ("apic", "mls", "pic"):
        out = os.path.join(args.results, f"v8_spinning_disk{'_fast' if args.fast else ''}_{transfer}")
        mv.run(args, SCENE, out, sets=[f"simulation.transfer={transfer}", f"grid.cell_size={h}",
                                        f"simulation.end_time={T_END!r}", f"output.every={T_END!r}"])
        e = mv.energy(out)
        t, L = e["time"], e["angular_momentum_z"]
        dev = np.abs(L / L[0] - 1)
        curves[transfer] = (t, dev)
        rep.data[transfer] = {"L0": L[0], "max_rel_dev": dev.max(), "final_rel_change": L[-1] / L[0] - 1,
                              "ke0": e["kinetic_energy"][0], "ke_end": e["kinetic_energy"][-1]}
        if transfer in ("apic", "mls"):
            rep.physics(f"{transfer}: max |L(t)/L(0) - 1| over {TURNS} turns", float(dev.max()),
                        f"<= {TOL_CONSERVED:g}", dev.max() <= TOL_CONSERVED)
        else:  # a property of PIC's transfer (it filters the spin), and the control that the measure sees a loss
            rep.physics(f"pic loses L: |L(end)/L(0) - 1| after {TURNS} turns", float(dev[-1]),
                        f">= {PIC_LOSS_MIN:g} (shown, not conserved)", dev[-1] >= PIC_LOSS_MIN)
    # FLIP without the affine term: the rigid rotation loses kinetic energy and angular momentum.
    ke_one_turn = {}
    for ratio in FLIP_RATIOS:
        key = f"flip{ratio:g}"
        out = os.path.join(args.results, f"v8_spinning_disk{'_fast' if args.fast else ''}_{key}")
        mv.run(args, SCENE, out, sets=["simulation.transfer=flip", f"simulation.flip_ratio={ratio!r}",
                                        f"grid.cell_size={h}", f"simulation.end_time={T_END!r}",
                                        f"output.every={T_END!r}"])
        e = mv.energy(out)
        t, L, ke = e["time"], e["angular_momentum_z"], e["kinetic_energy"]
        curves[key] = (t, np.abs(L / L[0] - 1))
        loss = {}
        for turns in (0.1, 1, TURNS):
            i = int(np.argmin(np.abs(t - turns * np.pi)))
            assert abs(t[i] - turns * np.pi) < 1e-6, f"no energy row at {turns} turns"
            loss[turns] = (float(1 - ke[i] / ke[0]), float(1 - L[i] / L[0]))
        ke_one_turn[ratio] = loss[1][0]
        rep.data[key] = {"L0": L[0], "ke0": ke[0], "ke_end": ke[-1], "max_rel_dev": float(np.abs(L / L[0] - 1).max()),
                         "loss_ke_L": {str(k): v for k, v in loss.items()}}
        why = "FLIP keeps no affine velocity" + (" and its 1 % PIC share filters the spin at every step"
                                                 if ratio < 1 else "") + " (a known loss, shown)"
        for turns in (1, TURNS):  # info: a check that would fail if FLIP got better
            when = f"after {turns:g} turn{'' if turns == 1 else 's'}"
            rep.info(f"flip_ratio {ratio:g}: kinetic energy lost {when}, 1 - KE/KE0", round(loss[turns][0], 4),
                     "0 (a rigid rotation keeps it)", holds=loss[turns][0] <= 1e-6,
                     why=why)
            rep.info(f"flip_ratio {ratio:g}: angular momentum lost {when}, 1 - L/L0", round(loss[turns][1], 4),
                     "0 (conserved)", holds=abs(loss[turns][1]) <= 1e-10,
                     why=why)
        for (r, turns), (ke_max, l_max) in FLIP_BOUND[h].items():
            if r != ratio:
                continue
            when = f"after {turns:g} turn{'' if turns == 1 else 's'}"
            rep.regression(f"flip_ratio {ratio:g}: 1 - KE/KE0 {when}", round(loss[turns][0], 4),
                           f"<= {ke_max:g}", loss[turns][0] <= ke_max)
            rep.regression(f"flip_ratio {ratio:g}: 1 - L/L0 {when}", round(loss[turns][1], 4),
                           f"<= {l_max:g}", loss[turns][1] <= l_max)
    # The PIC share is dissipative: the blend loses more than pure FLIP (the direction of an effect; fails
    # if flip_ratio were ignored).
    rep.physics("flip_ratio 0.99 loses more kinetic energy in one turn than flip_ratio 1.0",
                [round(ke_one_turn[0.99], 4), round(ke_one_turn[1.0], 4)], "0.99 > 1.0",
                ke_one_turn[0.99] > ke_one_turn[1.0])
    # L(0) against the exact I omega of the seeded particles is not a target (seeding), but recorded.
    rep.data["L_exact_disk"] = 0.5 * 1000.0 * np.pi * 0.2**4 * 2.0
    plt = mv.plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, (t, dev) in curves.items():
        ax.semilogy(t / np.pi, np.maximum(dev, 1e-17), label=k.upper().replace("FLIP", "FLIP "))
    ax.axhline(TOL_CONSERVED, color="k", ls="--", lw=0.8, label="target 1e-10")
    ax.set_xlabel("turns")
    ax.set_ylabel("|L(t)/L(0) - 1|")
    ax.set_title(f"V8 spinning disk, bspline2, h = {h} m")
    ax.legend()
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

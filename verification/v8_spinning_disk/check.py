#!/usr/bin/env python3
"""V8 spinning disk: angular momentum of a free neo-Hookean disk spinning at 2 rad/s.

APIC and MLS (with the affine term in L) conserve it to round-off: |L(t)/L(0) - 1| <= 1e-10 over
10 turns in double precision. PIC loses it (the disk spins down): shown and asserted.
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
    # L(0) against the exact I omega of the seeded particles is not a target (seeding), but recorded.
    rep.data["L_exact_disk"] = 0.5 * 1000.0 * np.pi * 0.2**4 * 2.0
    plt = mv.plt()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, (t, dev) in curves.items():
        ax.semilogy(t / np.pi, np.maximum(dev, 1e-17), label=k.upper())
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

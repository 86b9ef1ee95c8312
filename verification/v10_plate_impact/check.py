#!/usr/bin/env python3
"""V10 symmetric copper plate impact at 1 km/s: the shocked state against Rankine-Hugoniot (1D).

Two copper bars (rho0 = 8930, Mie-Gruneisen c0 = 3940 m/s, s = 1.489, Gamma0 = 2.02, negligible
strength) meet at +-500 m/s. The linear Hugoniot U_s = c0 + s u_p and the jump conditions give the
state behind each shock: u_p = 500 m/s (the copper at rest), U_s = 4684.5 m/s, p = rho0 U_s u_p =
20.92 GPa, J = 1 - u_p / U_s = 0.89327, E = p (1 - J) / 2 = 1.117 GJ/m^3 (the Hugoniot energy).
verification/TARGETS.md (issue 24): particle velocity, shock speed and pressure within 2 %; the
shock width in cells reported for both viscosity coefficient sets.

Asserted (README.md): the plateau pressure, J, internal energy and velocity behind the shock;
the shock speed from the front's positions at two times; the total energy conserved; both
shocks alike (symmetry). Width (10-90 % of the velocity jump, in cells) recorded and bounded.
Fast: h = 0.1 mm, coefficients 0.2 / 2.0. Full: h = 0.05 and 0.025 mm with 0.2 / 2.0 and
0.06 / 1.5, and a run without viscosity (info: its ringing).
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "lib"))
import materia_verify as mv  # noqa: E402

CASE = "v10_plate_impact"
SCENE = os.path.join(HERE, "scene.toml")

RHO0, C0, S, G0 = 8930.0, 3940.0, 1.489, 2.02
UP = 500.0
US = C0 + S * UP                      # 4684.5 m/s
P_RH = RHO0 * US * UP                 # 20.92 GPa
J_RH = 1 - UP / US                    # 0.89327
E_RH = 0.5 * P_RH * (1 - J_RH)        # J/m^3 of reference volume
T1, T2 = 8.0e-7, 1.6e-6               # s: frames where the fronts are located
TOL = 0.02                            # the 2 %
TARGETS = {"p": TOL, "us": TOL, "up": TOL, "J": TOL, "E": 0.05, "energy": 0.02, "symmetry": 1e-9,
           "width_max": 8.0}
SETS = {"A": (0.2, 2.0), "B": (0.06, 1.5)}   # Uintah/NairnMPM defaults; LS-DYNA/MPM3D defaults
FULL = {"h": [5e-5, 2.5e-5], "sets": ["A", "B"], "none": True}
FAST = {"h": [1e-4], "sets": ["A"], "none": False}


def front(x, v, side):
    """Current position of the shock on one side: where v crosses half its jump (linear interpolation),
    searched outward from the impact plane."""
    order = np.argsort(x)
    x, v = x[order], v[order]
    if side > 0:
        sel = x > 0
        target = -UP / 2
        xs, vs = x[sel], v[sel]
        i = np.argmax(vs < target)  # first particle (from the plane outward) moving faster than -u_p/2
    else:
        sel = x < 0
        target = UP / 2
        xs, vs = x[sel][::-1], v[sel][::-1]
        i = np.argmax(vs > target)
    a, b = i - 1, i
    return float(xs[a] + (target - vs[a]) * (xs[b] - xs[a]) / (vs[b] - vs[a]))


def width(x, v, side):
    """Distance (m) over which v goes from 10 % to 90 % of its jump at the right (side > 0) shock."""
    sel = x > 0 if side > 0 else x < 0
    xs, vs = x[sel], np.abs(v[sel])
    order = np.argsort(np.abs(xs))
    xs, vs = np.abs(xs[order]), vs[order]
    lo = xs[np.argmax(vs > 0.1 * UP)]
    hi = xs[np.argmax(vs > 0.9 * UP)]
    return float(hi - lo)


def measure(out, h):
    m = {}
    for t in (T1, T2):
        pts, f = mv.frame_at(out, t)
        x, v = pts[:, 0], f["velocity"][:, 0]
        xr, xl = front(x, v, +1), front(x, v, -1)
        m[t] = {"x_right": xr, "x_left": xl, "width_right": width(x, v, +1), "width_left": width(x, v, -1)}
        if t == T2:
            # The plateau: away from the impact plane (its start-up heating) and from the fronts.
            inner = (np.abs(x) > 10 * h) & (np.abs(x) < min(-xl, xr) - 8 * h)
            m["plateau"] = {"p": float(np.mean(f["pressure"][inner])), "J": float(np.mean(f["J"][inner])),
                            "E": float(np.mean(f["internal_energy"][inner])), "v": float(np.mean(np.abs(v[inner]))),
                            "p_spread": float(np.ptp(f["pressure"][inner]) / P_RH), "n": int(inner.sum())}
            ahead = np.abs(x) > max(-xl, xr) + 8 * h
            m["upstream_v"] = float(np.mean(np.abs(v[ahead])))
            # Ringing: the largest pressure behind the right front over the plateau value.
            m["overshoot"] = float(np.max(f["pressure"][(x > 0)]) / P_RH - 1)
    # Lab speed of the fronts (the shocked copper is at rest); U_s is relative to the upstream copper.
    lab = ((m[T2]["x_right"] - m[T1]["x_right"]) + (m[T1]["x_left"] - m[T2]["x_left"])) / 2 / (T2 - T1)
    m["us"] = lab + m["upstream_v"]
    m["symmetry"] = abs(m[T2]["x_right"] + m[T2]["x_left"]) / m[T2]["x_right"]
    e = mv.energy(out)
    m["energy"] = float(np.abs(e["total_energy"] / e["total_energy"][0] - 1).max())
    m["dissipated"] = float(e["dissipated_energy"][-1] / e["total_energy"][0])
    return m


def run(args, h, coeffs):
    name = f"h{h * 1e3:g}mm_" + ("none" if coeffs is None else f"{coeffs[0]:g}_{coeffs[1]:g}")
    out = os.path.join(args.results, f"{CASE}{'_fast' if args.fast else ''}_{name}")
    sets = [f"grid.cell_size={h}"]
    if coeffs is None:
        sets.append("material.copper.viscosity.linear=0")
        sets.append("material.copper.viscosity.quadratic=0")
    else:
        sets += [f"material.copper.viscosity.linear={coeffs[0]}", f"material.copper.viscosity.quadratic={coeffs[1]}"]
    mv.run(args, SCENE, out, sets=sets)
    return measure(out, h)


def main():
    args = mv.parse_args(__doc__.split("\n")[0])
    rep = mv.Report(CASE, args)
    cfg = FAST if args.fast else FULL
    rep.info("Rankine-Hugoniot state (u_p m/s, U_s m/s, p GPa, J, E GJ/m^3)",
             [UP, US, round(P_RH / 1e9, 4), round(J_RH, 5), round(E_RH / 1e9, 4)])
    results = {}
    for key in cfg["sets"]:
        for h in cfg["h"]:
            m = run(args, h, SETS[key])
            results[f"{key}_{h}"] = m
            pl = m["plateau"]
            tag = f"h = {h * 1e3:g} mm, q {SETS[key][0]:g} / {SETS[key][1]:g}"
            rep.physics(f"{tag}: plateau pressure / rho0 U_s u_p ({P_RH / 1e9:.3f} GPa)", round(pl["p"] / P_RH, 5),
                        f"1 +- {TARGETS['p']}", abs(pl["p"] / P_RH - 1) <= TARGETS["p"])
            rep.physics(f"{tag}: shock speed U_s / {US} m/s (fronts at {T1 * 1e6:g} and {T2 * 1e6:g} us)",
                        round(m["us"] / US, 5), f"1 +- {TARGETS['us']}", abs(m["us"] / US - 1) <= TARGETS["us"])
            rep.physics(f"{tag}: particle velocity jump / u_p (upstream |v| - plateau |v|)",
                        round((m["upstream_v"] - pl["v"]) / UP, 5), f"1 +- {TARGETS['up']}",
                        abs((m["upstream_v"] - pl["v"]) / UP - 1) <= TARGETS["up"])
            rep.physics(f"{tag}: plateau J / (1 - u_p/U_s) = {J_RH:.5f}", round(pl["J"] / J_RH, 5),
                        f"1 +- {TARGETS['J']}", abs(pl["J"] / J_RH - 1) <= TARGETS["J"])
            rep.physics(f"{tag}: plateau internal energy / the Hugoniot's p (1 - J) / 2 (the viscosity heats)",
                        round(pl["E"] / E_RH, 4), f"1 +- {TARGETS['E']}", abs(pl["E"] / E_RH - 1) <= TARGETS["E"])
            rep.physics(f"{tag}: total energy, max |E(t)/E0 - 1|", m["energy"], f"<= {TARGETS['energy']}",
                        m["energy"] <= TARGETS["energy"])
            rep.physics(f"{tag}: the two shocks mirror each other, |x_r + x_l| / x_r", m["symmetry"],
                        f"<= {TARGETS['symmetry']}", m["symmetry"] <= TARGETS["symmetry"])
            w = m[T2]["width_right"] / h
            rep.physics(f"{tag}: shock width (10-90 % of the velocity jump) in cells at {T2 * 1e6:g} us", round(w, 2),
                        f"<= {TARGETS['width_max']}", w <= TARGETS["width_max"])
            rep.info(f"{tag}: plateau spread (max - min) / p_RH over {pl['n']} particles; peak behind the front / "
                     "p_RH - 1", [round(pl["p_spread"], 4), round(m["overshoot"], 4)])
    if cfg["none"]:
        h = cfg["h"][0]
        m = run(args, h, None)
        results[f"none_{h}"] = m
        rep.info(f"h = {h * 1e3:g} mm, no viscosity: plateau p / p_RH, U_s / {US}, overshoot, width in cells",
                 [round(m["plateau"]["p"] / P_RH, 4), round(m["us"] / US, 4), round(m["overshoot"], 4),
                  round(m[T2]["width_right"] / h, 2)], why="the ringing the viscosity removes")
    if len(cfg["h"]) > 1 and "A" in cfg["sets"]:
        ws = [results[f"A_{h}"][T2]["width_right"] / h for h in cfg["h"]]
        rep.info("width in cells at each h, q 0.2 / 2.0 (a viscosity scaled with h keeps it constant)",
                 [round(w, 2) for w in ws])
    rep.data = {k: {kk: vv for kk, vv in v.items() if not isinstance(kk, float)} for k, v in results.items()}

    p = mv.plt()
    fig, ax = p.subplots(1, 2, figsize=(12, 4.5))
    for key in cfg["sets"]:
        h = cfg["h"][0]
        out = os.path.join(args.results, f"{CASE}{'_fast' if args.fast else ''}_h{h * 1e3:g}mm_"
                           f"{SETS[key][0]:g}_{SETS[key][1]:g}")
        pts, f = mv.frame_at(out, T2)
        o = np.argsort(pts[:, 0])
        ax[0].plot(pts[o, 0] * 1e3, f["pressure"][o] / 1e9, label=f"q {SETS[key][0]:g} / {SETS[key][1]:g}")
        ax[1].plot(pts[o, 0] * 1e3, f["velocity"][o, 0], label=f"q {SETS[key][0]:g} / {SETS[key][1]:g}")
    ax[0].axhline(P_RH / 1e9, color="k", ls="--", label="Rankine-Hugoniot")
    ax[0].set_ylabel("pressure (GPa)")
    ax[1].set_ylabel("velocity (m/s)")
    for a in ax:
        a.set_xlabel("x (mm)")
        a.legend()
    fig.suptitle(f"V10 copper plate impact at 1 km/s, t = {T2 * 1e6:g} us, h = {cfg['h'][0] * 1e3:g} mm")
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

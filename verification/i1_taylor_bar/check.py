#!/usr/bin/env python3
"""I1 Taylor bar: Wilkins-Guinan copper onto a rigid frictionless wall at 227 m/s (3D quarter model).

L0 = 32.4 mm, R0 = 3.2 mm, rho = 8930, E = 117 GPa, nu = 0.35, J2 with sigma_y = 400 MPa and
linear hardening H = 100 MPa (model = "solid": linear EOS + j2). Reference at 80 us (Simo 1992;
Zienkiewicz et al. 1998; Foulk 2021; verification/TARGETS.md I1): impact-face radius
7.17 +- 0.15 mm, length 21.45 +- 0.25 mm, energy balance closed within 1 %.

Asserted at every resolution (README.md gives the measures and the numbers):
  the impact-face radius (area-equivalent radius of the particles seeded on the wall) and the
  length (highest point of the particles' deformed domains) at 80 us within the reference bands;
  the energy balance max |E_total(t) / E0 - 1| <= 1 %; the rod at rest by 80 us (KE < 2 % of KE0);
  E0 = the seeded rod's kinetic energy; mass constant.
Fast: h = 0.8 mm (4 cells across R0) with the slip floor and the contact-face floor, with
regression bounds. Full: h = 0.4, 0.3 and 0.24 mm (8, 10.7 and 13.3 cells across R0), the
differences between resolutions (the convergence), and the contact-face floor at 0.4 mm.
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "lib"))
import materia_verify as mv  # noqa: E402

CASE = "i1_taylor_bar"
SCENE = os.path.join(HERE, "scene.toml")

# The case's data (not read back from the scene: a scene that drifts from them fails the checks).
RHO, L0, R0, V0 = 8930.0, 0.0324, 0.0032, 227.0
T_END = 8.0e-5
REF_R, TOL_R = 7.17e-3, 0.15e-3          # m, impact-face radius at 80 us
REF_L, TOL_L = 21.45e-3, 0.25e-3         # m, length at 80 us
BALANCE = 0.01                           # max |E_total / E0 - 1|
AT_REST = 0.02                           # KE(80 us) / KE0

FULL = {"h": [0.0004, 0.0003, 0.00024], "contact_h": 0.0004}
FAST = {"h": [0.0008], "contact_h": 0.0008}
# Regression bounds at the fast h = 0.8 mm: the values measured on 25 Dec 2026 (README.md) +- the
# tolerance given.
REGRESSION = {0.0008: {"R": (7.113e-3, 0.02e-3), "L": (21.476e-3, 0.02e-3)}}
REGRESSION_CONTACT = {0.0008: {"R": (7.019e-3, 0.02e-3), "L": (21.719e-3, 0.02e-3)}}


def measure(out, h):
    """Radius, length and their histories from the particle frames of a run at cell size h."""
    l0 = h / 2  # particle spacing at 2 particles per cell
    hist = []
    for t, path in mv.frames(out):
        pts, f = mv.read_vtu(path)
        x0 = pts - f["displacement"]
        F = f["deformation_gradient"].reshape(-1, 3, 3)
        J = np.linalg.det(F)
        # Impact-face radius: the particles seeded in the layer on the wall keep their bottom faces
        # on it; each face, l0 x l0 at seeding, has the area J |F^-T e_z| l0^2 now (Nanson). The
        # quarter's area A gives the radius sqrt(4 A / pi), which does not see the lattice's facets.
        bottom = x0[:, 2] < l0
        nz = J[bottom][:, None] * np.linalg.inv(F[bottom])[:, 2, :]
        area = float(np.linalg.norm(nz, axis=1).sum() * l0 * l0)
        r_area = math.sqrt(4 * area / math.pi)
        # The deformed particle box's half-extent along a unit vector e: (l0/2) sum_j |(F^T e)_j|.
        r = np.hypot(pts[:, 0], pts[:, 1])
        er = np.zeros_like(pts)
        er[:, 0], er[:, 1] = pts[:, 0] / np.maximum(r, 1e-30), pts[:, 1] / np.maximum(r, 1e-30)
        half_r = 0.5 * l0 * np.abs(np.einsum("pji,pj->pi", F, er)).sum(axis=1)
        half_z = 0.5 * l0 * np.abs(F[:, 2, :]).sum(axis=1)
        hist.append({"t": t, "r_area": r_area, "r_envelope": float((r + half_r).max()), "r_centres": float(r.max()),
                     "length": float((pts[:, 2] + half_z).max()), "z_min": float((pts[:, 2] - half_z).min()),
                     "eps_p_max": float(f["plastic_strain"].max())})
    e = mv.energy(out)
    e0 = e["total_energy"][0]
    return {"hist": hist, "end": hist[-1], "e0": float(e0), "ke0": float(e["kinetic_energy"][0]),
            "balance": float(np.abs(e["total_energy"] / e0 - 1).max()),
            "ke_end": float(e["kinetic_energy"][-1] / e["kinetic_energy"][0]),
            "wp_end": float(e["dissipated_energy"][-1] / e0),
            "mass_drift": float(np.abs(e["mass"] / e["mass"][0] - 1).max()), "mass": float(e["mass"][0]),
            "t_end": float(e["time"][-1])}


def run(args, name, h, sets=()):
    out = os.path.join(args.results, f"{CASE}{'_fast' if args.fast else ''}_{name}")
    mv.run(args, SCENE, out, sets=[f"grid.cell_size={h}"] + list(sets))
    return measure(out, h)


def assert_run(rep, label, m, bands=True):
    """The targets of one run; bands=False records the reference bands as info lines (a run coarser
    than the 8 cells across R0 that verification/TARGETS.md states them for)."""
    end = m["end"]
    for what, got, ref, tol in (("impact-face radius at 80 us (mm), area of the seeded bottom layer", end["r_area"],
                                 REF_R, TOL_R), ("length at 80 us (mm)", end["length"], REF_L, TOL_L)):
        band = f"{ref * 1e3} +- {tol * 1e3}"
        if bands:
            rep.physics(f"{label}: {what}", round(got * 1e3, 4), band, abs(got - ref) <= tol)
        else:
            rep.info(f"{label}: {what}", round(got * 1e3, 4), band, abs(got - ref) <= tol,
                     why="the band is stated for >= 8 cells across R0; this run has 4")
    rep.physics(f"{label}: energy balance max |E_total / E0 - 1|", m["balance"], f"<= {BALANCE}",
                m["balance"] <= BALANCE)
    rep.physics(f"{label}: kinetic energy at 80 us / KE0 (the rod has stopped)", round(m["ke_end"], 5),
                f"< {AT_REST}", m["ke_end"] < AT_REST)
    rep.physics(f"{label}: mass drift", m["mass_drift"], "<= 1e-12", m["mass_drift"] <= 1e-12)
    rep.info(f"{label}: radius from the particles' deformed domains (max over all; the lattice's facets "
             f"count) / from their centres (mm)", [round(end["r_envelope"] * 1e3, 3), round(end["r_centres"] * 1e3, 3)])
    rep.info(f"{label}: plastic work at 80 us / E0; largest plastic strain", [round(m["wp_end"], 4),
                                                                              round(end["eps_p_max"], 3)])
    rep.info(f"{label}: seeded area-equivalent radius at t = 0 (mm; R0 = 3.2) and mass / exact quarter rod",
             [round(m["hist"][0]["r_area"] * 1e3, 4), round(m["mass"] / (RHO * math.pi * R0**2 * L0 / 4), 5)])


def assert_regression(rep, label, m, bounds):
    """The radius and length at 80 us against bounds {"R": (value, tol), "L": (value, tol)} (m)."""
    for key, name in (("R", "r_area"), ("L", "length")):
        want, tol = bounds[key]
        got = m["end"][name]
        rep.regression(f"{label}: {key} at 80 us (mm; measured - not a physics target)", round(got * 1e3, 4),
                       f"{want * 1e3} +- {tol * 1e3}", abs(got - want) <= tol)


def main():
    args = mv.parse_args(__doc__.split("\n")[0])
    rep = mv.Report(CASE, args)
    cfg = FAST if args.fast else FULL
    runs = {}
    for h in cfg["h"]:
        m = run(args, f"h{h * 1e3:g}mm", h)
        runs[h] = m
        ke_exact = 0.5 * m["mass"] * V0**2
        rep.physics(f"h = {h * 1e3:g} mm: KE0 = 1/2 m V0^2 of the seeded rod", m["ke0"], ke_exact,
                    abs(m["ke0"] / ke_exact - 1) < 1e-12)
        assert_run(rep, f"h = {h * 1e3:g} mm (R0/h = {R0 / h:.1f}), slip floor", m)
        if h in REGRESSION:
            assert_regression(rep, f"h = {h * 1e3:g} mm", m, REGRESSION[h])
    if len(cfg["h"]) > 1:
        hs = cfg["h"]
        for name in ("r_area", "length"):
            vals = [runs[h]["end"][name] * 1e3 for h in hs]
            rep.info(f"convergence of {name} (mm) at h = {[h * 1e3 for h in hs]} mm", [round(v, 4) for v in vals],
                     why="differences between resolutions: " + ", ".join(f"{b - a:+.4f}" for a, b in zip(vals, vals[1:])))
    hc = cfg["contact_h"]
    mc = run(args, f"contact_h{hc * 1e3:g}mm", hc, sets=['grid.boundary.z_min="contact"'])
    assert_run(rep, f"h = {hc * 1e3:g} mm, one-sided contact floor", mc, bands=R0 / hc >= 8)
    if hc in REGRESSION_CONTACT:
        assert_regression(rep, f"h = {hc * 1e3:g} mm, contact floor", mc, REGRESSION_CONTACT[hc])
    rep.info(f"h = {hc * 1e3:g} mm, contact floor: deepest point below the wall (mm)",
             round(min(x["z_min"] for x in mc["hist"]) * 1e3, 4))
    rep.data = {"runs": {str(h): runs[h] for h in runs}, "contact": mc}

    p = mv.plt()
    fig, ax = p.subplots(1, 2, figsize=(12, 4.5))
    for h, m in list(runs.items()) + [("contact floor", mc)]:
        t = [x["t"] * 1e6 for x in m["hist"]]
        lab = f"h = {h * 1e3:g} mm" if not isinstance(h, str) else f"{h}, h = {hc * 1e3:g} mm"
        ax[0].plot(t, [x["r_area"] * 1e3 for x in m["hist"]], "o-", label=lab)
        ax[1].plot(t, [x["length"] * 1e3 for x in m["hist"]], "o-", label=lab)
    for a, ref, tol, what in ((ax[0], REF_R, TOL_R, "impact-face radius (mm)"), (ax[1], REF_L, TOL_L, "length (mm)")):
        a.errorbar([T_END * 1e6], [ref * 1e3], yerr=[tol * 1e3], fmt="ks", capsize=4, label="reference at 80 us")
        a.set_xlabel("t (us)")
        a.set_ylabel(what)
        a.legend()
    fig.suptitle("I1 Taylor bar (3D quarter model)")
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""V9 energy balance of a 3D elastoplastic block impact (model = "solid": linear EOS + J2).

Two identical aluminium blocks (16 x 12 x 12 mm, rho = 2700, K = 70 GPa, G = 26 GPa,
sigma_y = 300 MPa, H = 1 GPa) in ONE velocity field hit each other at +-100 m/s on the plane x = 0.
No wall, no gravity: kinetic + strain + dissipated (= plastic work W_p) must stay at KE0 = 62.208 J.

Asserted (README.md gives each target, measured or physical):
  main run (FLIP, flip_ratio = 1, MUSL): KE0; the balance max |E/KE0 - 1|; W_p the dominant sink;
    the balance no worse than the elastic run's (plastic work = the mechanical energy lost); W_p
    equal to sum V0 (sigma_y eps_p + H eps_p^2 / 2) from the plastic_strain field; every particle
    inside the yield surface q <= sigma_y + H eps_p; W_p never decreasing; at t = 1 us (a run that
    stops there) plastic strain only within reach of the elastic precursor and everywhere near the
    impact plane;
  elastic run (yield_stress = 1e30): dissipated energy and plastic_strain exactly 0;
  moving frame (+150 / -50 m/s): momentum conserved to round-off, the same W_p (Galilean invariance);
  Green-Naghdi rate: the same balance and W_p;
  APIC + USL refined at fixed particles per cell: the energy it loses falls with h;
  column (the 1D check): two bars between slip walls (uniaxial strain, APIC): plastic-wave stress,
    precursor stress and velocity and the plastic-work rate against the two-wave shock solution.
Full: main runs at h = 1 mm; refinement h = 2, 4/3, 1 mm; column h = 0.5 and 0.25 mm.
Fast: main runs at h = 2 mm; refinement h = 2, 4/3 mm; column h = 0.5 mm.
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "lib"))
import materia_verify as mv  # noqa: E402

CASE = "v9_elastoplastic_impact"
SCENE = os.path.join(HERE, "scene.toml")
COLUMN = os.path.join(HERE, "column.toml")

# The case's material and geometry (the expectations: NOT read back from the scene, so a scene that
# drifts from them fails the checks that depend on them).
RHO, K, G, SY, H = 2700.0, 70e9, 26e9, 300e6, 1e9
V = 100.0                                  # m/s, each block
L, W = 0.016, 0.012                        # m, block length along x and width
M_BLOCK = RHO * L * W * W                  # 6.2208e-3 kg
KE0_EXACT = 2 * 0.5 * M_BLOCK * V**2       # 62.208 J
C_L = math.sqrt((K + 4 * G / 3) / RHO)     # 6226 m/s, elastic longitudinal wave speed
T_EARLY = 1.0e-6                           # s, the frame where the plastic zone is looked at
V_MOVING = (150.0, -50.0)                  # the same impact seen from a frame moving at -50 m/s

# Column (uniaxial strain).
L_COL = 0.064                              # m, each bar
T_COL = 1.0e-5                             # s, frame compared; the rear release returns at 10.24 us
SLOPE_WINDOW = (4.0e-6, 1.0e-5)            # s, where dW_p/dt is measured

FULL = {"h": 0.001, "refine": [0.002, 0.004 / 3, 0.001], "column": [0.0005, 0.00025]}
FAST = {"h": 0.002, "refine": [0.002, 0.004 / 3], "column": [0.0005]}
TARGETS = {
    "ke0_rel": 1e-9,            # seeded volume = box volume (the boxes are whole cells)
    "balance": 0.03,            # max |E/KE0 - 1|, FLIP (V7's target); measured 1.5 % (2 mm), 1.0 % (1 mm)
    "wp_min": 0.85,             # W_p(20 us) / KE0; physics: >~ 0.9 (README); measured 0.90 / 0.94
    "balance_vs_elastic": 0.005,  # max|r_plastic| <= max|r_elastic| + this
    "reconstruct": 0.02,        # |sum V0 (sy ep + H ep^2/2) / W_p - 1|; the J factor bounds it; measured 0.3 %
    "yield_surface": 1e-12,     # max q / (sy + H ep) - 1; radial return: round-off
    "stencil_cells": 1.5,       # bspline2 reach (cells) added to the precursor front c_L t
    "momentum": 1e-10,          # max |P - P0| / P0, moving frame; measured 4e-14 (2 mm), 1.1e-12 (1 mm)
    "galilean": 0.01,           # |W_p(moving) / W_p - 1|; measured 3.2e-3 (2 mm), 9e-4 (1 mm)
    "gn": 0.01,                 # |W_p(GN) / W_p(Jaumann) - 1|; measured 2e-6
    "apic_order_min": 0.5,      # observed order of the APIC energy loss; measured 0.89-0.90
    "col_sigma2": 0.02,         # plastic-wave stress; measured 0.5 % (0.5 mm), 0.3 % (0.25 mm)
    "col_sigma_hel": 0.05,      # precursor stress; measured +2.8 % / +2.3 % (overshoot at the elastic shock)
    "col_u1": 0.05,             # precursor particle velocity; measured 2 %
    "col_rate": 0.08,           # dW_p/dt vs 2 A U2 w_p; measured +2.9 % / +2.1 %
}


# ---------------------------------------------------------------------------------------------
# The 1D (uniaxial strain) two-wave solution of this model, finite strain, shocks.
# Uniaxial strain: F = diag(J, 1, 1), D_xx = dJ/dt / J, so with Jaumann (no spin) the deviator is
# s_xx = 4G/3 ln J while elastic; J2 yields at q = 3/2 |s_xx| = sigma_y, i.e. ln J_H = -sigma_y/(2G)
# (the Hugoniot elastic limit, small strain: sigma_HEL = (K + 4G/3) sigma_y / (2G)
# = (1 - nu) / (1 - 2 nu) sigma_y); beyond it s_xx = -2/3 (sigma_y + H eps_p) with
# d eps_p = 2G / (3G + H) |d ln J|. The first Piola stress P_xx = J sigma_xx F_xx^-1 = sigma_xx,
# sigma_xx = -p + s_xx with p = -K ln(J) / J. Both branches are convex in compression, so each
# wave is a shock; the Lagrangian jump conditions [P] = rho0 U^2 [F], [u] = U |[F]| give the
# precursor (1 -> J_H) and the plastic wave (J_H -> J_2), and by symmetry the interface is at rest:
# u_1 + u_2 = v. Plastic work per reference volume behind the plastic wave:
# w_p = int J (sigma_y + H eps_p) d eps_p (what the model books: V0 J q d eps_p), generated at
# 2 A U_2 w_p by the two bars until the reflected precursor meets the plastic wave.
# ---------------------------------------------------------------------------------------------
def p_xx(J):
    lj, lh = math.log(J), -SY / (2 * G)
    s = 4 * G / 3 * lj if lj >= lh else -2.0 / 3.0 * (SY + H * 2 * G / (3 * G + H) * (lh - lj))
    return K * lj / J + s


def two_wave(v):
    jh = math.exp(-SY / (2 * G))
    ph = p_xx(jh)
    u1_speed = math.sqrt(ph / (RHO * (jh - 1)))
    u1 = u1_speed * (1 - jh)

    def speed2(j2):
        return math.sqrt((p_xx(j2) - ph) / (RHO * (j2 - jh)))

    lo, hi = 0.8, jh - 1e-12          # u1 + U2 (jh - j2) - v changes sign in between
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if u1 + speed2(mid) * (jh - mid) - v > 0:
            lo = mid
        else:
            hi = mid
    j2 = 0.5 * (lo + hi)
    u2_speed = speed2(j2)
    js = np.linspace(jh, j2, 20001)
    ep = 2 * G / (3 * G + H) * (math.log(jh) - np.log(js))
    f = js * (SY + H * ep)
    wp = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(ep)))
    return {"J_hel": jh, "P_hel": ph, "U1": u1_speed, "u1": u1, "J2": j2, "P2": p_xx(j2), "U2": u2_speed,
            "eps_p2": float(ep[-1]), "w_p": wp, "rate_per_area": 2 * u2_speed * wp,
            "P_hel_small_strain": -(K + 4 * G / 3) * SY / (2 * G)}


# ---------------------------------------------------------------------------------------------
def run_block(args, tag, name, h, sets=(), frames=False):
    out = os.path.join(args.results, f"{CASE}{tag}_{name}")
    s = [f"grid.cell_size={h}"] + list(sets)
    if not frames:
        s.append("output.every=0")
    mv.run(args, SCENE, out, sets=s)
    return out


def energy_summary(out, ke_rel=None):
    e = mv.energy(out)
    ke0 = e["kinetic_energy"][0]
    ref = ke0 if ke_rel is None else ke_rel
    mech = e["kinetic_energy"] + e["strain_energy"]
    wp = e["dissipated_energy"]
    return {"series": e, "ke0": ke0,
            "balance_dev": float(np.abs(e["total_energy"] - e["total_energy"][0]).max() / ref),
            "balance_end": float((e["total_energy"][-1] - e["total_energy"][0]) / ref),
            "loss_end": float(1 - e["total_energy"][-1] / e["total_energy"][0]),
            "residual_max": float(np.abs(ke0 - mech - wp).max() / ref),
            "wp_end": float(wp[-1]), "wp_end_rel": float(wp[-1] / ref),
            "mech_end_rel": float(mech[-1] / ref),
            "dwp_min": float(np.diff(wp).min()) if len(wp) > 1 else 0.0}


def ratio(a, b):
    """a / b, NaN (a failed check) where b is 0."""
    return a / b if b != 0 else float("nan")


def von_mises(stress9):
    s = stress9.reshape(-1, 3, 3)
    d = s - (np.trace(s, axis1=1, axis2=2) / 3)[:, None, None] * np.eye(3)
    return np.sqrt(1.5 * np.einsum("pij,pij->p", d, d))


def frame_checks(out, h):
    """Yield surface and plastic-work reconstruction over the frames (every 2 us)."""
    e = mv.energy(out)
    ke0 = e["kinetic_energy"][0]
    res = {"yield_excess": -np.inf, "reconstruct_dev": 0.0, "on_surface_max": 0.0, "recon": []}
    for t, path in mv.frames(out)[1:]:
        pts, f = mv.read_vtu(path)
        ep = f["plastic_strain"]
        q = von_mises(f["stress"])
        qy = q / (SY + H * ep)
        res["yield_excess"] = max(res["yield_excess"], float(qy.max() - 1))
        res["on_surface_max"] = max(res["on_surface_max"], float(np.mean(np.abs(qy - 1) < 1e-9)))
        wp = float(e["dissipated_energy"][np.argmin(np.abs(e["time"] - t))])
        rec = float(np.sum(f["mass"] / RHO * (SY * ep + H * ep**2 / 2)))
        if wp > 0.01 * ke0:
            res["reconstruct_dev"] = max(res["reconstruct_dev"], abs(rec / wp - 1))
        res["recon"].append((t, wp, rec))
    return res


def early_zone(out, h):
    """The plastic zone at T_EARLY (the last frame of a run that stops there)."""
    pts, f = mv.frame_at(out, T_EARLY)
    ep = f["plastic_strain"]
    ax = np.abs(pts[:, 0] - f["displacement"][:, 0])   # reference |X|; the impact plane is X = 0
    return {"early_front": float(ax[ep > 0].max()) if (ep > 0).any() else 0.0,
            "early_near_plane_yielded": float(np.mean(ep[ax < h] > 0)),
            "early_X": pts[:, 0] - f["displacement"][:, 0], "early_ep": ep}


def column_run(args, tag, h, transfer="apic"):
    w = 2 * h                                                      # 2 x 2 cells across
    out = os.path.join(args.results, f"{CASE}{tag}_column_{transfer}_h{h:g}")
    sets = [f"grid.cell_size={h}", f"grid.size=[{2 * 0.072},{w},{w}]",
            f"body.left.geometry={{box={{min=[{-L_COL},0,0],max=[0,{w},{w}]}}}}",
            f"body.right.geometry={{box={{min=[0,0,0],max=[{L_COL},{w},{w}]}}}}"]
    if transfer == "flip":
        sets += ["simulation.transfer=flip", "simulation.flip_ratio=1.0", "simulation.scheme=musl"]
    mv.run(args, COLUMN, out, sets=sets)
    ref = two_wave(V)
    e = mv.energy(out)
    t, wp = e["time"], e["dissipated_energy"]
    i0, i1 = (int(np.argmin(np.abs(t - s))) for s in SLOPE_WINDOW)
    slope = (wp[i1] - wp[i0]) / (t[i1] - t[i0]) / (w * w)
    pts, f = mv.frame_at(out, T_COL)
    X = np.abs(pts[:, 0] - f["displacement"][:, 0])
    u2t, u1t = ref["U2"] * T_COL, ref["U1"] * T_COL
    plastic = (X > 0.2 * u2t) & (X < 0.8 * u2t)
    prec = (X > u2t + 0.2 * (u1t - u2t)) & (X < u2t + 0.8 * (u1t - u2t))
    sxx = f["stress"][:, 0]
    speed = np.abs(f["velocity"][:, 0])
    return {"out": out, "h": h, "sigma2": float(sxx[plastic].mean()), "sigma2_std": float(sxx[plastic].std()),
            "sigma_prec": float(sxx[prec].mean()), "u_prec": float(V - speed[prec].mean()),
            "eps_p2": float(f["plastic_strain"][plastic].mean()), "eps_p_prec": float(f["plastic_strain"][prec].mean()),
            "rate": float(slope), "rate_rel": float(slope / ref["rate_per_area"]),
            "energy_loss": float(1 - e["total_energy"][-1] / e["total_energy"][0]),
            "profile": (pts[:, 0] - f["displacement"][:, 0], sxx)}


def main():
    args = mv.parse_args(__doc__)
    tg = FAST if args.fast else FULL
    tag = "_fast" if args.fast else ""
    tol = TARGETS
    rep = mv.Report(CASE, args)
    h = tg["h"]

    # Main run, its elastic twin, the Green-Naghdi rate and the moving frame.
    main_out = run_block(args, tag, "flip", h, frames=True)
    m = energy_summary(main_out)
    fr = frame_checks(main_out, h)
    fr.update(early_zone(run_block(args, tag, "flip_early", h, sets=[f"simulation.end_time={T_EARLY}"]), h))
    el_out = run_block(args, tag, "flip_elastic", h, sets=["material.aluminium.strength.yield_stress=1e30"])
    el = energy_summary(el_out)
    _, el_f = mv.read_vtu(mv.frames(el_out)[-1][1])
    gn_out = run_block(args, tag, "flip_green_naghdi", h, sets=["material.aluminium.strength.rate=green_naghdi"])
    gn = energy_summary(gn_out)
    _, gn_f = mv.read_vtu(mv.frames(gn_out)[-1][1])
    gn_yield = float((von_mises(gn_f["stress"]) / (SY + H * gn_f["plastic_strain"])).max() - 1)
    mov_out = run_block(args, tag, "flip_moving", h,
                        sets=[f"body.left.velocity=[{V_MOVING[0]},0,0]", f"body.right.velocity=[{V_MOVING[1]},0,0]"])
    mov = energy_summary(mov_out, ke_rel=KE0_EXACT)
    p = mov["series"]["momentum_x"]
    p0_exact = M_BLOCK * (V_MOVING[0] + V_MOVING[1])
    mom_dev = float(np.abs(p - p[0]).max() / p0_exact)

    rep.physics(f"FLIP h = {h * 1e3:g} mm: max |E(t)/KE0 - 1|, E = kinetic + strain + dissipated",
                m["balance_dev"], f"<= {tol['balance']}", m["balance_dev"] <= tol["balance"])
    rep.physics("plastic work W_p(20 us) / KE0 (the dominant sink)", m["wp_end_rel"], f">= {tol['wp_min']}",
                m["wp_end_rel"] >= tol["wp_min"])
    rep.physics("plastic work = mechanical energy lost: max |KE0 - KE - SE - W_p| / KE0, plastic vs elastic run",
                m["residual_max"], f"<= elastic {el['residual_max']:.4f} + {tol['balance_vs_elastic']}",
                m["residual_max"] <= el["residual_max"] + tol["balance_vs_elastic"])
    rep.physics("W_p vs sum V0 (sigma_y eps_p + H eps_p^2 / 2) from plastic_strain: max |ratio - 1| over frames",
                fr["reconstruct_dev"], f"<= {tol['reconstruct']}", fr["reconstruct_dev"] <= tol["reconstruct"])
    rep.physics("yield surface: max over particles and frames of q / (sigma_y + H eps_p) - 1", fr["yield_excess"],
                f"<= {tol['yield_surface']:g} (and >= -1e-9: a particle on it)",
                -1e-9 <= fr["yield_excess"] <= tol["yield_surface"])
    rep.physics("W_p never decreases: min step of dissipated_energy (J)", m["dwp_min"], ">= -1e-12 KE0",
                m["dwp_min"] >= -1e-12 * KE0_EXACT)
    front_max = C_L * T_EARLY + tol["stencil_cells"] * h
    rep.physics("t = 1 us: farthest plastic particle from the impact plane (m)", fr.get("early_front", -1.0),
                f"in (0, c_L t + 1.5 h = {front_max:.4g}]", 0 < fr.get("early_front", -1.0) <= front_max)
    rep.physics("t = 1 us: fraction of the particles within h of the impact plane that yielded",
                fr.get("early_near_plane_yielded", 0.0), "= 1", fr.get("early_near_plane_yielded", 0.0) == 1.0)
    el_ep = float(np.abs(el_f["plastic_strain"]).max())
    el_d = float(np.abs(el["series"]["dissipated_energy"]).max())
    rep.physics("elastic run (yield_stress = 1e30): max dissipated energy (J), max plastic_strain", [el_d, el_ep],
                "both exactly 0", el_d == 0.0 and el_ep == 0.0)
    rep.physics("elastic run: max |E(t)/KE0 - 1| (the numerical error with no plasticity)", el["balance_dev"],
                f"<= {tol['balance']}", el["balance_dev"] <= tol["balance"])
    if args.fast:  # the direction, no constant: plasticity takes mechanical energy out, elasticity gives it back
        rep.physics("plasticity dissipates: (KE + SE)(20 us) / KE0, plastic run below the elastic run",
                    [m["mech_end_rel"], el["mech_end_rel"]], "left < right", m["mech_end_rel"] < el["mech_end_rel"])
    rep.physics(f"moving frame ({V_MOVING[0]:g} / {V_MOVING[1]:g} m/s): max |P(t) - P0| / P0 (P0 = {p0_exact:.4f})",
                mom_dev, f"<= {tol['momentum']:g}", mom_dev <= tol["momentum"])
    gal = ratio(mov["wp_end"], m["wp_end"]) - 1
    rep.physics("moving frame: W_p(20 us) / W_p(symmetric) - 1", gal, f"within {tol['galilean']}",
                abs(gal) <= tol["galilean"])
    rep.physics("moving frame: max |E(t) - E(0)| / KE0 of the relative motion", mov["balance_dev"],
                f"<= {tol['balance']}", mov["balance_dev"] <= tol["balance"])
    gnr = ratio(gn["wp_end"], m["wp_end"]) - 1
    rep.physics("Green-Naghdi rate: W_p / W_p(Jaumann) - 1", gnr, f"within {tol['gn']}", abs(gnr) <= tol["gn"])
    rep.physics("Green-Naghdi rate: max |E/KE0 - 1|; q / Y - 1 at the last frame", [gn["balance_dev"], gn_yield],
                f"<= {tol['balance']}; <= {tol['yield_surface']:g}",
                gn["balance_dev"] <= tol["balance"] and gn_yield <= tol["yield_surface"])

    # Refinement at 2 x 2 x 2 particles per cell: APIC + USL (asserted), FLIP + MUSL (shown).
    ref_rows = []
    for hr in tg["refine"]:
        a = energy_summary(run_block(args, tag, f"apic_h{hr * 1e3:.3g}mm", hr,
                                     sets=["simulation.transfer=apic", "simulation.scheme=usl"]))
        if abs(hr - h) < 1e-12:
            fl = m
        else:
            fl = energy_summary(run_block(args, tag, f"flip_h{hr * 1e3:.3g}mm", hr))
        ref_rows.append({"h": hr, "apic_loss": a["loss_end"], "apic_wp": a["wp_end_rel"],
                         "flip_balance_dev": fl["balance_dev"], "flip_balance_end": fl["balance_end"],
                         "flip_wp": fl["wp_end_rel"], "apic_series": a["series"],
                         "apic_ke0": a["ke0"], "flip_ke0": fl["ke0"]})
    hs = [r["h"] for r in ref_rows]
    ke0s = [m["ke0"], el["ke0"], gn["ke0"]] + [r["apic_ke0"] for r in ref_rows] + [r["flip_ke0"] for r in ref_rows]
    ke0_dev = float(max(abs(k / KE0_EXACT - 1) for k in ke0s))
    rep.physics(f"KE0 of every symmetric run vs 2 x 1/2 rho L W^2 v^2 = {KE0_EXACT:.3f} J: max |KE0/exact - 1|", ke0_dev,
                f"<= {tol['ke0_rel']:g}", ke0_dev <= tol["ke0_rel"])
    mov_ke0 = 0.5 * M_BLOCK * (V_MOVING[0] ** 2 + V_MOVING[1] ** 2)
    rep.physics(f"moving frame: KE0 vs {mov_ke0:.3f} J, P0 vs {p0_exact:.5f} kg m/s: max relative deviation",
                max(abs(mov["ke0"] / mov_ke0 - 1), abs(p[0] / p0_exact - 1)), f"<= {tol['ke0_rel']:g}",
                max(abs(mov["ke0"] / mov_ke0 - 1), abs(p[0] / p0_exact - 1)) <= tol["ke0_rel"])
    orders = mv.order([r["apic_loss"] for r in ref_rows], hs)
    rep.physics("APIC + USL: energy lost by 20 us at h = " + ", ".join(f"{x * 1e3:.3g}" for x in hs) + " mm",
                [r["apic_loss"] for r in ref_rows], "falls with h (orders below)",
                all(b < a for a, b in zip([r["apic_loss"] for r in ref_rows], [r["apic_loss"] for r in ref_rows][1:])))
    rep.physics("APIC + USL: observed order of the energy loss", orders, f">= {tol['apic_order_min']}",
                all(o >= tol["apic_order_min"] for o in orders))
    for r in ref_rows:
        print(f"INFO {CASE}: h = {r['h'] * 1e3:.3g} mm: FLIP max |E/KE0 - 1| = {r['flip_balance_dev']:.4f} "
              f"(end {r['flip_balance_end']:+.4f}), W_p/KE0 = {r['flip_wp']:.4f}; APIC loss {r['apic_loss']:.4f}, "
              f"W_p/KE0 = {r['apic_wp']:.4f}")

    # The 1D check: uniaxial strain column against the two-wave solution.
    tw = two_wave(V)
    cols = [column_run(args, tag, hc) for hc in tg["column"]]
    if not args.fast:
        col_flip = column_run(args, tag, tg["column"][0], transfer="flip")
        print(f"INFO {CASE}: column FLIP h = {col_flip['h'] * 1e3:g} mm: sigma2 {col_flip['sigma2'] / 1e6:.1f} "
              f"+- {col_flip['sigma2_std'] / 1e6:.1f} MPa, precursor {col_flip['sigma_prec'] / 1e6:.1f} MPa, "
              f"rate / 1D {col_flip['rate_rel']:.4f}")
    for c in cols:
        hh = f"column h = {c['h'] * 1e3:g} mm"
        d2 = c["sigma2"] / tw["P2"] - 1
        rep.physics(f"{hh}: sigma_xx behind the plastic wave / 1D {tw['P2'] / 1e6:.1f} MPa - 1", d2,
                    f"within {tol['col_sigma2']}", abs(d2) <= tol["col_sigma2"])
        d1 = c["sigma_prec"] / tw["P_hel"] - 1
        rep.physics(f"{hh}: sigma_xx in the precursor / HEL {tw['P_hel'] / 1e6:.1f} MPa - 1", d1,
                    f"within {tol['col_sigma_hel']}", abs(d1) <= tol["col_sigma_hel"])
        du = c["u_prec"] / tw["u1"] - 1
        rep.physics(f"{hh}: precursor velocity jump / 1D {tw['u1']:.2f} m/s - 1", du, f"within {tol['col_u1']}",
                    abs(du) <= tol["col_u1"])
        dr = c["rate_rel"] - 1
        rep.physics(f"{hh}: dW_p/dt (4-10 us) / (2 A U2 w_p = {tw['rate_per_area']:.4g} W/m^2) - 1", dr,
                    f"within {tol['col_rate']}", abs(dr) <= tol["col_rate"])

    rep.data = {
        "cell_size": h, "ke0_exact": KE0_EXACT, "c_L": C_L,
        "main": {k: v for k, v in m.items() if k != "series"},
        "elastic": {k: v for k, v in el.items() if k != "series"},
        "green_naghdi": {k: v for k, v in gn.items() if k != "series"},
        "moving": {**{k: v for k, v in mov.items() if k != "series"}, "momentum_dev": mom_dev},
        "frames": {k: v for k, v in fr.items() if k not in ("early_X", "early_ep", "recon")},
        "refinement": [{k: v for k, v in r.items() if k != "apic_series"} for r in ref_rows], "apic_orders": orders,
        "two_wave": tw, "column": [{k: v for k, v in c.items() if k not in ("profile", "out")} for c in cols],
    }

    plot(rep, m, el, fr, ref_rows, cols, tw, h)
    return rep.write()


def plot(rep, m, el, fr, ref_rows, cols, tw, h):
    plt = mv.plt()
    fig, ax = plt.subplots(2, 2, figsize=(13, 9))
    e, ee = m["series"], el["series"]
    k0 = e["kinetic_energy"][0]
    t = e["time"] * 1e6
    a = ax[0, 0]
    a.plot(t, e["kinetic_energy"] / k0, label="kinetic")
    a.plot(t, e["strain_energy"] / k0, label="strain")
    a.plot(t, e["dissipated_energy"] / k0, label="plastic work W_p")
    a.plot(t, e["total_energy"] / k0, "k", label="total (plastic)")
    a.plot(ee["time"] * 1e6, ee["total_energy"] / k0, "k:", label="total (elastic run)")
    a.plot(ee["time"] * 1e6, ee["kinetic_energy"] / k0, ":", color="C0", lw=0.8, label="kinetic (elastic run)")
    a.set_xlabel("t (us)")
    a.set_ylabel("energy / KE0")
    a.set_title(f"V9 blocks at +-{V:g} m/s, FLIP + MUSL, h = {h * 1e3:g} mm")
    a.legend(fontsize=8)
    a = ax[0, 1]
    hs = np.array([r["h"] for r in ref_rows]) * 1e3
    a.loglog(hs, [r["apic_loss"] for r in ref_rows], "o-", label="APIC + USL: 1 - E(20 us)/KE0")
    a.loglog(hs, [r["flip_balance_dev"] for r in ref_rows], "s-", label="FLIP + MUSL: max |E/KE0 - 1|")
    a.loglog(hs, ref_rows[0]["apic_loss"] * hs / hs[0], "k--", lw=0.8, label="first order")
    a.set_xticks(hs)
    a.set_xticklabels([f"{x:.3g}" for x in hs])
    a.minorticks_off()
    a.set_xlabel("h (mm)")
    a.set_ylabel("energy error / KE0")
    a.legend(fontsize=8)
    a.set_title("refinement at 2 x 2 x 2 particles per cell")
    a = ax[1, 0]
    for c in cols:
        x, s = c["profile"]
        o = np.argsort(x)
        a.plot(x[o] * 1e3, s[o] / 1e6, ".", ms=1.5, label=f"column, APIC, h = {c['h'] * 1e3:g} mm")
    xs = np.array([0, tw["U2"] * T_COL, tw["U2"] * T_COL, tw["U1"] * T_COL, tw["U1"] * T_COL, L_COL]) * 1e3
    ss = np.array([tw["P2"], tw["P2"], tw["P_hel"], tw["P_hel"], 0, 0]) / 1e6
    a.plot(xs, ss, "k--", label="1D two-wave solution")
    a.plot(-xs, ss, "k--")
    a.set_xlabel("X (mm), reference position")
    a.set_ylabel("sigma_xx (MPa)")
    a.set_title(f"uniaxial strain, t = {T_COL * 1e6:g} us")
    a.legend(fontsize=8)
    a = ax[1, 1]
    if "early_X" in fr:
        a.plot(fr["early_X"] * 1e3, fr["early_ep"], ".", ms=2)
        for s in (-1, 1):
            a.axvline(s * C_L * T_EARLY * 1e3, color="k", ls="--", lw=0.8)
            a.axvline(s * tw["U2"] * T_EARLY * 1e3, color="gray", ls=":", lw=0.8)
    a.set_xlabel("X (mm), reference position")
    a.set_ylabel("plastic_strain")
    a.set_title(f"t = {T_EARLY * 1e6:g} us: precursor front c_L t (dashed), plastic wave U2 t (dotted)")
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)


if __name__ == "__main__":
    sys.exit(main())

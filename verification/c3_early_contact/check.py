#!/usr/bin/env python3
"""C3 early contact: two elastic squares approach with a gap of half a cell (5 mm, h = 0.01 m) at a
relative speed of 0.2 m/s, so they touch at t_touch = 0.025 s. With each contact detection method
the force on 'left' from contact.csv is measured before and at touch: the impulse transmitted before
t_touch as a fraction of the total, the force at 10, 50, 90 and 100 % of t_touch relative to the
peak, the times the force first reaches 10 % and 50 % of its peak, and the peak.

Targets (verification/TARGETS.md: "must not interact before they touch (gap or distance-based detection,
Nairn's or Gao's corrections)"), for the methods meant to avoid early contact ("distance",
"extrapolated", "penalty", "smoothing", "logistic"): impulse before touch <= 10 % of the total, and the 50 %-of-
peak onset within [t_touch - 0.1 h / v_rel, t_touch + 0.2 h / v_rel] = [0.020, 0.035] s. "nodes" must
interact early (impulse before touch > 50 %): what the test detects. "logistic" runs with the
logistic-regression normal too (contact.normal = "logistic", Nairn et al. 2020).
Full: every target above asserted (FAILs where the code misses them), plus a surface_offset sweep of
"distance" and other schemes (INFO). Fast: the same runs (about 3 s); asserted as physics are the
targets that hold with a margin ("nodes" early, "extrapolated" and "logistic" both, "distance" onset),
action = reaction and momentum to round-off for every method, and "distance" below "nodes"; a
regression bound on the "distance" impulse fraction (<= 0.15, measured 0.095); the other targets
(penalty and smoothing: known misses; distance's 0.10) are info lines.
"""
import csv
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
CASE = "c3_early_contact"
H = 0.01
GAP = 0.005
V_REL = 0.2
T_TOUCH = GAP / V_REL                                          # 0.025 s
WINDOW = (T_TOUCH - 0.1 * H / V_REL, T_TOUCH + 0.2 * H / V_REL)  # [0.020, 0.035] s
M_BODY = 1000.0 * 0.1 * 0.1                                    # 10 kg/m
P_BODY = M_BODY * 0.1                                          # 1 kg m/s per m
I_ELASTIC = 2 * P_BODY                                         # 2 N s/m: momentum reversal
BEFORE_MAX = 0.10        # impulse before touch / total, methods that gate early contact
NODES_BEFORE_MIN = 0.50  # "nodes" interacts early
FAST_DISTANCE_BOUND = 0.15  # fast-mode regression bound on "distance" (measured 0.095; target 0.10 in full)
DEFAULT_SHAPES = ("bspline2", "gimp")  # the default detection, run from the scene without its detection key
GATED = ("distance", "extrapolated", "penalty", "smoothing", "logistic")
METHODS = ("nodes",) + GATED
FAST_ASSERTED = {"extrapolated": ("before", "onset"), "logistic": ("before", "onset"), "distance": ("onset",)}
SWEEP = [("distance_offset0.7", ["contact.detection=distance", "contact.surface_offset=0.7"]),
         ("distance_offset0.8", ["contact.detection=distance", "contact.surface_offset=0.8"]),
         ("distance_offset1.0", ["contact.detection=distance", "contact.surface_offset=1.0"]),
         ("distance_usf_flip", ["contact.detection=distance", "simulation.scheme=usf", "simulation.transfer=flip",
                                "simulation.flip_ratio=1.0"]),
         ("extrapolated_usf_flip", ["contact.detection=extrapolated", "simulation.scheme=usf",
                                    "simulation.transfer=flip", "simulation.flip_ratio=1.0"]),
         ("distance_musl_flip", ["contact.detection=distance", "simulation.scheme=musl", "simulation.transfer=flip",
                                 "simulation.flip_ratio=1.0"]),
         ("extrapolated_musl_flip", ["contact.detection=extrapolated", "simulation.scheme=musl",
                                     "simulation.transfer=flip", "simulation.flip_ratio=1.0"])]


def forces(out):
    """contact.csv: row times, x-force on 'left' and on 'right' (N/m, interval means), contact nodes."""
    with open(os.path.join(out, "contact.csv")) as fh:
        rows = list(csv.DictReader(l for l in fh if not l.startswith("#")))
    left = [r for r in rows if r["body"] == "left"]
    right = [r for r in rows if r["body"] == "right"]
    t = np.array([float(r["time"]) for r in left])
    fl = np.array([float(r["normal_x"]) for r in left])
    fr = np.array([float(r["normal_x"]) for r in right])
    n = np.array([int(r["nodes"]) for r in left])
    return t, fl, fr, n


def surface_gaps(out):
    """Frame times and the gap between the facing surfaces (m): the particle domains end h/4 beyond the
    outermost particles (2 per cell), so gap = min x(right) - max x(left) - h/2; < 0 is overlap."""
    ts, gs = [], []
    for t, path in mv.frames(out):
        pts, f = mv.read_vtu(path)
        b = f["body"].astype(int)
        ts.append(t)
        gs.append(pts[b == 1, 0].min() - pts[b == 0, 0].max() - H / 2)
    return np.array(ts), np.array(gs)


def analyse(out):
    t, fl, fr, n = forces(out)
    f = -fl                                  # the push of 'right' on 'left', along -x: > 0 in contact
    dt = np.diff(t, prepend=0.0)
    imp = f * dt
    peak = f.max()
    before = imp[t <= T_TOUCH + 1e-9].sum()
    total = imp.sum()

    def at(frac):
        return float(f[np.argmin(np.abs(t - frac * T_TOUCH))] / peak)

    e = mv.energy(out)
    on = t[n > 0]
    tg, gap = surface_gaps(out)
    with open(os.path.join(out, "run.json")) as fh:
        resolved = json.load(fh)["scene"]["contact"]
    offset = resolved.get("surface_offset")
    closed = tg[gap <= 0]
    return {
        "surface_offset": offset,  # cells, as resolved by materia (the default when not set)
        "detection": resolved.get("detection"),
        "peak": peak,
        "t_peak": t[np.argmax(f)],
        "impulse_before": before,
        "impulse_total": total,
        "before_fraction": before / total,
        "force_at_0.1_t_touch_over_peak": at(0.1),
        "force_at_0.5_t_touch_over_peak": at(0.5),
        "force_at_0.9_t_touch_over_peak": at(0.9),
        "force_at_t_touch_over_peak": at(1.0),
        "t10": t[np.argmax(f >= 0.1 * peak)],
        "t50": t[np.argmax(f >= 0.5 * peak)],
        "first_contact_node": on.min() if len(on) else None,
        "surface_gap_min": gap.min(),
        "t_surface_gap_min": tg[np.argmin(gap)],
        "surfaces_first_meet": closed.min() if len(closed) else None,
        "action_reaction_max_over_peak": np.abs(fl + fr).max() / peak,
        "momentum_max_over_body": np.abs(e["momentum_x"]).max() / P_BODY,
        "series": (t, f),
        "gap_series": (tg, gap),
    }


def summary(name, r):
    fr = "/".join(f"{r[k]:.4f}" for k in ("force_at_0.1_t_touch_over_peak", "force_at_0.5_t_touch_over_peak",
                                          "force_at_0.9_t_touch_over_peak", "force_at_t_touch_over_peak"))
    return (f"{name} (surface_offset {r['surface_offset']}): peak {r['peak']:.1f} N/m at {r['t_peak']:.4f} s, "
            f"impulse before touch {r['impulse_before']:.3f} of {r['impulse_total']:.3f} N s/m = "
            f"{r['before_fraction']:.3f}, t10 {r['t10']:.4f} s, t50 {r['t50']:.4f} s, "
            f"F/peak at 0.1/0.5/0.9/1.0 t_touch {fr}, first contact node {r['first_contact_node']} s, "
            f"smallest surface gap {r['surface_gap_min'] * 1e3:.2f} mm at {r['t_surface_gap_min']:.4f} s, "
            f"max |F_left + F_right| / peak {r['action_reaction_max_over_peak']:.3g}, "
            f"max |P| / (m v) {r['momentum_max_over_body']:.3g}")


def main():
    args = mv.parse_args(__doc__)
    rep = mv.Report(CASE, args)
    suffix = "_fast" if args.fast else ""
    res = {}
    for det in METHODS:
        out = os.path.join(args.results, f"{CASE}{suffix}_{det}")
        sets = [f"contact.detection={det}"] + (["contact.normal=logistic"] if det == "logistic" else [])
        mv.run(args, SCENE, out, sets=sets)
        res[det] = analyse(out)
    # The default detection (no `detection` key; docs/scene.md): it must meet the target, with the scene's
    # bspline2 and with gimp, where "extrapolated" and "distance" do not (issue 22: the default acted early).
    default_scene = os.path.join(args.results, f"{CASE}{suffix}_default_scene.toml")
    with open(SCENE) as fh:
        lines = [l for l in fh if not l.lstrip().startswith("detection")]
    with open(default_scene, "w") as fh:
        fh.writelines(lines)
    for shape in DEFAULT_SHAPES:
        out = os.path.join(args.results, f"{CASE}{suffix}_default_{shape}")
        mv.run(args, default_scene, out, sets=[f"simulation.shape={shape}"])
        res[f"default_{shape}"] = analyse(out)
    if not args.fast:
        for name, sets in SWEEP:
            out = os.path.join(args.results, f"{CASE}_{name}")
            mv.run(args, SCENE, out, sets=sets)
            res[name] = analyse(out)
    rep.data = {"cell_size": H, "gap": GAP, "v_rel": V_REL, "t_touch": T_TOUCH, "onset_window": WINDOW,
                "impulse_elastic": I_ELASTIC,
                **{k: {kk: vv for kk, vv in r.items() if not kk.endswith("series")} for k, r in res.items()}}

    r = res["nodes"]
    # "nodes" has no gate by design: the control that this measure sees early contact.
    rep.physics("nodes: impulse before touch / total (interacts early)", r["before_fraction"], f"> {NODES_BEFORE_MIN}",
                r["before_fraction"] > NODES_BEFORE_MIN)
    for det in GATED:
        r = res[det]
        asserted = ("before", "onset") if not args.fast else FAST_ASSERTED.get(det, ())
        before = (f"{det}: impulse before touch / total", r["before_fraction"], f"<= {BEFORE_MAX}",
                  r["before_fraction"] <= BEFORE_MAX)
        onset = (f"{det}: time the force first reaches 50 % of its peak (s)", r["t50"],
                 f"in [{WINDOW[0]:.3f}, {WINDOW[1]:.3f}]", WINDOW[0] - 1e-9 <= r["t50"] <= WINDOW[1] + 1e-9)
        for what, c in (("before", before), ("onset", onset)):
            if what in asserted:
                rep.physics(*c)
            else:  # fast mode only: the C3 target, recorded; full mode asserts it on the same run
                rep.info(*c, why="asserted in full mode (the same run)" + (
                    "; a known miss of the method as published (README.md)" if det in ("penalty", "smoothing") else
                    "; fast keeps a regression bound instead" if det == "distance" else ""))
        if args.fast and det == "distance":
            rep.regression("distance: impulse before touch / total (fast bound; C3 target 0.10 in full mode)",
                           r["before_fraction"], f"<= {FAST_DISTANCE_BOUND}",
                           r["before_fraction"] <= FAST_DISTANCE_BOUND)
    for shape in DEFAULT_SHAPES:
        r = res[f"default_{shape}"]
        rep.physics(f"the default detection ({r['detection']}), {shape}: impulse before touch / total",
                    r["before_fraction"], f"<= {BEFORE_MAX}", r["before_fraction"] <= BEFORE_MAX)
    if args.fast:  # Newton's third law and momentum for every method, and the direction of the gate
        ar = max(res[d]["action_reaction_max_over_peak"] for d in METHODS)
        rep.physics(f"every method ({len(METHODS)}): max |F_left + F_right| / peak (action = reaction)", ar,
                    "<= 1e-12 (round-off)", ar <= 1e-12)
        pm = max(res[d]["momentum_max_over_body"] for d in METHODS)
        rep.physics(f"every method ({len(METHODS)}): max |total momentum| / (m v) of one body", pm,
                    "<= 1e-12 (round-off)", pm <= 1e-12)
        rep.physics("distance gates early contact: impulse before touch / total, distance (left) below nodes (right)",
                    [res["distance"]["before_fraction"], res["nodes"]["before_fraction"]], "left < right",
                    res["distance"]["before_fraction"] < res["nodes"]["before_fraction"])
    for name, r in res.items():
        print(f"INFO {CASE}: {summary(name, r)}")

    plt = mv.plt()
    fig, ax = plt.subplots(1, 3, figsize=(21, 5))
    for det in METHODS:
        t, f = res[det]["series"]
        ax[0].plot(t * 1e3, f, label=f"{det} (before touch {res[det]['before_fraction']:.0%})")
        ax[1].plot(t * 1e3, np.cumsum(f * np.diff(t, prepend=0.0)), label=det)
        tg, gap = res[det]["gap_series"]
        ax[2].plot(tg * 1e3, gap * 1e3, label=det)
    for a in ax:
        a.axvline(T_TOUCH * 1e3, color="k", ls="--", lw=1, label="t_touch = 25 ms")
        a.axvspan(WINDOW[0] * 1e3, WINDOW[1] * 1e3, color="gray", alpha=0.15, label="50 %-onset window")
        a.set_xlabel("t (ms)")
    ax[0].set_ylabel("push of 'right' on 'left' (N/m, mean over 0.5 ms)")
    ax[0].set_title("C3 two squares, gap h/2 = 5 mm, h = 0.01 m, v_rel = 0.2 m/s")
    ax[1].axhline(I_ELASTIC, color="k", ls=":", lw=0.8, label="2 m v (elastic)")
    ax[1].set_ylabel("impulse on 'left' (N s/m)")
    ax[2].plot([0, T_TOUCH * 1e3], [GAP * 1e3, 0], "k:", lw=0.8, label="free approach")
    ax[2].axhline(0, color="k", lw=0.5)
    ax[2].set_ylabel("gap between the surfaces (mm), < 0: overlap")
    for a in ax:
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""V2 of verification/TARGETS.md: a single material point in one cell (hencky_1d, linear shape, dt = 1e-3).

MUSL (the target): |v - v0 cos(2 pi t)| < 1e-2 v0 and |x - 0.5 exp[(v0/2pi) sin(2 pi t)]| < 1e-3 x0
over 5 periods. USL (shown): its velocity amplitude decays like exp(-omega^2 dt t / 2).
--fast: the same case over 2 periods: the targets above (physics) and tighter bounds measured over 2
periods (regression).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
V0, X0, OMEGA, DT = 0.1, 0.5, 2 * np.pi, 1.0e-3

# Targets. Full (5 periods): verification/TARGETS.md for MUSL; USL's decay rate within 5% of omega^2 dt / 2
# (measured 0.5%). Fast (2 periods), measured: MUSL 3.17e-3 v0 and 1.95e-4 x0, USL rate within 1.0%.
FULL = {"periods": 5, "v_tol": 1e-2, "x_tol": 1e-3, "usl_rate_tol": 0.05}
FAST = {"periods": 2, "v_tol": 5e-3, "x_tol": 3e-4, "usl_rate_tol": 0.05}


def exact(t):
    return V0 * np.cos(OMEGA * t), X0 * np.exp(V0 / OMEGA * np.sin(OMEGA * t))


def simulate(args, scheme, periods, tag):
    out = os.path.join(args.results, "v2_single_point_runs", f"{tag}_{scheme}")
    mv.run(args, SCENE, out, sets=[f"simulation.scheme={scheme}", f"simulation.end_time={float(periods)}"])
    e = mv.energy(out)
    t_e, v = e["time"], e["momentum_x"] / e["mass"]
    fr = mv.frames(out)
    t_x = np.array([f[0] for f in fr])
    x = np.array([mv.read_vtu(f[1])[0][0, 0] for f in fr])
    return t_e, v, t_x, x


def envelope_rate(t, v):
    """Decay rate (1/s) of the velocity amplitude: fit a cos + b sin per period, then ln(amp) vs t."""
    ts, amps = [], []
    for k in range(int(round(t[-1]))):
        s = (t >= k) & (t <= k + 1)
        m = np.c_[np.cos(OMEGA * t[s]), np.sin(OMEGA * t[s])]
        c = np.linalg.lstsq(m, v[s], rcond=None)[0]
        ts.append(k + 0.5)
        amps.append(np.hypot(*c))
    slope = np.polyfit(ts, np.log(amps), 1)[0]
    return -slope, np.array(ts), np.array(amps)


def main():
    args = mv.parse_args(__doc__)
    tg = FAST if args.fast else FULL
    tag = "fast" if args.fast else "full"
    rep = mv.Report("v2_single_point", args)

    t_e, v, t_x, x = simulate(args, "musl", tg["periods"], tag)
    v_err = np.max(np.abs(v - exact(t_e)[0])) / V0
    x_err = np.max(np.abs(x - exact(t_x)[1])) / X0
    # verification/TARGETS.md's bounds hold over any part of the 5 periods: physics in both modes; fast mode also
    # keeps its tighter bounds measured over 2 periods (regression).
    rep.physics("MUSL max |v - exact| / v0", v_err, f"< {FULL['v_tol']}", v_err < FULL["v_tol"])
    rep.physics("MUSL max |x - exact| / x0", x_err, f"< {FULL['x_tol']}", x_err < FULL["x_tol"])
    if args.fast:
        rep.regression("MUSL max |v - exact| / v0", v_err, f"< {tg['v_tol']}", v_err < tg["v_tol"])
        rep.regression("MUSL max |x - exact| / x0", x_err, f"< {tg['x_tol']}", x_err < tg["x_tol"])

    tu_e, vu, tu_x, xu = simulate(args, "usl", tg["periods"], tag)
    rate, ts, amps = envelope_rate(tu_e, vu)
    predicted = OMEGA**2 * DT / 2
    rel = abs(rate / predicted - 1)
    rep.physics("USL amplitude decay rate / (omega^2 dt / 2) - 1", rel, f"<= {tg['usl_rate_tol']}",
                rel <= tg["usl_rate_tol"])
    rate_musl, _, amps_musl = envelope_rate(t_e, v)
    rep.physics("USL damps, MUSL does not: MUSL amplitude decay rate (1/s), far below USL's", rate_musl,
                f"< 0.1 * {predicted:.4g}", abs(rate_musl) < 0.1 * predicted)
    rep.data.update({"usl_rate": rate, "usl_rate_predicted": predicted, "musl_rate": rate_musl,
                     "usl_amplitude_ratio_end": float(np.exp(-rate * tg["periods"])),
                     "musl_v_error": v_err, "musl_x_error": x_err, "periods": tg["periods"], "dt": DT})

    plt = mv.plt()
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    ax[0].plot(t_e, v, label="MUSL")
    ax[0].plot(tu_e, vu, label="USL", alpha=0.7)
    ax[0].plot(t_e, exact(t_e)[0], "k--", lw=0.8, label="exact")
    ax[0].set_ylabel("v (m/s)")
    ax[0].legend(loc="upper right")
    ax[1].plot(t_x, x, label="MUSL")
    ax[1].plot(tu_x, xu, label="USL", alpha=0.7)
    ax[1].plot(t_x, exact(t_x)[1], "k--", lw=0.8, label="exact")
    ax[1].set_ylabel("x (m)")
    ax[1].legend(loc="upper right")
    tt = np.linspace(0, tg["periods"], 200)
    ax[2].plot(ts, amps / V0, "o", label="USL amplitude / v0")
    ax[2].plot(ts, amps_musl / V0, "s", label="MUSL amplitude / v0")
    ax[2].plot(tt, np.exp(-predicted * tt), "k--", lw=0.8, label="exp(-omega^2 dt t / 2)")
    ax[2].set_xlabel("t (s)")
    ax[2].set_ylabel("amplitude / v0")
    ax[2].legend(loc="lower left")
    ax[0].set_title(f"V2 single point, hencky_1d, linear, dt = {DT}: v err {v_err:.2e} v0, x err {x_err:.2e} x0")
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=110)
    return rep.write()


if __name__ == "__main__":
    sys.exit(main())

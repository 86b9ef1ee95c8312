#!/usr/bin/env python3
"""C5 ball in a bowl: a rubber ball thrown at 5 m/s onto a static obstacle given as an STL triangle mesh
(bowl.stl, the height field z = 0.1 + 0.8 ((x - 0.5)^2 + (y - 0.5)^2) on 30 x 30 squares of two
triangles). The issue's targets: "A ball dropped at speed onto an STL surface (a terrain or a bowl): zero
particles inside the obstacle at every step, energy behaviour as expected for the friction given."

Runs (h = 0.02 fast, 0.01 full):
- throw_mu0.3, throw_mu0: the scene (5 m/s, friction 0.3 and 0), frames every 2 ms, energy.csv and
  contact.csv every step; to 0.12 s (fast) / 0.2 s (full), before the frictionless ball would reach the
  x = 1 wall.
- steps_mu0.3, steps_mu0: the same throw from its ballistic state at t = 0.044 s (just before the first
  node correction), fixed dt = the smallest CFL step of the throw run, a frame every step (--steps)
  through the whole impact.
- drop20_mu0.3: 20 m/s straight down onto the slope at (0.38, 0.46), CFL steps, frames every 0.5 ms;
  steps20_mu0.3: the same with a fixed dt (its smallest CFL step) and a frame every step.
- dome20_mu0.3: 20 m/s onto a dome z = 0.35 - 0.8 r^2 triangulated the same way (a terrain's hill, with
  ridges between the facets; STL written into the results folder); fast: recorded, full: asserted.
- pthrow_mu0.3, pthrow_mu0, pdrop20_mu0.3: the throws and the 20 m/s drop with `method = "penalty"`
  (an elastic penalty force on the particles near the bowl instead of the grid collider; the push-out
  stays as a backstop).
- full only, information: throw_stick (friction "stick"); the throw onto a flat plane z = 0.1 and onto a
  plane of slope 0.2, friction 0 and 0.3, with both methods.

Checked: every particle of every frame lies on or above the triangulated surface (its exact piecewise-
linear height at the particle's (x, y), computed here from the STL's vertices) to within 1e-9 m; how
often the push-out acted (contact.csv 'pushed': an info line, never asserted); no mechanical energy
is created (E_mech = kinetic + strain - external_work, and E_mech + dissipated, stay below 1.01 E0,
and E_mech never rises more than 0.01 E0 above its running minimum); the friction work ('dissipated')
is > 0 with friction 0.3 and |.| < 1e-6 E0 without; tangential / normal impulse <= mu; with friction
the ball ends with less E_mech than without. Full mode asserts all of these and FAILS one with this
code: with the grid collider, friction keeps more E_mech (fast mode records it as an info line, and
bounds the measured E_mech losses: regression bounds, not physics). With the penalty method the order
is asserted (physics) in both modes. See README.md.
"""
import csv
import os
import struct
import sys
import tomllib

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lib"))
import materia_verify as mv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "scene.toml")
CASE = "c5_ball_in_bowl"

INSIDE_TOL = 1e-9           # m: a particle below the triangulated surface by more than this is inside
ENERGY_GROWTH_MAX = 0.01    # E_mech / E0 - 1 and (E_mech + dissipated) / E0 - 1: no energy created
DISSIPATED_ZERO = 1e-6      # |dissipated| / E0 without friction
T_START_STEPS = 0.044       # s: the every-step run starts from the throw's ballistic state here
STEPS_SPAN = 0.034          # s: ... and covers this much (first node correction 0.047 s, separation 0.072 s)
DROP20_CENTER = [0.38, 0.46, 0.235]  # ball bottom 0.04 m (2 h at h = 0.02) above the bowl there
DROP20_SPEED = 20.0
DROP20_END = 0.02           # s: contact from about 2 ms to 13 ms
DOME20_CENTER = [0.42, 0.47, 0.465]  # ball bottom about 0.04 m above the dome (see dome())
# Fast-mode regression bounds (tier "regression"; measured - 0.03; h = 0.02, see README.md): not physics targets.
FAST_EMECH_END_MIN = {"throw_mu0.3": 0.73, "throw_mu0": 0.69, "pthrow_mu0.3": 0.64, "pthrow_mu0": 0.72}
# Fast-mode regression bounds on the grid collider's leak (particles found inside before the push-out, 'pushed'),
# 1.5 x the counts measured on 25 Dec 2026 (200 for the two throws, 151 for the two every-step runs).
FAST_LEAK_MAX = (300, 230)
EMECH_RISE_MAX = 0.01       # E_mech above its running minimum / E0: no energy created after a loss either
PUSH_GROUPS = [("5 m/s throws, frames every 2 ms", ("throw_mu0.3", "throw_mu0")),
               ("5 m/s, a frame every step", ("steps_mu0.3", "steps_mu0")),
               ("20 m/s, CFL steps", ("drop20_mu0.3",)),
               ("20 m/s, a frame every step", ("steps20_mu0.3",)),
               ("20 m/s onto the dome", ("dome20_mu0.3",)),
               ("20 m/s, penalty method (the push-out backs up the spring)", ("pdrop20_mu0.3",))]
PENALTY = "method=penalty"


def dome(x, y):
    """The same 20 m/s drop onto a dome (a terrain's hill): ridges between the facets, where the signed
    distance is not concave and its trilinear interpolation can over-estimate it; triangulated like the bowl."""
    return 0.35 - 0.8 * ((x - 0.5) ** 2 + (y - 0.5) ** 2)


def fmt(v):
    return "-" if v is None else f"{v:.4g}"


def scene_obstacle():
    """The obstacle's mesh path and transform as the scene gives them."""
    with open(SCENE, "rb") as f:
        sc = tomllib.load(f)
    ob = sc["obstacle"][0]
    path = ob["mesh"] if os.path.isabs(ob["mesh"]) else os.path.join(HERE, ob["mesh"])
    return ob["name"], path, float(ob.get("scale", 1.0)), np.array(ob.get("translate", [0.0, 0.0, 0.0]), float)


def read_stl(path):
    """Triangles (n x 3 x 3, float64 of the file's float32 vertices) of a binary STL."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:5] == b"solid" and b"facet" in data[:1000]:
        raise SystemExit(f"{path}: ASCII STL, this check reads binary STL only")
    n = struct.unpack_from("<I", data, 80)[0]
    rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), count=n,
                        offset=84)
    return rec["v"].astype(np.float64)


def write_height_field_stl(path, zf, n=30):
    """A binary STL of z = zf(x, y) over the unit square, split like examples/05_ball_in_bowl/make_bowl.py."""
    with open(path, "wb") as f:
        f.write(b"c5_ball_in_bowl height field".ljust(80, b" "))
        f.write(struct.pack("<I", 2 * n * n))
        for i in range(n):
            for j in range(n):
                x0, x1, y0, y1 = i / n, (i + 1) / n, j / n, (j + 1) / n
                a, b, c, d = ((x0, y0, zf(x0, y0)), (x1, y0, zf(x1, y0)), (x1, y1, zf(x1, y1)), (x0, y1, zf(x0, y1)))
                for t in ((a, b, c), (a, c, d)):
                    u, v = np.subtract(t[1], t[0]), np.subtract(t[2], t[0])
                    f.write(struct.pack("<3f", *np.cross(u, v)))
                    for q in t:
                        f.write(struct.pack("<3f", *q))
                    f.write(b"\0\0")


class HeightField:
    """Exact height of a triangulated height-field surface at given (x, y): the triangle whose projection
    holds the point (barycentric coordinates >= -1e-12), found through a uniform bin grid."""

    def __init__(self, tris):
        self.t = tris
        xy = tris[:, :, :2]
        self.lo, self.hi = xy.reshape(-1, 2).min(0), xy.reshape(-1, 2).max(0)
        self.nb = max(1, int(np.sqrt(len(tris) / 2)))
        self.d = (self.hi - self.lo) / self.nb
        bins = [[] for _ in range(self.nb * self.nb)]
        for k, t in enumerate(xy):
            i0, j0 = np.floor((t.min(0) - self.lo - 1e-9) / self.d).astype(int)
            i1, j1 = np.floor((t.max(0) - self.lo + 1e-9) / self.d).astype(int)
            for i in range(max(i0, 0), min(i1, self.nb - 1) + 1):
                for j in range(max(j0, 0), min(j1, self.nb - 1) + 1):
                    bins[i * self.nb + j].append(k)
        width = max(len(b) for b in bins)
        self.cand = np.array([b + [b[0]] * (width - len(b)) if b else [0] * width for b in bins])
        a, b, c = xy[:, 0], xy[:, 1], xy[:, 2]
        self.det = (b[:, 1] - c[:, 1]) * (a[:, 0] - c[:, 0]) + (c[:, 0] - b[:, 0]) * (a[:, 1] - c[:, 1])

    def height(self, p):
        """Surface height (m) at the points' (x, y); -inf outside the mesh's footprint."""
        ij = np.clip(np.floor((p[:, :2] - self.lo) / self.d).astype(int), 0, self.nb - 1)
        cand = self.cand[ij[:, 0] * self.nb + ij[:, 1]]
        t, det = self.t[cand], self.det[cand]
        px, py = p[:, None, 0], p[:, None, 1]
        ax, ay, bx, by, cx, cy = (t[..., 0, 0], t[..., 0, 1], t[..., 1, 0], t[..., 1, 1], t[..., 2, 0], t[..., 2, 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            l1 = ((by - cy) * (px - cx) + (cx - bx) * (py - cy)) / det
            l2 = ((cy - ay) * (px - cx) + (ax - cx) * (py - cy)) / det
        l3 = 1 - l1 - l2
        inside = (l1 >= -1e-12) & (l2 >= -1e-12) & (l3 >= -1e-12)
        z = np.where(inside, l1 * t[..., 0, 2] + l2 * t[..., 1, 2] + l3 * t[..., 2, 2], -np.inf).max(1)
        z[~np.all((p[:, :2] >= self.lo) & (p[:, :2] <= self.hi), axis=1)] = -np.inf
        return z


def read_csv(path):
    with open(path) as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def contact_series(out, obstacle):
    """contact.csv rows of the obstacle: time, normal and tangential force vectors (N), nodes, pushed."""
    rows = [r for r in read_csv(os.path.join(out, "contact.csv")) if r["other"] == obstacle]
    col = lambda k: np.array([float(r[k]) for r in rows])  # noqa: E731
    return {"time": col("time"),
            "normal": np.stack([col("normal_x"), col("normal_y"), col("normal_z")], 1),
            "tangential": np.stack([col("tangential_x"), col("tangential_y"), col("tangential_z")], 1),
            "nodes": col("nodes").astype(int), "pushed": col("pushed").astype(int)}


def cfl_steps(e, every):
    """The CFL steps of a run with energy rows every step: the step lengths, without those the runner
    shortened to land on a frame (multiples of `every`) or on the end. A frame between one and two steps
    away is reached in two equal steps (solver/landing.hpp), so the step before a landing one is left
    out too."""
    t = e["time"]
    dt = np.diff(t)
    k = np.round(t[1:] / every)
    landed = np.abs(t[1:] - k * every) <= 1e-9 * np.maximum(1.0, t[1:])
    landed[-1] = True
    shortened = landed.copy()
    shortened[:-1] |= landed[1:]
    return dt[~shortened]


def analyse(out, hf, obstacle, h):
    """Everything measured in one run."""
    ts, smin, zc, xyc, wall = [], [], [], [], []
    n_inside_frames, n_particles = 0, 0
    for t, path in mv.frames(out):
        pts = mv.read_vtu(path)[0]
        s = pts[:, 2] - hf.height(pts)
        ts.append(t)
        smin.append(s.min())
        n_inside_frames += int((s < -INSIDE_TOL).any())
        n_particles = len(pts)
        zc.append(pts[:, 2].mean())
        xyc.append(pts[:, :2].mean(0))
        wall.append(min(pts[:, 0].min(), 1 - pts[:, 0].max(), pts[:, 1].min(), 1 - pts[:, 1].max()))
    ts, smin = np.array(ts), np.array(smin)
    e = mv.energy(out)
    e0 = e["kinetic_energy"][0] + e["strain_energy"][0] - e["external_work"][0]
    emech = e["kinetic_energy"] + e["strain_energy"] - e["external_work"]
    c = contact_series(out, obstacle)
    fn = np.linalg.norm(c["normal"], axis=1)
    ft = np.linalg.norm(c["tangential"], axis=1)
    dtc = np.diff(c["time"], prepend=0.0)
    # A row's force is its interval's impulse over its length; the steps the runner shortened to land
    # on a frame carry a part of the impulse that does not shrink with dt (see README), so the peak is
    # taken over the rows of at least half the median length.
    full = dtc >= 0.5 * np.median(dtc[dtc > 0])
    peak = fn[full].max()
    touching = np.nonzero(full & (fn > 0.01 * peak))[0] if peak > 0 else np.array([], int)
    corrected = np.nonzero(c["nodes"] > 0)[0]
    t_end_contact = c["time"][touching[-1]] if len(touching) else None
    # Touch: the first frame where the lowest particle's domain (half its spacing, h/4 at 2 per cell,
    # below it) reaches the surface; the gap = lowest particle height - h/4 (vertical).
    gap = smin - h / 4
    reached = np.nonzero(gap <= 0)[0]
    t_touch = ts[reached[0]] if len(reached) else None

    def gap_at(t):
        return None if t is None else gap[np.argmin(np.abs(ts - t))]

    imp = fn * dtc
    before = imp[c["time"] <= t_touch + 1e-12].sum() / imp.sum() if t_touch is not None and imp.sum() > 0 else None
    i_after = np.argmin(np.abs(e["time"] - t_end_contact)) if t_end_contact is not None else -1
    rise = emech - np.minimum.accumulate(emech)
    return {
        "particles": n_particles,
        "frames": len(ts),
        "frames_with_particles_inside": n_inside_frames,
        "min_signed_height": smin.min(),
        "t_min_signed_height": ts[np.argmin(smin)],
        "pushed_total": int(c["pushed"].sum()),
        "pushed_rows": int((c["pushed"] > 0).sum()),
        "E0": e0,
        "emech_max_rel": emech.max() / e0 - 1,
        "total_max_rel": (emech + e["dissipated_energy"]).max() / e0 - 1,
        "emech_end_over_E0": emech[-1] / e0,
        "emech_after_contact_over_E0": emech[i_after] / e0,
        "dissipated_end_over_E0": e["dissipated_energy"][-1] / e0,
        "dissipated_min_over_E0": e["dissipated_energy"].min() / e0,
        "end_time": e["time"][-1],
        "peak_normal_force": peak,
        "row_max_normal_force": fn.max(),
        "impulse_normal": float((fn * dtc).sum()),
        "impulse_tangential": float((ft * dtc).sum()),
        "emech_rise_max_over_E0": rise.max() / e0,
        "first_node_correction": c["time"][corrected[0]] if len(corrected) else None,
        "first_force_1pc_of_peak": c["time"][touching[0]] if len(touching) else None,
        "last_force_1pc_of_peak": t_end_contact,
        "touch_time": t_touch,
        "gap_at_first_node_correction": gap_at(c["time"][corrected[0]]) if len(corrected) else None,
        "gap_at_first_force_1pc_of_peak": gap_at(c["time"][touching[0]]) if len(touching) else None,
        "normal_impulse_before_touch_fraction": before,
        "wall_clearance_min": min(wall),
        "series": {"t": ts, "smin": smin, "zc": np.array(zc), "xyc": np.array(xyc), "e": e, "emech": emech,
                   "c": c},
    }


def main():
    args = mv.parse_args(__doc__)
    rep = mv.Report(CASE, args)
    fast = args.fast
    suffix = "_fast" if fast else ""
    h = 0.02 if fast else 0.01
    t_end = 0.12 if fast else 0.2
    obstacle, mesh, scale, shift = scene_obstacle()
    tris = read_stl(mesh) * scale + shift
    hf = HeightField(tris)
    every = 0.002
    base = [f"grid.cell_size={h}", "output.fields=[]"]  # frames: positions only

    def out_of(name):
        return os.path.join(args.results, f"{CASE}{suffix}_{name}")

    res = {}

    # 1. The throw, with and without friction: frames every 2 ms, energy and contact rows every step.
    throws = [("throw_mu0.3", "0.3"), ("throw_mu0", "0")] + ([] if fast else [("throw_stick", "stick")])
    for name, mu in throws:
        out = out_of(name)
        mv.run(args, SCENE, out, sets=base + [f"obstacle.{obstacle}.friction={mu}", f"simulation.end_time={t_end}",
                                              f"output.every={every}", "output.energy_every=0"])
        res[name] = analyse(out, hf, obstacle, h)
        res[name]["cfl_dt_min"] = cfl_steps(res[name]["series"]["e"], every).min()

    # 2. The same throw from its ballistic state at T_START_STEPS, a frame every step.
    t0 = T_START_STEPS
    c0 = [0.3 + 2.0 * t0, 0.5, 0.45 - 4.6 * t0 - 0.5 * 9.81 * t0**2]
    v0 = [2.0, 0.0, -4.6 - 9.81 * t0]
    for name, mu, ref in [("steps_mu0.3", "0.3", "throw_mu0.3"), ("steps_mu0", "0", "throw_mu0")]:
        dt = float(f"{res[ref]['cfl_dt_min']:.3g}")
        if dt > res[ref]["cfl_dt_min"]:
            dt = float(f"{res[ref]['cfl_dt_min'] * 0.999:.3g}")
        n = int(np.ceil(STEPS_SPAN / dt))
        out = out_of(name)
        mv.run(args, SCENE, out, steps=n, sets=base + [
            f"obstacle.{obstacle}.friction={mu}",
            f"body.ball.geometry={{sphere={{center=[{c0[0]!r},{c0[1]!r},{c0[2]!r}],radius=0.08}}}}",
            f"body.ball.velocity=[{v0[0]!r},{v0[1]!r},{v0[2]!r}]", f"simulation.time_step={{fixed={dt!r}}}",
            f"simulation.end_time={(n + 1) * dt!r}", f"output.every={dt!r}", f"output.energy_every={dt!r}"])
        res[name] = analyse(out, hf, obstacle, h)
        res[name].update({"fixed_dt": dt, "steps": n, "start_time_of_throw": t0})
        res[name]["series"]["t_offset"] = t0

    # 3. 20 m/s straight down: CFL steps with frames every 0.5 ms, then a fixed dt with a frame every step.
    drop = base + [f"obstacle.{obstacle}.friction=0.3",
                   f"body.ball.geometry={{sphere={{center={DROP20_CENTER},radius=0.08}}}}",
                   f"body.ball.velocity=[0,0,{-DROP20_SPEED}]", f"simulation.end_time={DROP20_END}"]
    out = out_of("drop20_mu0.3")
    mv.run(args, SCENE, out, sets=drop + ["output.every=0.0005", "output.energy_every=0"])
    res["drop20_mu0.3"] = analyse(out, hf, obstacle, h)
    res["drop20_mu0.3"]["cfl_dt_min"] = cfl_steps(res["drop20_mu0.3"]["series"]["e"], 0.0005).min()
    dt = float(f"{res['drop20_mu0.3']['cfl_dt_min'] * 0.999:.3g}")
    n = int(np.ceil(0.8 * DROP20_END / dt))
    out = out_of("steps20_mu0.3")
    mv.run(args, SCENE, out, steps=n, sets=drop[:-1] + [
        f"simulation.time_step={{fixed={dt!r}}}", f"simulation.end_time={(n + 1) * dt!r}", f"output.every={dt!r}",
        f"output.energy_every={dt!r}"])
    res["steps20_mu0.3"] = analyse(out, hf, obstacle, h)
    res["steps20_mu0.3"].update({"fixed_dt": dt, "steps": n})

    # 4. 20 m/s onto the dome (fast: recorded; full: asserted).
    dome_stl = os.path.join(args.results, f"{CASE}{suffix}_dome.stl")
    write_height_field_stl(dome_stl, dome)
    out = out_of("dome20_mu0.3")
    mv.run(args, SCENE, out, sets=base + [
        f"obstacle.{obstacle}.mesh={dome_stl}", f"obstacle.{obstacle}.friction=0.3",
        f"body.ball.geometry={{sphere={{center={DOME20_CENTER},radius=0.08}}}}",
        f"body.ball.velocity=[0,0,{-DROP20_SPEED}]",
        f"simulation.end_time={DROP20_END}", "output.every=0.0005", "output.energy_every=0"])
    dome_surface = HeightField(read_stl(dome_stl))
    res["dome20_mu0.3"] = analyse(out, dome_surface, obstacle, h)
    res["dome20_mu0.3"]["surface"] = dome_surface

    # 5. The penalty method: the throws and the 20 m/s drop.
    pen = [f"obstacle.{obstacle}.{PENALTY}"]
    for name, mu in (("pthrow_mu0.3", "0.3"), ("pthrow_mu0", "0")):
        out = out_of(name)
        mv.run(args, SCENE, out, sets=base + pen + [f"obstacle.{obstacle}.friction={mu}",
                                                    f"simulation.end_time={t_end}", f"output.every={every}",
                                                    "output.energy_every=0"])
        res[name] = analyse(out, hf, obstacle, h)
    out = out_of("pdrop20_mu0.3")
    mv.run(args, SCENE, out, sets=drop + pen + ["output.every=0.0005", "output.energy_every=0"])
    res["pdrop20_mu0.3"] = analyse(out, hf, obstacle, h)

    # Full mode, information: the same throw onto a flat plane z = 0.1 (normal along a grid axis) and onto
    # a plane tilted by a slope of 0.2 in x, both triangulated like the bowl (written here), with the grid
    # collider (plane_*) and the penalty method (pplane_*, keys *_penalty).
    planes = {}
    if not fast:
        for shape, zf in (("flat", lambda x, y: 0.1 + 0 * x), ("tilt", lambda x, y: 0.1 - 0.2 * (x - 0.5))):
            stl = os.path.join(args.results, f"{CASE}_{shape}.stl")
            write_height_field_stl(stl, zf)
            for prefix, key_suffix, method in (("", "", []), ("p", "_penalty", pen)):
                for mu in ("0", "0.3"):
                    out = out_of(f"{prefix}plane_{shape}_mu{mu}")
                    mv.run(args, SCENE, out, sets=base + method + [
                        f"obstacle.{obstacle}.mesh={stl}", f"obstacle.{obstacle}.friction={mu}",
                        "simulation.end_time=0.12", "output.every=0", "output.energy_every=0.001"])
                    e = mv.energy(out)
                    em = e["kinetic_energy"] + e["strain_energy"] - e["external_work"]
                    c = contact_series(out, obstacle)
                    planes[f"{shape}_mu{mu}{key_suffix}"] = {
                        "emech_end_over_E0": em[-1] / em[0],
                        "dissipated_end_over_E0": e["dissipated_energy"][-1] / em[0],
                        "pushed_total": int(c["pushed"].sum()),
                        "velocity_end": [e["momentum_x"][-1] / e["mass"][-1], e["momentum_z"][-1] / e["mass"][-1]]}

    # The every-step runs' frames are large at h = 0.01 (hundreds of MB): full mode keeps only the csv files.
    if not fast:
        for name in ("steps_mu0.3", "steps_mu0", "steps20_mu0.3"):
            for f in os.listdir(out_of(name)):
                if f.endswith(".vtu") or f == "particles.pvd":
                    os.remove(os.path.join(out_of(name), f))

    rep.data = {"cell_size": h, "end_time": t_end, "mesh": os.path.relpath(mesh, HERE), "triangles": len(tris),
                "inside_tolerance": INSIDE_TOL,
                **{k: {kk: vv for kk, vv in r.items() if kk not in ("series", "surface")} for k, r in res.items()},
                **({"planes": planes} if planes else {})}

    # Checks.
    for name, r in res.items():
        label = (f"{name}: frames with a particle below the surface by > {INSIDE_TOL:g} m (of {r['frames']}); "
                 f"min signed height {r['min_signed_height']:.3e} m at t = {r['t_min_signed_height']:.5f} s")
        rep.physics(label, r["frames_with_particles_inside"], "0", r["frames_with_particles_inside"] == 0)
    # The push-out count is a symptom (the grid collider lets particles cross the surface, and the backstop
    # puts them back): recorded, never asserted, so that a collider that no longer needs it does not fail.
    for label, names in PUSH_GROUPS:
        total = sum(res[n]["pushed_total"] for n in names)
        counts = ", ".join(f"{n} {res[n]['pushed_total']}" for n in names)
        rep.info(f"{label}: particles put back on the surface (contact.csv 'pushed', total of {counts})", total,
                 why="the backstop's work, shown: 0 would mean the collider no longer lets particles through")
    # The leak check of the contact itself (issue 22): 'pushed' counts the particles found inside the surface at
    # each step *before* the push-out puts them back, so unlike "no frame with a particle inside" it tests the
    # contact law, not the backstop. The penalty springs alone must hold the 5 m/s throws (measured 0 and 0, fast);
    # the grid collider's leak is bounded by its measured counts (fast: 200 and 151, regression).
    for name in ("pthrow_mu0.3", "pthrow_mu0"):
        rep.physics(f"{name}: particles found inside the bowl before the push-out, all steps (the springs leak)",
                    res[name]["pushed_total"], "0", res[name]["pushed_total"] == 0)
    if args.fast:
        for label, names, bound in (("grid collider, 5 m/s throws", ("throw_mu0.3", "throw_mu0"), FAST_LEAK_MAX[0]),
                                    ("grid collider, 5 m/s every step", ("steps_mu0.3", "steps_mu0"), FAST_LEAK_MAX[1])):
            total = sum(res[n]["pushed_total"] for n in names)
            rep.regression(f"{label}: particles found inside before the push-out (leak), total of {', '.join(names)}",
                           total, f"<= {bound}", total <= bound)
    for name, r in res.items():
        rep.physics(f"{name}: max E_mech / E0 - 1 (E_mech = kinetic + strain - external_work)", r["emech_max_rel"],
                    f"<= {ENERGY_GROWTH_MAX}", r["emech_max_rel"] <= ENERGY_GROWTH_MAX)
        rep.physics(f"{name}: max (E_mech + dissipated) / E0 - 1", r["total_max_rel"], f"<= {ENERGY_GROWTH_MAX}",
                    r["total_max_rel"] <= ENERGY_GROWTH_MAX)
        rep.physics(f"{name}: largest rise of E_mech above its running minimum / E0",
                    r["emech_rise_max_over_E0"], f"<= {EMECH_RISE_MAX:g}", r["emech_rise_max_over_E0"] <= EMECH_RISE_MAX)
    for name in [n for n in res if n.endswith("mu0.3")]:
        rep.physics(f"{name}: friction work (dissipated_energy at the end) / E0", res[name]["dissipated_end_over_E0"],
                    "> 0", res[name]["dissipated_end_over_E0"] > 0)
    for name in [n for n in res if n.endswith("mu0.3")]:
        ratio = res[name]["impulse_tangential"] / res[name]["impulse_normal"]
        rep.physics(f"{name}: tangential / normal impulse (Coulomb, mu = 0.3)", ratio, "<= 0.3", ratio <= 0.3)
    for name in ("throw_mu0", "steps_mu0", "pthrow_mu0"):
        d = max(abs(res[name]["dissipated_end_over_E0"]), abs(res[name]["dissipated_min_over_E0"]))
        rep.physics(f"{name}: |dissipated_energy| / E0 without friction (max over the run)", d,
                    f"< {DISSIPATED_ZERO:g}", d < DISSIPATED_ZERO)
        ratio = res[name]["impulse_tangential"] / res[name]["impulse_normal"]
        rep.physics(f"{name}: tangential / normal impulse without friction", ratio, "<= 1e-12", ratio <= 1e-12)
    for name in [n for n in res if n.startswith("throw") or n.startswith("pthrow")]:
        rep.physics(f"{name}: nearest particle to a side wall (m; the walls must not touch the ball)",
                    res[name]["wall_clearance_min"], f"> 2 h = {2 * h:g}", res[name]["wall_clearance_min"] > 2 * h)
    a, b = res["throw_mu0.3"]["emech_end_over_E0"], res["throw_mu0"]["emech_end_over_E0"]
    name = f"grid collider: E_mech / E0 at t = {t_end} s, friction 0.3 (left) below frictionless (right)"
    if fast:  # a known miss of the physics target (full mode asserts it and fails): an info line
        rep.info(name, [a, b], "left < right", a < b,
                 why="a known miss of the grid collider (its unbooked impact loss is larger without friction); "
                 "asserted in full mode; the penalty method's order below is asserted in both modes")
        for k, lo in FAST_EMECH_END_MIN.items():
            rep.regression(f"{k}: E_mech / E0 at t = {t_end} s (measured - 0.03, not a physics target)",
                           res[k]["emech_end_over_E0"], f">= {lo}", res[k]["emech_end_over_E0"] >= lo)
    else:
        rep.physics(name, [a, b], "left < right", a < b)
    a, b = res["pthrow_mu0.3"]["emech_end_over_E0"], res["pthrow_mu0"]["emech_end_over_E0"]
    rep.physics(f"penalty method (the default): E_mech / E0 at t = {t_end} s, friction 0.3 (left) below frictionless "
                "(right)", [a, b], "left < right", a < b)

    for name, r in res.items():
        extra = "".join(f", {k} {r[k]:.4g}" for k in ("cfl_dt_min", "fixed_dt") if k in r)
        print(f"INFO {CASE}: {name}: {r['particles']} particles, {r['frames']} frames to t = {r['end_time']:.4f} s; "
              f"min signed height {r['min_signed_height']:.3e} m; pushed {r['pushed_total']} in "
              f"{r['pushed_rows']} rows; "
              f"E_mech/E0: max-1 {r['emech_max_rel']:.2e}, rise {r['emech_rise_max_over_E0']:.2e}, after contact "
              f"{r['emech_after_contact_over_E0']:.4f}, end {r['emech_end_over_E0']:.4f}; dissipated/E0 "
              f"{r['dissipated_end_over_E0']:.3e}; peak normal force {r['peak_normal_force']:.1f} N (row max "
              f"{r['row_max_normal_force']:.1f} N); tangential/normal impulse "
              f"{r['impulse_tangential'] / max(r['impulse_normal'], 1e-300):.3f}; first node correction "
              f"{fmt(r['first_node_correction'])} s (gap {fmt(r['gap_at_first_node_correction'])} m), force > 1 % of "
              f"peak {fmt(r['first_force_1pc_of_peak'])} s (gap {fmt(r['gap_at_first_force_1pc_of_peak'])} m) .. "
              f"{fmt(r['last_force_1pc_of_peak'])} s; touch {fmt(r['touch_time'])} s, normal impulse before it "
              f"{fmt(r['normal_impulse_before_touch_fraction'])}; wall clearance "
              f"{r['wall_clearance_min']:.3f} m{extra}")

    if "throw_stick" in res:
        r = res["throw_stick"]
        print(f"INFO {CASE}: throw_stick: E_mech / E0 at t = {t_end} s {r['emech_end_over_E0']:.4f}, dissipated / E0 "
              f"{r['dissipated_end_over_E0']:.3g} (sticking nodes do not slip, so no friction work is booked)")
    for k, p in planes.items():
        print(f"INFO {CASE}: plane {k}: E_mech / E0 at t = 0.12 s {p['emech_end_over_E0']:.4f}, dissipated / E0 "
              f"{p['dissipated_end_over_E0']:.4f}, pushed {p['pushed_total']}, (v_x, v_z) at the end "
              f"({p['velocity_end'][0]:.3f}, {p['velocity_end'][1]:.3f}) m/s")

    plot(rep, res, hf, h, t_end)
    return rep.write()


def plot(rep, res, hf, h, t_end):
    plt = mv.plt()
    fig, ax = plt.subplots(1, 3, figsize=(20, 5.5))
    for name, ls in (("throw_mu0.3", "-"), ("throw_mu0", "--"), ("throw_stick", ":"), ("drop20_mu0.3", "-."),
                     ("dome20_mu0.3", "-.")):
        if name not in res:
            continue
        s = res[name]["series"]
        surface = res[name].get("surface", hf)
        p = ax[0].plot(s["t"], s["zc"], ls, label=f"{name}: centre")
        ground = surface.height(np.column_stack([s["xyc"], np.zeros(len(s["t"]))]))
        ax[0].plot(s["t"], ground + 0.08, ls, color=p[0].get_color(), lw=0.7, alpha=0.6,
                   label=f"{name}: bowl under the centre + R")
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("height (m)")
    ax[0].set_title(f"C5 ball in bowl, h = {h} m: ball centre height (mean particle z)")
    ax[0].legend(fontsize=7)
    for name, ls in (("throw_mu0.3", "-"), ("throw_mu0", "--")):
        s = res[name]["series"]
        e, e0 = s["e"], res[name]["E0"]
        t = e["time"]
        mu = name.split("_mu")[1]
        ax[1].plot(t, s["emech"] / e0, ls, color="k", label=f"E_mech, mu = {mu}")
        ax[1].plot(t, e["kinetic_energy"] / e0, ls, color="C0", label=f"kinetic, mu = {mu}")
        ax[1].plot(t, e["strain_energy"] / e0, ls, color="C1", label=f"strain, mu = {mu}")
        ax[1].plot(t, -e["external_work"] / e0, ls, color="C2", label=f"-external work, mu = {mu}")
        ax[1].plot(t, e["dissipated_energy"] / e0, ls, color="C3", label=f"dissipated (friction), mu = {mu}")
    ax[1].axhline(1 + ENERGY_GROWTH_MAX, color="gray", ls=":", lw=0.8)
    ax[1].set_xlabel("t (s)")
    ax[1].set_ylabel("energy / E0")
    ax[1].set_title(f"energies, E0 = {res['throw_mu0.3']['E0']:.2f} J")
    ax[1].legend(fontsize=7, ncol=2)
    for name in res:
        s = res[name]["series"]
        t0 = s.get("t_offset", 0.0)
        ax[2].plot(s["t"] + t0, s["smin"], ".-", ms=2, lw=0.6,
                   label=name + (f" (from the throw's state at {t0} s)" if t0 else ""))
    ax[2].axhline(-INSIDE_TOL, color="r", lw=0.8, label=f"-{INSIDE_TOL:g} m")
    ax[2].set_yscale("symlog", linthresh=1e-9)
    ax[2].set_xlabel("t (s; 20 m/s runs: from their own start)")
    ax[2].set_ylabel("min over particles of z - surface(x, y) (m)")
    ax[2].set_title("lowest particle above the triangulated surface, every frame")
    ax[2].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(rep.plot_path(), dpi=100)


if __name__ == "__main__":
    sys.exit(main())

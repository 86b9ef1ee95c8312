#!/usr/bin/python3
"""Writes the material reference files of this folder from closed-form solutions.

Each file is a [[material]] table, a strain path (segments of constant velocity gradient L applied
for a number of steps of size dt, F_{n+1} = (I + dt L) F_n) and checks: the stress, and optionally
the stored energy and state fields, after a given step, with a tolerance relative to a scale.
tests/unit/material_reference_test.cpp runs every file through the library's stress update.

The expected values are computed here from closed forms, independently of the C++ code:
- uniaxial strain along x, L = diag(r, 0, 0): F_xx = prod (1 + dt r_k), J = F_xx, and the sum of
  the strain increments e = sum dt r_k (what a hypoelastic rate integrates);
- simple shear, L = gamma_dot e_x (x) e_y: F = I + gamma e_x (x) e_y exactly, gamma = n dt gamma_dot.

Run `/usr/bin/python3 closed_forms.py` in this folder to rewrite the files.
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def fmt(v):
    return repr(float(v))


def write(name, header, material, dimension, dt, segments, checks, tolerance, scale):
    lines = ["# " + l if l else "#" for l in header.strip().splitlines()]
    lines.append("# Written by closed_forms.py (do not edit by hand).")
    lines.append("")
    lines.append(f"dimension = {dimension}")
    lines.append(f"dt = {fmt(dt)}                 # s")
    lines.append(f"tolerance = {fmt(tolerance)}   # relative to scale")
    lines.append(f"scale = {fmt(scale)}           # Pa (J for energies per m^3 of V0 = 1)")
    lines.append("")
    lines.append("[material]")
    for k, v in material.items():
        lines.append(f"{k} = {v}")
    for L, steps in segments:
        lines.append("")
        lines.append("[[segment]]")
        lines.append("velocity_gradient = [" + ", ".join(fmt(x) for x in L) + "]  # 1/s, row-major")
        lines.append(f"steps = {steps}")
    for c in checks:
        lines.append("")
        lines.append("[[check]]")
        lines.append(f"step = {c['step']}")
        lines.append("stress = [" + ", ".join(fmt(x) for x in c["stress"]) + "]  # Pa, row-major")
        for k in ("strain_energy", "plastic_strain"):
            if k in c:
                lines.append(f"{k} = {fmt(c[k])}")
    with open(os.path.join(HERE, name), "w") as f:
        f.write("\n".join(lines) + "\n")


def uniaxial_path(segments_r, dt):
    """Per step: (F_xx, e) along a path of (rate, steps) segments, as the exact products and sums."""
    out = [(1.0, 0.0)]
    F, e = 1.0, 0.0
    for r, steps in segments_r:
        for _ in range(steps):
            F *= 1 + dt * r
            e += dt * r
            out.append((F, e))
    return out


def diag_L(r, dim):
    L = [0.0] * (dim * dim)
    L[0] = r
    return L


def matrix(dim, xx, yy, zz=None, xy=0.0):
    m = [0.0] * (dim * dim)
    m[0] = xx
    if dim > 1:
        m[dim + 1] = yy
        m[1] = m[dim] = xy
    if dim > 2:
        m[8] = zz if zz is not None else yy
    return m


# ---- J2 in uniaxial strain: the exact piecewise-linear path -------------------------------
def j2_uniaxial(es, G, sy, H):
    """q = s_xx - s_yy and eps_p along the strain sequence es (any increments): elastic slope 2G,
    plastic slope 2G H / (3G + H) while |q| = sigma_y + H eps_p (eps_p = 2/3 |e_p| summed).
    Exact for piecewise-linear paths: within an increment the yield point is found analytically."""
    q, ep, out = 0.0, 0.0, [(0.0, 0.0)]
    for a, b in zip(es[:-1], es[1:]):
        de = b - a
        trial = q + 2 * G * de
        yld = sy + H * ep
        if abs(trial) <= yld:
            q = trial
        else:
            sign = 1.0 if trial > 0 else -1.0
            # elastic up to |q| = yld, then plastic: d|q| = 2 G H / (3 G + H) d|e|
            de_el = (sign * yld - q) / (2 * G)
            de_pl = de - de_el
            dep = 2 * G * abs(de_pl) / (3 * G + H) * 1.0  # d eps_p = 3G/(3G+H) * (2/3) |de|
            ep += dep
            q = sign * (sy + H * ep)
        out.append((q, ep))
    return out


def j2_files():
    K, G, sy = 160e9, 80e9, 400e6
    rho = 7800.0
    dt = 1e-6
    r = 10.0  # 1/s: 1e-5 strain per step; yield strain e_Y = sy / 2G = 2.5e-3 at step 250
    for H, tag in ((0.0, "perfect"), (2e9, "hardening")):
        for dim in (1, 2, 3):
            segs = [(r, 600), (-r, 900), (r, 500)]  # load past yield, unload past reverse yield, reload
            path = uniaxial_path(segs, dt)
            qs = j2_uniaxial([e for _, e in path], G, sy, H)
            material = {
                "name": '"steel"',
                "model": '"solid"',
                "density": fmt(rho),
                "eos": '{ model = "linear", bulk_modulus = %s }' % fmt(K),
                "strength": '{ model = "j2", shear_modulus = %s, yield_stress = %s, hardening_modulus = %s }'
                % (fmt(G), fmt(sy), fmt(H)),
            }
            checks = []
            for step in (100, 250, 400, 600, 800, 1000, 1200, 1500, 1700, 2000):
                F, e = path[step]
                q, ep = qs[step]
                J = F
                p = -K * math.log(J) / J
                sxx, syy = 2 * q / 3, -q / 3
                stored = 0.5 * K * math.log(J) ** 2 + J * (q * q / (6 * G))
                checks.append({"step": step, "stress": matrix(dim, sxx - p, syy - p), "strain_energy": stored,
                               "plastic_strain": ep})
            write(f"j2_uniaxial_{tag}_{dim}d.toml",
                  f"""J2 plasticity ({'elastic-perfectly plastic' if H == 0 else 'linear hardening H = %g Pa' % H}) with the
linear EOS in uniaxial strain along x ({dim}D): loading past yield, unloading past reverse
yield, reloading. Closed form: sigma = s - p I, p = -K ln(J)/J, s = q diag(2/3, -1/3, -1/3),
q = 2G (e - e_p) on the elastic branches and |q| = sigma_y + H eps_p on the plastic ones
(slope 2 G H / (3G + H)), e = sum dt L_xx. Radial return is exact on this radial path.""",
                  material, dim, dt, [(diag_L(r, dim), 600), (diag_L(-r, dim), 900), (diag_L(r, dim), 500)],
                  checks, 1e-10, sy)


# ---- simple shear of an elastic J2 solid: Jaumann and Green-Naghdi --------------------------
def jaumann_shear(gamma, G):
    """Hypoelastic, Jaumann rate: s_xy = G sin(gamma), s_xx = -s_yy = G (1 - cos(gamma))."""
    return G * (1 - math.cos(gamma)), -G * (1 - math.cos(gamma)), G * math.sin(gamma)


def green_naghdi_shear(gamma, G):
    """Hypoelastic, Green-Naghdi rate (Dienes 1979): tan(beta) = gamma / 2,
    s_xx = -s_yy = 4G [cos 2b ln cos b + b sin 2b - sin^2 b],
    s_xy = 2G cos 2b [2b - 2 tan 2b ln cos b - tan b]."""
    b = math.atan(gamma / 2)
    xx = 4 * G * (math.cos(2 * b) * math.log(math.cos(b)) + b * math.sin(2 * b) - math.sin(b) ** 2)
    xy = 2 * G * math.cos(2 * b) * (2 * b - 2 * math.tan(2 * b) * math.log(math.cos(b)) - math.tan(b))
    return xx, -xx, xy


def integrate_shear(gamma_end, G, rate, n=20000):
    """RK4 of the continuum rate equation, to check the closed forms above."""
    def rhs(g, s):
        sxx, syy, sxy = s
        D = 0.5  # per unit gamma_dot: D_xy = 1/2
        if rate == "jaumann":
            w = 0.5  # W_xy = 1/2, W_yx = -1/2: (W s - s W)
            return (2 * w * sxy, -2 * w * sxy, 2 * G * D + w * (syy - sxx))
        b = math.atan(g / 2)
        w = 1.0 / (1 + g * g / 4) / 2  # d beta / d gamma = Omega_xy of R dR^T
        return (2 * w * sxy * 1 + 0 * D, -2 * w * sxy, 2 * G * D + w * (syy - sxx))
    s, g, h = (0.0, 0.0, 0.0), 0.0, gamma_end / n
    for _ in range(n):
        k1 = rhs(g, s)
        k2 = rhs(g + h / 2, tuple(a + h / 2 * k for a, k in zip(s, k1)))
        k3 = rhs(g + h / 2, tuple(a + h / 2 * k for a, k in zip(s, k2)))
        k4 = rhs(g + h, tuple(a + h * k for a, k in zip(s, k3)))
        s = tuple(a + h / 6 * (p + 2 * q + 2 * r_ + t) for a, p, q, r_, t in zip(s, k1, k2, k3, k4))
        g += h
    return s


def shear_files():
    G, K, rho = 80e9, 160e9, 7800.0
    gamma_dot, dt, steps = 1.0, 1e-4, 100000  # gamma = 10, d gamma = 1e-4 per step
    for rate, form in (("jaumann", jaumann_shear), ("green_naghdi", green_naghdi_shear)):
        for g in (1.0, 4.0, 10.0):
            ref, got = integrate_shear(g, G, rate), form(g, G)
            for a, b in zip(ref, got):
                assert abs(a - b) < 1e-7 * G, (rate, g, ref, got)
        checks = []
        for step in range(10000, steps + 1, 10000):
            g = step * dt * gamma_dot
            xx, yy, xy = form(g, G)
            J = 1.0
            checks.append({"step": step, "stress": [xx, xy, 0.0, xy, yy, 0.0, 0.0, 0.0, 0.0],
                           "plastic_strain": 0.0})
        material = {
            "name": '"steel"',
            "model": '"solid"',
            "density": fmt(rho),
            "eos": '{ model = "linear", bulk_modulus = %s }' % fmt(K),
            "strength": '{ model = "j2", shear_modulus = %s, yield_stress = 1e30, rate = "%s" }' % (fmt(G), rate),
        }
        L = [0.0, gamma_dot, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        write(f"j2_simple_shear_{rate}.toml",
              f"""Simple shear to gamma = 10 of an elastic J2 solid (yield stress out of reach), {rate.replace('_', '-')} rate.
J = 1, so p = 0. Closed form: {form.__doc__.strip().splitlines()[0]} ... (see closed_forms.py;
checked there against an RK4 integration of the rate equation). The step's discretisation
error sets the tolerance (d gamma = 1e-4 per step).""",
              material, 3, dt, [(L, steps)], checks, 2e-3, G)


# ---- the elastic models: one closed-form stress each -----------------------------------
def elastic_files():
    dt, r, n = 1e-6, 100.0, 500  # F_xx = (1 + 1e-4)^500 ~ 1.05: 5 % uniaxial stretch
    F = (1 + dt * r) ** n
    e = n * dt * r
    J = F
    lam, mu = 5.0e9, 3.0e9
    E = 7.0e10
    cases = []
    # linear_elastic (hypoelastic, W = 0): sigma = lambda e tr I + 2 mu e along x, e = sum dt r.
    for dim in (1, 2, 3):
        cases.append((f"linear_elastic_uniaxial_{dim}d.toml", dim,
                      "linear_elastic (Jaumann rate) in uniaxial strain: sigma_xx = (lambda + 2 mu) e,\n"
                      "sigma_yy = sigma_zz = lambda e with e = sum dt L_xx (W = 0).",
                      {"name": '"m"', "model": '"linear_elastic"', "density": "1000.0",
                       "lame_lambda": fmt(lam), "shear_modulus": fmt(mu)},
                      matrix(dim, (lam + 2 * mu) * e, lam * e), None, lam + 2 * mu))
    # neo_hookean: sigma = (mu (b - I) + lambda ln J I) / J, b = F F^T = diag(F^2, 1, 1).
    for dim in (1, 2, 3):
        lj = math.log(J)
        sxx = (mu * (F * F - 1) + lam * lj) / J
        syy = lam * lj / J
        W = 0.5 * mu * (F * F + 2 - 3) - mu * lj + 0.5 * lam * lj * lj
        cases.append((f"neo_hookean_uniaxial_{dim}d.toml", dim,
                      "neo_hookean in uniaxial strain: sigma = (mu (b - I) + lambda ln J I) / J, b = diag(F^2, 1, 1),\n"
                      "W = mu/2 (tr C - 3) - mu ln J + lambda/2 (ln J)^2 (Bonet & Wood 2008, eq. 6.28).",
                      {"name": '"m"', "model": '"neo_hookean"', "density": "1000.0",
                       "lame_lambda": fmt(lam), "shear_modulus": fmt(mu)},
                      matrix(dim, sxx, syy), W, lam + 2 * mu))
    # tait_fluid: sigma = -p I + 2 eta dev(D), p = K/gamma (J^-gamma - 1).
    K, gam, eta = 2.0e6, 7.0, 10.0
    for dim in (1, 2, 3):
        p = K / gam * (J ** -gam - 1)
        dxx = r - r / 3
        dyy = -r / 3
        W = -(K / gam) * ((J ** (1 - gam) - 1) / (1 - gam) - (J - 1))
        cases.append((f"tait_fluid_uniaxial_{dim}d.toml", dim,
                      "tait_fluid in uniaxial strain: sigma = -p I + 2 eta dev(D), p = K/gamma (J^-gamma - 1),\n"
                      "dev(D) = r diag(2/3, -1/3, -1/3); W = -(K/gamma)[(J^(1-gamma) - 1)/(1 - gamma) - (J - 1)].",
                      {"name": '"m"', "model": '"tait_fluid"', "density": "1000.0",
                       "bulk_modulus": fmt(K), "gamma": fmt(gam), "viscosity": fmt(eta)},
                      matrix(dim, -p + 2 * eta * dxx, -p + 2 * eta * dyy), W, K))
    # the 1D benchmark laws
    cases.append(("linear_in_f_1d.toml", 1, "linear_in_f: P = sigma = E (F - 1), W = E/2 (F - 1)^2.",
                  {"name": '"m"', "model": '"linear_in_f"', "density": "2700.0", "youngs_modulus": fmt(E)},
                  [E * (F - 1)], 0.5 * E * (F - 1) ** 2, E))
    cases.append(("hencky_1d_1d.toml", 1, "hencky_1d: tau = E ln F, sigma = tau / F, W = E/2 (ln F)^2.",
                  {"name": '"m"', "model": '"hencky_1d"', "density": "2700.0", "youngs_modulus": fmt(E)},
                  [E * math.log(F) / F], 0.5 * E * math.log(F) ** 2, E))
    for name, dim, header, material, stress, W, scale in cases:
        c = {"step": n, "stress": stress}
        if W is not None:
            c["strain_energy"] = W
        write(name, header + f"\nPath: L_xx = {r} 1/s for {n} steps of {dt} s (F_xx = (1 + dt L_xx)^n).",
              material, dim, dt, [(diag_L(r, dim), n)], [c], 1e-10, scale)


# ---- Mie-Grueneisen EOS with J2 in uniaxial strain: the isentrope dE/dJ = -p(J, E) --------------
def mg_cold(J, rho0, c0, s, g0):
    """A(J) = p(J, E = 0): p_H (1 - Gamma0 eta / 2) in compression, rho0 c0^2 eta in tension."""
    eta = 1.0 - J
    if eta <= 0:
        return rho0 * c0 * c0 * eta
    return rho0 * c0 * c0 * eta / (1 - s * eta) ** 2 * (1 - 0.5 * g0 * eta)


def mg_energy_along(Js, rho0, c0, s, g0, sub=8):
    """E (J/m^3 of V0) at each J of the path: dE/dJ = -(A(J) + Gamma0 E), E(1) = 0, by RK4 with
    `sub` substeps between successive J (no viscosity: only the pdV work enters E)."""
    E, out = 0.0, [0.0]
    f = lambda J, E: -(mg_cold(J, rho0, c0, s, g0) + g0 * E)  # noqa: E731
    for a, b in zip(Js[:-1], Js[1:]):
        h = (b - a) / sub
        J = a
        for _ in range(sub):
            k1 = f(J, E)
            k2 = f(J + h / 2, E + h / 2 * k1)
            k3 = f(J + h / 2, E + h / 2 * k2)
            k4 = f(J + h, E + h * k3)
            E += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            J += h
        out.append(E)
    return out


def mg_files():
    rho0, c0, s, g0 = 8930.0, 3940.0, 1.489, 2.02   # copper (Steinberg; Uintah's annealed Cu set)
    G, sy = 46e9, 120e6
    dt, r = 1e-7, 1000.0  # 1/s: 1e-4 volume strain per step
    segs = [(-r, 2000), (r, 1500)]  # compress to J = 0.819 (p ~ 36 GPa), unload to J = 0.951
    path = uniaxial_path(segs, dt)
    Js = [F for F, _ in path]
    Es = mg_energy_along(Js, rho0, c0, s, g0)
    qs = j2_uniaxial([e for _, e in path], G, sy, 0.0)
    material = {
        "name": '"copper"',
        "model": '"solid"',
        "density": fmt(rho0),
        "eos": '{ model = "mie_gruneisen", sound_speed = %s, slope = %s, gamma0 = %s }' % (fmt(c0), fmt(s), fmt(g0)),
        "strength": '{ model = "j2", shear_modulus = %s, yield_stress = %s }' % (fmt(G), fmt(sy)),
    }
    for dim in (1, 3):
        checks = []
        for step in (1, 10, 200, 1000, 2000, 2500, 3000, 3500):
            J, E = Js[step], Es[step]
            q, ep = qs[step]
            p = mg_cold(J, rho0, c0, s, g0) + g0 * E
            stored = E + J * (q * q / (6 * G))
            checks.append({"step": step, "stress": matrix(dim, 2 * q / 3 - p, -q / 3 - p), "strain_energy": stored,
                           "plastic_strain": ep})
        write(f"mie_gruneisen_j2_uniaxial_{dim}d.toml",
              f"""The Mie-Gruneisen EOS (copper: c0 = {c0} m/s, s = {s}, Gamma0 = {g0}) with elastic-perfectly
plastic J2 in uniaxial strain along x ({dim}D): compression to J = 0.819, then unloading to 0.951.
Closed form: p = A(J) + Gamma0 E, A = rho0 c0^2 eta (1 - Gamma0 eta/2) / (1 - s eta)^2 (eta = 1 - J),
E along the isentrope dE/dJ = -p (RK4, 8 substeps between the path's J: the code's trapezoidal
update differs by O(dJ^2)); s from the J2 closed form; stored energy E + J q^2 / (6 G).""",
              material, dim, dt, [(diag_L(-r, dim), 2000), (diag_L(r, dim), 1500)], checks, 1e-7, 1e10)


# ---- Johnson-Cook in uniaxial strain: the steady rate state and the radial power-law path ------
def jc_files():
    """Two paths with closed forms (no heating: taylor_quinney = 0).
    - linear EOS + Johnson-Cook with B = 0, C > 0 at a constant total rate r: once the transient
      after yield has decayed (time constant A C / (2 G r), 5 steps here), every step takes
      d eps_p = (2/3) r dt exactly, so q = A (1 + C ln((2/3) r / rate0)), s = q diag(2/3, -1/3, -1/3).
    - Mie-Gruneisen + Johnson-Cook with C = 0, power-law hardening, monotonic compression: the
      radial return is exact on a radial path, |q| = 2 G (|e| - 3/2 eps_p) = A + B eps_p^n."""
    K, G, rho = 130e9, 46e9, 8960.0
    A, C, r0 = 100e6, 0.05, 1.0
    dt, r = 1e-8, -1000.0
    n_steps = 1000
    path = uniaxial_path([(r, n_steps)], dt)
    q_ss = -A * (1 + C * math.log(2.0 / 3.0 * abs(r) / r0))
    jc = ('{ model = "johnson_cook", shear_modulus = %s, a = %s, c = %s, reference_rate = %s, melt_temperature = 1356.0, '
          'specific_heat = 383.0, taylor_quinney = 0.0 }')
    for dim in (1, 3):
        checks = []
        for step in (50, 300, 600, 1000):
            F, e = path[step]
            q = 2 * G * e if step == 50 else q_ss  # elastic below yield (step 109), steady after
            p = -K * math.log(F) / F
            stored = 0.5 * K * math.log(F) ** 2 + F * q * q / (6 * G)
            c = {"step": step, "stress": matrix(dim, 2 * q / 3 - p, -q / 3 - p), "strain_energy": stored}
            checks.append(c)
        write(f"johnson_cook_rate_steady_{dim}d.toml",
              f"""Johnson-Cook (A = {A:g} Pa, B = 0, C = {C}, rate0 = {r0} 1/s, no heating) with the linear EOS
in uniaxial compression along x ({dim}D) at L_xx = {r} 1/s. Closed form: elastic to step 109
(q = 2 G e); once the transient after yield has decayed (time constant A C / (2 G |r|), 5 steps)
every step takes d eps_p = 2/3 |r| dt exactly, so q = -A (1 + C ln(2/3 |r| / rate0)) =
{q_ss:.6g} Pa; sigma = s - p I, p = -K ln(J)/J, s = q diag(2/3, -1/3, -1/3).""",
              {"name": '"copper"', "model": '"solid"', "density": fmt(rho),
               "eos": '{ model = "linear", bulk_modulus = %s }' % fmt(K),
               "strength": jc % (fmt(G), fmt(A), fmt(C), fmt(r0))},
              dim, dt, [(diag_L(r, dim), n_steps)], checks, 1e-9, A)

    rho0, c0, s_, g0 = 8930.0, 3940.0, 1.489, 2.02
    A, B, n = 90e6, 292e6, 0.31          # OFHC copper's A, B, n (Johnson & Cook 1985)
    dt, r = 1e-7, -1000.0
    n_steps = 2000
    path = uniaxial_path([(r, n_steps)], dt)
    Js = [F for F, _ in path]
    Es = mg_energy_along(Js, rho0, c0, s_, g0)

    def eps_p_at(e):
        ae = abs(e)
        if 2 * G * ae <= A:
            return 0.0
        lo, hi = 0.0, ae / 1.5
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if 2 * G * (ae - 1.5 * mid) > A + B * mid ** n:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    for dim in (1, 3):
        checks = []
        for step in (10, 20, 100, 500, 1000, 2000):
            F, e = path[step]
            ep = eps_p_at(e)
            q = -2 * G * (abs(e) - 1.5 * ep)
            p = mg_cold(F, rho0, c0, s_, g0) + g0 * Es[step]
            stored = Es[step] + F * q * q / (6 * G)
            checks.append({"step": step, "stress": matrix(dim, 2 * q / 3 - p, -q / 3 - p), "strain_energy": stored,
                           "plastic_strain": ep})
        write(f"johnson_cook_mie_gruneisen_power_law_{dim}d.toml",
              f"""Johnson-Cook with power-law hardening (A = {A:g} Pa, B = {B:g} Pa, n = {n}; C = 0, no heating)
and the Mie-Gruneisen EOS in uniaxial compression along x ({dim}D) to J = 0.819. Closed form: the
radial return is exact on this radial path, |q| = 2 G (|e| - 3/2 eps_p) = A + B eps_p^n (solved for
eps_p by bisection), e = sum dt L_xx; p = A(J) + Gamma0 E with E along the isentrope as in
mie_gruneisen_j2_uniaxial_{dim}d.toml.""",
              {"name": '"copper"', "model": '"solid"', "density": fmt(rho0),
               "eos": '{ model = "mie_gruneisen", sound_speed = %s, slope = %s, gamma0 = %s }' % (fmt(c0), fmt(s_),
                                                                                             fmt(g0)),
               "strength": ('{ model = "johnson_cook", shear_modulus = %s, a = %s, b = %s, n = %s, '
                            'melt_temperature = 1356.0, specific_heat = 383.0, taylor_quinney = 0.0 }')
               % (fmt(G), fmt(A), fmt(B), fmt(n))},
              dim, dt, [(diag_L(r, dim), n_steps)], checks, 1e-7, 1e10)


if __name__ == "__main__":
    jc_files()
    mg_files()
    j2_files()
    shear_files()
    elastic_files()

#!/usr/bin/python3
"""The mutation exercise of the test suite (tests/mutation/README.md): plant one known bug at a time
in a clean git worktree, rebuild, run the fast suite (ctest -LE verify_full) and record which tests
fail; then restore the file. A mutant that no test catches is a hole in the suite.

Each mutant is one or more exact text replacements in named files: every snippet must occur exactly
once in its file (checked for all mutants before anything is built), so a snippet that the source
has moved away from stops the run instead of planting nothing. The worktree must have no uncommitted
changes (the files are restored with `git checkout --`, which would discard them).

Usage:
  mutants.py WORKTREE [--build DIR] [--only NAME ...] [--jobs N] [--test-jobs N] [--json FILE]
  mutants.py --list

  WORKTREE      a git worktree of this repository (not the one you edit: its files are rewritten);
                make one with `git worktree add /work/mut HEAD --detach` and build it once
                (`cd /work/mut && nice -n 19 make build JOBS=1`)
  --build DIR   its configured build directory (default WORKTREE/build/release)
  --only NAME   run only these mutants (repeat, or comma-separated); 'baseline' runs only the
                unmutated suite
  --no-baseline skip the unmutated run that comes first (tests that fail there are not counted
                as catching a mutant)
  --jobs N      build jobs (default 1); --test-jobs N: ctest -j (default 2)
  --nice N      niceness of the builds and tests (default 19)
  --json FILE   also write the results as JSON

Exit status: 0 when every mutant run was caught by at least one test, 1 when one survived (or did
not compile), 2 on a usage error, a dirty worktree or a snippet not found exactly once.
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

# name, what it models, [(file, snippet, replacement)]. Each replacement compiles without warnings
# under -Wall -Wextra -Werror (no unused variable or parameter is left behind).
MUTANTS = [
    ("apic_affine",
     "P2G drops the APIC/MLS affine momentum term m_p C_p (x_i - x_p) in every P2G path (generic kernel, "
     "the 3D MLS lanes, the reference kernel): APIC and MLS become PIC-like",
     [("src/materia/transfer/p2g.hpp",
       "      if constexpr (momentum && is_affine(T)) {\n        const Mat<D>& C = p.affine[i];",
       "      if constexpr (false && momentum && is_affine(T)) {\n        const Mat<D>& C = p.affine[i];"),
      ("src/materia/transfer/cpu/p2g_mls.hpp",
       "for (int c = 0; c < 3; ++c) rec[1 + a][Ln::momentum + c] = m * C[3 * c + a];",
       "for (int c = 0; c < 3; ++c) rec[1 + a][Ln::momentum + c] = Real(0) * C[3 * c + a];"),
      ("src/materia/transfer/reference/p2g.hpp",
       "if (affine) v += p.affine[i] * dx;",
       "if (affine && false) v += p.affine[i] * dx;")]),
    ("apic_affine_fast",
     "the same, in the fast generic P2G kernel only (p2g_kernel); the reference kernel keeps the term",
     [("src/materia/transfer/p2g.hpp",
       "      if constexpr (momentum && is_affine(T)) {\n        const Mat<D>& C = p.affine[i];",
       "      if constexpr (false && momentum && is_affine(T)) {\n        const Mat<D>& C = p.affine[i];")]),
    ("neo_hookean_kirchhoff",
     "neo-Hookean stress is the Kirchhoff stress tau, not Cauchy tau / J (1/J replaced by 1; "
     "scalar and lane paths, the stored energy unchanged)",
     [("src/materia/materials/neo_hookean.hpp",
       "const T inv_j = Real(1) / J;",
       "const T inv_j = J / J;")]),
    ("cpgimp_domain",
     "the cpGIMP particle domain no longer follows F (lp = lp0): cpGIMP silently becomes uGIMP",
     [("src/materia/transfer/p2g.hpp",
       "} else if constexpr (std::is_same_v<S, shape::CpGimp>) {",
       "} else if constexpr (false && std::is_same_v<S, shape::CpGimp>) {"),
      ("src/materia/transfer/p2g.hpp",
       "} else if constexpr (std::is_same_v<S, shape::Gimp>) {",
       "} else if constexpr (std::is_same_v<S, shape::Gimp> || std::is_same_v<S, shape::CpGimp>) {")]),
    ("gravity_sign",
     "the grid update adds -g instead of +g (the energy account keeps +g)",
     [("src/materia/solver/grid_update.hpp",
       "(g.force[i] + g.external_force[i]) + gravity - damping * v;",
       "(g.force[i] + g.external_force[i]) - gravity - damping * v;")]),
    ("ghost_fold",
     "the step never folds the wall ghost layers: the mass, momentum and forces that P2G leaves on "
     "the ghost nodes outside a reflecting wall stay there instead of going to their mirror nodes "
     "(the four fold calls of the step verbs removed: USL fused and unfused, USF, MUSL's remap; the "
     "fold functions themselves, which walls_test checks, are intact)",
     [("src/materia/solver/verbs.hpp",
       "      boundary::fold_ghost_mass_momentum(c.walls, f.grid, f.grid.mass, f.grid.momentum, &f.grid.external_force,\n"
       "                                         c.gravity);\n", ""),
      ("src/materia/solver/verbs.hpp",
       "      boundary::fold_ghost_forces(c.walls, f.grid, f.grid.force, f.grid.external_force);\n", ""),
      ("src/materia/solver/verbs.hpp", "      boundary::fold_ghosts(c.walls, f.grid, c.gravity);\n", ""),
      ("src/materia/solver/verbs.hpp",
       "      boundary::fold_ghost_mass_momentum(c.walls_new, f.grid, f.grid.mass, f.grid.momentum);\n", "")]),
    ("ghost_fold_fused",
     "the same, only in USL's fused grid solve (grid_solve_fused, the default path); the unfused "
     "verbs (a coupling between the two halves, the reference kernels), USF and MUSL keep their folds",
     [("src/materia/solver/verbs.hpp", "      boundary::fold_ghosts(c.walls, f.grid, c.gravity);\n", "")]),
    ("friction_sign",
     "multi-field contact: the Coulomb tangential correction has the wrong sign (friction pushes "
     "the slip on instead of reducing it)",
     [("src/materia/contact/contact_law.hpp",
       "return dn * n + share * dt;",
       "return dn * n - share * dt;")]),
    ("cpdi_gradient_sign",
     "CPDI weight gradients have the wrong sign (grad S_i = -J^-T ...)",
     [("src/materia/shape/stencil.hpp",
       "st.g[static_cast<std::size_t>(n)] = jinv_t * gxi[static_cast<std::size_t>(n)];",
       "st.g[static_cast<std::size_t>(n)] = Real(-1) * (jinv_t * gxi[static_cast<std::size_t>(n)]);")]),
    ("tait_exponent",
     "Tait fluid pressure p = (K/gamma)(J^-(gamma-1) - 1): exponent gamma - 1 instead of gamma",
     [("src/materia/materials/tait_fluid.hpp",
       "(exp_of(-p.gamma * lj) - Real(1));",
       "(exp_of(-(p.gamma - 1) * lj) - Real(1));")]),
    ("usf_start_pass_unbooked",
     "USF's start-of-step contact pass is no longer booked (its share of the contact impulse, the "
     "energy it removes and the rigid bodies' reactions are dropped; the velocities still change): "
     "the bug issue 22 found, contact.csv's impulse short of the bodies' momentum change",
     [("src/materia/solver/contact_verbs.hpp",
       "  if (pass == ContactPass::strain_rate_only) return 0;",
       "  if (pass != ContactPass::end_of_step) return 0;")]),
    ("cfl_factor",
     "the CFL time step is twice the stated one: dt = 2 cfl h / max(c + |v|)",
     [("src/materia/solver/time_step.hpp",
       "Real dt = speed > 0 ? c.value * h / speed : c.max_dt;",
       "Real dt = speed > 0 ? 2 * c.value * h / speed : c.max_dt;")]),
]
NAMES = [m[0] for m in MUTANTS]


def log(msg):
    print(msg, flush=True)


def git(worktree, *args):
    return subprocess.run(["git", "-C", worktree, *args], capture_output=True, text=True)


def preflight(worktree, mutants):
    """Every snippet found exactly once (in the text as the earlier edits of its mutant leave it)."""
    errors = []
    for name, _, edits in mutants:
        texts = {}
        for path, old, new in edits:
            full = os.path.join(worktree, path)
            if path not in texts:
                if not os.path.isfile(full):
                    errors.append(f"{name}: {path}: no such file")
                    continue
                with open(full, encoding="utf-8") as f:
                    texts[path] = f.read()
            n = texts[path].count(old)
            if n != 1:
                errors.append(f"{name}: {path}: snippet found {n} times (must be once): {old!r}")
                continue
            texts[path] = texts[path].replace(old, new, 1)
    return errors


def apply(worktree, edits):
    files = {}
    for path, old, new in edits:
        full = os.path.join(worktree, path)
        if full not in files:
            with open(full, encoding="utf-8") as f:
                files[full] = f.read()
        if files[full].count(old) != 1:
            raise SystemExit(f"{path}: snippet not found exactly once: {old!r}")
        files[full] = files[full].replace(old, new, 1)
    for full, text in files.items():
        with open(full, "w", encoding="utf-8") as f:
            f.write(text)
    return sorted({p for p, _, _ in edits})


def restore(worktree, paths):
    r = git(worktree, "checkout", "--", *paths)
    if r.returncode != 0:
        log(f"error: could not restore {paths}: {r.stderr.strip()}")
    st = git(worktree, "status", "--porcelain").stdout.strip()
    if st:
        log(f"error: worktree not clean after restoring:\n{st}")
        sys.exit(2)


def build(args):
    t0 = time.time()
    r = subprocess.run(["nice", "-n", str(args.nice), "cmake", "--build", args.build, "-j", str(args.jobs)],
                       capture_output=True, text=True)
    out = r.stdout + r.stderr
    errors = [line for line in out.splitlines() if "error" in line.lower()][:5]
    return r.returncode == 0, time.time() - t0, errors


def details(output, limit=4):
    """The lines of a failing test's output that say what failed."""
    lines = output.splitlines()
    # verification checks ("FAIL [tier] ..."), cli_test and vtk_output ("FAIL name ..."), the fields of
    # reference_path beyond their bound ("... FAIL  (max |ref| ...)")
    picked = [l.strip() for l in lines if l.startswith("FAIL") or "  FAIL  (" in l]
    if not picked:  # googletest: the line after "Failure", or the assertion's text
        for i, l in enumerate(lines):
            if l.rstrip().endswith("Failure") and i + 1 < len(lines):
                picked.append((l.split("/")[-1].strip() + " " + " ".join(x.strip() for x in lines[i + 1:i + 3])).strip())
    if not picked:  # a run that failed: materia's message
        picked = [l.strip() for l in lines if l.lstrip().startswith("error:")][:2]
    if not picked:  # anything else: its last lines that are not blank
        picked = [l.strip() for l in lines if l.strip()][-2:]
    return [p[:300] for p in picked[:limit]]


def run_tests(args, tag):
    junit = os.path.join(args.build, f"mutation-{tag}.xml")
    t0 = time.time()
    r = subprocess.run(["nice", "-n", str(args.nice), "ctest", "-j", str(args.test_jobs), "-LE", "verify_full",
                        "--output-junit", junit], cwd=args.build, capture_output=True, text=True)
    elapsed = time.time() - t0
    failed, total = {}, 0
    try:
        root = ET.parse(junit).getroot()
        for tc in root.iter("testcase"):
            total += 1
            status = tc.get("status", "")
            if status in ("run", "notrun", "disabled") and tc.find("failure") is None:
                continue
            out = tc.findtext("system-out") or ""
            failed[tc.get("name")] = {"status": status, "details": details(out)}
    except (ET.ParseError, FileNotFoundError):
        # Fall back to ctest's summary.
        m = re.search(r"The following tests FAILED:\n(.*)", r.stdout, re.S)
        for line in (m.group(1).splitlines() if m else []):
            mm = re.match(r"\s*\d+ - (\S+) \((.*)\)", line)
            if mm:
                failed[mm.group(1)] = {"status": mm.group(2), "details": []}
    finally:
        if os.path.exists(junit):
            os.remove(junit)
    summary = [l for l in r.stdout.splitlines() if "tests passed" in l]
    return failed, total, elapsed, summary[0] if summary else ""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("worktree", nargs="?")
    ap.add_argument("--build")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--only", action="append", default=[])
    ap.add_argument("--no-baseline", action="store_true")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--test-jobs", type=int, default=2)
    ap.add_argument("--nice", type=int, default=19)
    ap.add_argument("--json")
    args = ap.parse_args()

    if args.list:
        for name, what, edits in MUTANTS:
            files = ", ".join(sorted({p for p, _, _ in edits}))
            print(f"{name:24s} {files}\n{'':24s} {what}")
        return 0
    if not args.worktree:
        ap.error("a WORKTREE is needed (or --list)")
    only = [n for o in args.only for n in o.split(",") if n]
    unknown = [n for n in only if n not in NAMES and n != "baseline"]
    if unknown:
        ap.error(f"unknown mutant(s) {', '.join(unknown)}; known: {', '.join(NAMES)}")
    mutants = [m for m in MUTANTS if not only] or [m for n in only for m in MUTANTS if m[0] == n]  # --only's order
    baseline = not args.no_baseline and (not only or "baseline" in only)

    wt = os.path.abspath(args.worktree)
    args.build = os.path.abspath(args.build or os.path.join(wt, "build", "release"))
    top = git(wt, "rev-parse", "--show-toplevel")
    if top.returncode != 0:
        log(f"error: {wt} is not a git worktree")
        return 2
    status = git(wt, "status", "--porcelain").stdout.strip()
    if status:
        log(f"error: {wt} has uncommitted changes (they would be lost when a file is restored); "
            f"commit, stash or use a clean worktree:\n{status}")
        return 2
    if not os.path.isfile(os.path.join(args.build, "CTestTestfile.cmake")):
        log(f"error: {args.build} is not a configured build directory (run `make build` in {wt} first)")
        return 2
    errors = preflight(wt, mutants)
    if errors:
        log("error: snippets do not match the source:\n  " + "\n  ".join(errors))
        return 2

    commit = git(wt, "rev-parse", "HEAD").stdout.strip()
    log(f"worktree {wt} at {commit[:12]}, build {args.build}")
    results = {"commit": commit, "mutants": [], "baseline": None}
    earlier = []  # --json FILE of an earlier run on the same commit: its other mutants are kept
    if args.json and os.path.isfile(args.json):
        with open(args.json, encoding="utf-8") as f:
            old = json.load(f)
        if old.get("commit") == commit:
            earlier = [e for e in old.get("mutants", []) if e["name"] not in [m[0] for m in mutants]]
            results["baseline"] = old.get("baseline")

    def save():
        if args.json:
            with open(args.json, "w", encoding="utf-8") as f:
                json.dump({**results, "mutants": earlier + results["mutants"]}, f, indent=1)
    t_start = time.time()
    current = []

    def on_signal(signum, _frame):
        if current:
            restore(wt, current)
        sys.exit(128 + signum)

    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)

    base_failed = set(results["baseline"]["failed"]) if results["baseline"] else set()
    if baseline:
        log("baseline: build ...")
        ok, bt, errs = build(args)
        if not ok:
            log("error: the unmutated worktree does not build:\n  " + "\n  ".join(errs))
            return 2
        failed, total, tt, summ = run_tests(args, "baseline")
        base_failed = set(failed)
        log(f"baseline: build {bt:.0f} s, tests {tt:.0f} s: {summ}")
        for t in sorted(failed):
            log(f"  already failing: {t}")
        results["baseline"] = {"failed": sorted(failed), "tests": total, "build_s": round(bt), "test_s": round(tt)}
        save()

    for name, what, edits in mutants:
        log(f"{name}: {what}")
        current[:] = apply(wt, edits)
        try:
            ok, bt, errs = build(args)
            entry = {"name": name, "what": what, "files": current[:], "build_s": round(bt), "compiled": ok}
            if not ok:
                log(f"  build FAILED ({bt:.0f} s): the mutant is invalid\n    " + "\n    ".join(errs))
            else:
                failed, total, tt, summ = run_tests(args, name)
                caught = {t: v for t, v in failed.items() if t not in base_failed}
                entry.update({"test_s": round(tt), "tests": total, "failed": caught,
                              "also_failing_in_baseline": sorted(set(failed) & base_failed)})
                log(f"  build {bt:.0f} s, tests {tt:.0f} s: {summ}")
                if not caught:
                    log("  SURVIVED: no test fails")
                for t in sorted(caught):
                    log(f"  caught by {t}")
                    for d in caught[t]["details"]:
                        log(f"      {d}")
            results["mutants"].append(entry)
            save()
        finally:
            restore(wt, current)
            current.clear()
    results["total_s"] = round(time.time() - t_start)
    log(f"\ntotal {results['total_s'] / 60:.1f} min on {commit[:12]}")
    log("| mutant | failing tests |\n|---|---|")
    survived = 0
    for e in earlier + results["mutants"]:
        if not e["compiled"]:
            cell = "(did not compile)"
            survived += 1
        elif not e["failed"]:
            cell = "**none: survived**"
            survived += 1
        else:
            cell = ", ".join(sorted(e["failed"]))
        log(f"| {e['name']} | {cell} |")
    save()
    # The build directory holds the last mutant's objects until the next build: rebuild it clean.
    if results["mutants"]:
        log("rebuilding the restored worktree ...")
        build(args)
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())

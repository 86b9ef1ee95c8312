#!/usr/bin/env python3
"""The bad-input corpus and a mutation fuzzer over the example scenes (issue 23).

    fuzz_test.py MATERIA corpus [--sanitized]
    fuzz_test.py MATERIA mutations [--runs N] [--time-limit S] [--seed K] [--keep DIR] [--sanitized] [--verbose]
    fuzz_test.py MATERIA all ...   (both; what `make asan-fuzz` runs)

corpus: every scene of tests/fuzz/corpus (written by tests/fuzz/make_corpus.py) is run as its
header says (`# command:`), and must end with the exit code of `# expect-exit:` and print each
`# expect-stderr:` / `# expect-stdout:` fragment.

mutations: N mutated copies of the example scenes (numbers replaced by special or scaled values,
strings, keys and table headers changed, lines deleted, repeated or swapped, the file truncated or
sprinkled with bytes), a fixed seed so a failure reproduces. Each goes through `materia check`,
and when valid, `materia run --steps 10`. Stops early, passing, at the time limit.

Both assert for every process: no crash and no hang (a timeout), exit code 0, 1 or 2 only, an
error message that is short and holds no control characters, nothing written for exit 2, a valid
run.json for exits 0 and 1; with --sanitized, no AddressSanitizer or UBSan report."""
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CORPUS = os.path.join(ROOT, "tests", "fuzz", "corpus")
EXAMPLES = os.path.join(ROOT, "examples")

MATERIA = None
SANITIZED = False
VERBOSE = False  # --verbose: print the mutations that end with exit 1 and their message
SANITIZER_MARKS = ["ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:", "SUMMARY: UndefinedBehavior"]
MAX_MESSAGE = 4000  # characters of stderr for a refused scene


class Failure(Exception):
    pass


def timeout(seconds):
    return seconds * (8 if SANITIZED else 1)


def materia(args, seconds, cwd=None):
    """(exit code, stdout, stderr, wall s); a timeout is a Failure (a hang)."""
    start = time.time()
    try:
        p = subprocess.run([MATERIA] + args, capture_output=True, timeout=timeout(seconds), cwd=cwd)
    except subprocess.TimeoutExpired:
        raise Failure("no answer within %d s (a hang): materia %s" % (timeout(seconds), " ".join(args)))
    out = p.stdout.decode("utf-8", "replace")
    err = p.stderr.decode("utf-8", "replace")
    return p.returncode, out, err, time.time() - start


def invariants(what, code, out, err, output_dir=None):
    """The properties every run must have; output_dir: the directory of a `run`."""
    for mark in SANITIZER_MARKS:
        if mark in err:
            raise Failure("%s: sanitizer report:\n%s" % (what, err[-3000:]))
    if code < 0:
        raise Failure("%s: killed by signal %d (a crash):\n%s" % (what, -code, err[-2000:]))
    if code not in (0, 1, 2):
        raise Failure("%s: exit code %d (only 0, 1 and 2 are materia's):\n%s" % (what, code, err[-2000:]))
    if "terminate called" in err or "Assertion" in err:
        raise Failure("%s: an uncaught exception or failed assertion:\n%s" % (what, err[-2000:]))
    if code == 2 and len(err) > MAX_MESSAGE:
        raise Failure("%s: a %d-character error message" % (what, len(err)))
    bad = [c for c in err + out if ord(c) < 0x20 and c not in "\n\r\t"]
    if bad:
        raise Failure("%s: control characters %r reach the terminal" % (what, sorted(set(bad))))
    if output_dir is not None:
        if code == 2 and os.path.exists(output_dir):
            raise Failure("%s: exit 2 (bad input) but %s was written" % (what, output_dir))
        if code in (0, 1):
            try:
                with open(os.path.join(output_dir, "run.json")) as f:
                    status = json.load(f)["status"]
            except (OSError, ValueError, KeyError) as e:
                raise Failure("%s: exit %d without a valid run.json: %s" % (what, code, e))
            want = "completed" if code == 0 else "failed"
            if status != want:
                raise Failure("%s: exit %d but run.json says %r" % (what, code, status))


def header(path):
    h = {"command": "check", "exit": None, "stderr": [], "stdout": [], "mkdir": None}
    with open(path, encoding="utf-8") as f:
        for line in f:
            if not line.startswith("# "):
                break
            key, _, value = line[2:].rstrip("\n").partition(": ")
            if key == "command":
                h["command"] = value
            elif key == "expect-exit":
                h["exit"] = int(value)
            elif key in ("expect-stderr", "expect-stdout"):
                h[key[7:]].append(value)
            elif key == "mkdir":
                h["mkdir"] = value
    if h["exit"] is None:
        raise Failure("%s: no '# expect-exit:' line" % path)
    return h


def run_scene(scene, command, tag, tmp, seconds):
    """Run `materia COMMAND scene` the way the fuzzer does; returns (code, out, err, output dir or None)."""
    words = command.split()
    args = [words[0], scene] + words[1:]
    output_dir = None
    if words[0] == "run":
        output_dir = os.path.join(tmp, "out_" + tag)
        args += ["--output", output_dir, "--quiet", "--threads", "1"]
    code, out, err, _ = materia(args, seconds)
    return code, out, err, output_dir


def corpus(tmp):
    work = os.path.join(tmp, "corpus")
    shutil.copytree(CORPUS, work)
    cases = sorted(f for f in os.listdir(work) if f.endswith(".toml"))
    if len(cases) < 40:
        raise Failure("the corpus holds %d cases (expected the issue's ~50)" % len(cases))
    failures = []
    start = time.time()
    for name in cases:
        path = os.path.join(work, name)
        h = header(path)
        if h["mkdir"]:
            os.makedirs(os.path.join(work, h["mkdir"]), exist_ok=True)
        try:
            code, out, err, output_dir = run_scene(path, h["command"], name[:-5], tmp, 60)
            what = "corpus %s (%s)" % (name, h["command"])
            invariants(what, code, out, err, output_dir)
            if code != h["exit"]:
                raise Failure("%s: exit %d, expected %d:\n%s" % (what, code, h["exit"], err.strip()[:1500]))
            for frag in h["stderr"]:
                if frag not in err:
                    raise Failure("%s: stderr lacks %r:\n%s" % (what, frag, err.strip()[:1500]))
            for frag in h["stdout"]:
                if frag not in out:
                    raise Failure("%s: stdout lacks %r:\n%s" % (what, frag, out.strip()[:1500]))
        except Failure as e:
            failures.append(str(e))
    print("corpus: %d cases in %.1f s, %d failed" % (len(cases), time.time() - start, len(failures)))
    return failures


# ---- mutations ---------------------------------------------------------------------------------

SPECIAL_NUMBERS = ["0", "-0.0", "-1", "1", "2", "0.5", "1e300", "-1e300", "1e-300", "1.7e308", "-1.7e308", "nan",
                   "inf", "-inf", "+inf", "99999999999999999999", "-9223372036854775808", "4294967297", "1e-9",
                   '"abc"', '""', "[]", "{}", "true", "[1, 2, 3, 4]", '"1/0"', '"0/0"', '"sqrt(-1)"', '"t"']
SPECIAL_STRINGS = ["", "x", "nan", "1/0", "sqrt(-1)", "X * 1e308", "a,b", "a\\nb", "a\\u001bb", "../../etc/passwd",
                   "/dev/zero", "/", ".", "q" * 300, "bspline2", "fixed", "slip", "open", "single", "body", "sin(",
                   "((((((((((((((((((((X))))))))))))))))))))", "t" * 3, "\\u00e9"]
KEYS = ["dimension", "end_time", "time_step", "shape", "transfer", "scheme", "gravity", "origin", "size", "cell_size",
        "boundary", "name", "model", "density", "youngs_modulus", "poisson_ratio", "material", "geometry",
        "velocity", "rigid", "every", "energy_every", "fields", "friction", "mesh", "particles_per_cell", "cfl",
        "fixed", "max", "min", "radius", "center", "box", "sphere", "union", "difference", "file", "steps",
        "precision", "kernels", "format", "nosuchkey"]
HEADERS = ["[simulation]", "[grid]", "[[material]]", "[[body]]", "[output]", "[contact]", "[[obstacle]]",
           "[limits]", "[[load]]", "[simulation.time_step]", "[grid]\n[grid]"]
NUMBER = re.compile(r"(?<![\w.\"])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.\"])")
STRING = re.compile(r'"(?:[^"\\\n]|\\.)*"')
KEY = re.compile(r"(?m)^(\s*)([A-Za-z_][A-Za-z_0-9]*)(\s*=)")


def mutate(text, rng):
    """One random edit of a scene text; returns (new text, description)."""
    lines = text.split("\n")
    op = rng.choice(["number", "number", "number", "scale", "scale", "string", "string", "key", "header", "delete",
                     "duplicate", "swap", "truncate", "bytes", "array"])
    if op in ("number", "scale"):
        spots = list(NUMBER.finditer(text))
        if spots:
            m = rng.choice(spots)
            if op == "number":
                new = rng.choice(SPECIAL_NUMBERS)
            else:
                try:
                    new = repr(float(m.group()) * 10.0 ** rng.choice([-6, -3, -2, -1, 1, 2, 3, 6]))
                except ValueError:
                    new = "1"
            return text[:m.start()] + new + text[m.end():], "%s %r -> %r" % (op, m.group(), new)
    if op == "string":
        spots = list(STRING.finditer(text))
        if spots:
            m = rng.choice(spots)
            new = '"%s"' % rng.choice(SPECIAL_STRINGS)
            return text[:m.start()] + new + text[m.end():], "string %s -> %s" % (m.group()[:40], new[:40])
    if op == "key":
        spots = list(KEY.finditer(text))
        if spots:
            m = rng.choice(spots)
            new = rng.choice(KEYS)
            return text[:m.start(2)] + new + text[m.end(2):], "key %s -> %s" % (m.group(2), new)
    if op == "header":
        spots = [k for k, l in enumerate(lines) if l.startswith("[")]
        if spots:
            k = rng.choice(spots)
            old, lines[k] = lines[k], rng.choice(HEADERS)
            return "\n".join(lines), "header %s -> %s" % (old, lines[k])
    if op == "delete" and lines:
        k = rng.randrange(len(lines))
        old = lines.pop(k)
        return "\n".join(lines), "delete line %d %r" % (k + 1, old[:40])
    if op == "duplicate" and lines:
        k = rng.randrange(len(lines))
        lines.insert(k, lines[k])
        return "\n".join(lines), "duplicate line %d %r" % (k + 1, lines[k][:40])
    if op == "swap" and len(lines) > 1:
        a, b = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[a], lines[b] = lines[b], lines[a]
        return "\n".join(lines), "swap lines %d and %d" % (a + 1, b + 1)
    if op == "truncate" and text:
        k = rng.randrange(len(text))
        return text[:k], "truncate at %d" % k
    if op == "bytes" and text:
        k = rng.randrange(len(text))
        junk = "".join(chr(rng.choice([0, 1, 7, 9, 27, 34, 39, 61, 91, 93, 123, 125, 0xe9, 0xfffd, 0x2028]))
                       for _ in range(rng.randint(1, 4)))
        return text[:k] + junk + text[k:], "bytes %r at %d" % (junk, k)
    if op == "array":
        spots = list(re.finditer(r"\[([^\[\]\n]*)\]", text))
        if spots:
            m = rng.choice(spots)
            items = [s for s in m.group(1).split(",") if s.strip()]
            items = items[:-1] if items and rng.random() < 0.5 else items + [rng.choice(["0.0", "1", '"x"'])]
            new = "[" + ", ".join(i.strip() for i in items) + "]"
            return text[:m.start()] + new + text[m.end():], "array %s -> %s" % (m.group()[:40], new[:40])
    return text + "\n" + rng.choice(KEYS) + " = 1\n", "append a key"


def seeds(tmp):
    """The example scenes, copied with the files they read (relative paths keep working)."""
    work = os.path.join(tmp, "examples")
    shutil.copytree(EXAMPLES, work, ignore=shutil.ignore_patterns("*.py", "CMakeLists.txt", "__pycache__"))
    found = []
    for d in sorted(os.listdir(work)):
        path = os.path.join(work, d, "scene.toml")
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                found.append((os.path.join(work, d), f.read()))
    return found


def mutations(tmp, runs, limit, seed, keep):
    rng = random.Random(seed)
    scenes = seeds(tmp)
    counts = {}
    failures = []
    start = time.time()
    done = 0
    for i in range(runs):
        if time.time() - start > limit:
            break
        folder, text = rng.choice(scenes)
        edits = []
        for _ in range(rng.choice([1, 1, 1, 2, 3])):
            text, what = mutate(text, rng)
            edits.append(what)
        path = os.path.join(folder, "mutant_%04d.toml" % i)
        with open(path, "w", encoding="utf-8", errors="surrogatepass") as f:
            f.write(text)
        label = "mutation %d of %s (%s)" % (i, os.path.basename(folder), "; ".join(edits))
        try:
            code, out, err, _ = materia(["check", path], 60)
            invariants(label + " check", code, out, err)
            outcome = "check %d" % code
            if code == 0:
                mem = re.search(r"memory estimate:\s+([\d.]+) MiB", out)
                if mem and float(mem.group(1)) > 1024:
                    outcome = "check 0, run skipped (over 1 GiB)"
                else:
                    code, out, err, output_dir = run_scene(path, "run --steps 10", "m%04d" % i, tmp, 120)
                    invariants(label + " run --steps 10", code, out, err, output_dir)
                    outcome = "check 0, run %d" % code
                    shutil.rmtree(output_dir, ignore_errors=True)
            counts[outcome] = counts.get(outcome, 0) + 1
            if VERBOSE and code == 1:
                print("%s: %s: %s" % (label, outcome, err.strip().splitlines()[-1][:300] if err.strip() else ""))
            os.remove(path)
        except Failure as e:
            failures.append(str(e))
            if keep:
                os.makedirs(keep, exist_ok=True)
                shutil.copy(path, keep)
        done += 1
    wall = time.time() - start
    print("mutations: %d of %d in %.1f s (seed %d), %d failed: %s" % (
        done, runs, wall, seed, len(failures), ", ".join("%s: %d" % kv for kv in sorted(counts.items()))))
    if done < min(runs, 20):
        failures.append("only %d mutations ran within the %d s limit" % (done, limit))
    return failures


def main(argv):
    global MATERIA, SANITIZED, VERBOSE
    if len(argv) < 3 or argv[2] not in ("corpus", "mutations", "all"):
        print(__doc__)
        return 2
    MATERIA = os.path.abspath(argv[1])
    opts = argv[3:]

    def option(name, default):
        return type(default)(opts[opts.index(name) + 1]) if name in opts else default

    SANITIZED = "--sanitized" in opts
    VERBOSE = "--verbose" in opts
    runs, limit, seed, keep = option("--runs", 300), option("--time-limit", 240), option("--seed", 2026), \
        option("--keep", "")
    failures = []
    with tempfile.TemporaryDirectory(prefix="materia_fuzz_") as tmp:
        if argv[2] in ("corpus", "all"):
            failures += corpus(tmp)
        if argv[2] in ("mutations", "all"):
            failures += mutations(tmp, runs, limit, seed, keep)
    for f in failures:
        print("FAIL: " + f + "\n")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

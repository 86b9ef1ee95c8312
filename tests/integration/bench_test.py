"""`materia bench --json` prints one complete result line per case with the documented fields, in
double and in single precision.

Usage: bench_test.py MATERIA. Runs the dam-break deck for a few steps (the 3D decks are too long
for the test suite) and checks the fields, their types and the physics checks: particle count,
positive throughput, mean velocity under gravity.
"""
import json
import subprocess
import sys

FIELDS = ["case", "dim", "shape", "transfer", "scheme", "precision", "threads", "particles", "steps",
          "particle_steps_per_second", "bytes_per_particle", "mean_velocity", "velocity_rms"]

materia = sys.argv[1]
r = subprocess.run([materia, "bench", "--case", "dambreak2d", "--steps", "5", "--threads", "1", "--json"],
                   capture_output=True, text=True)
assert r.returncode == 0, r.stderr
lines = [l for l in r.stdout.splitlines() if l.strip()]
assert len(lines) == 1, lines
d = json.loads(lines[0])
missing = [f for f in FIELDS if f not in d]
assert not missing, f"missing fields {missing}"
assert d["case"] == "dambreak2d" and d["dim"] == 2 and d["threads"] == 1 and d["steps"] == 5, d
assert d["particles"] == 6400, d["particles"]
assert d["particle_steps_per_second"] > 0 and d["bytes_per_particle"] > 0, d
assert len(d["mean_velocity"]) == 3 and d["mean_velocity"][1] < 0, d["mean_velocity"]
bad = subprocess.run([materia, "bench", "--case", "no_such_case"], capture_output=True, text=True)
assert bad.returncode == 2 and "no_such_case" in bad.stderr, (bad.returncode, bad.stderr)
bad = subprocess.run([materia, "bench", "--precision", "half"], capture_output=True, text=True)
assert bad.returncode == 2, bad.returncode
# The single-precision build runs the same deck to the same mean velocity (to single precision).
r = subprocess.run([materia, "bench", "--case", "dambreak2d", "--steps", "5", "--threads", "1", "--json",
                    "--precision", "single"], capture_output=True, text=True)
assert r.returncode == 0, r.stderr
s = json.loads(r.stdout.splitlines()[0])
assert s["precision"] == "single" and s["particles"] == 6400, s
assert abs(s["mean_velocity"][1] - d["mean_velocity"][1]) <= 1e-5 * abs(d["mean_velocity"][1]) + 1e-7, (s, d)
print("PASS bench: one JSON line with the documented fields; single precision matches; bad case and precision exit 2")

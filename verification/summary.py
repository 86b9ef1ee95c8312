"""Table of the measured errors and orders of every verification case (after `make verify`).

Reads the <case>[_fast].json files the cases wrote and prints a Markdown table, with the tier of every
check (physics: a target from physics or verification/TARGETS.md; regression: a bound measured from this
code's own past output; info: recorded, never fails), and a count per case and tier; also writes it
to <results>/summary.md. JSONs written before the tiers existed show the tier as "?".
"""
import argparse
import glob
import json
import os

p = argparse.ArgumentParser()
p.add_argument("--results", default="build/release/verification")
a = p.parse_args()
rows = []
for f in sorted(glob.glob(os.path.join(a.results, "*.json"))):
    with open(f) as fh:
        r = json.load(fh)
    if not isinstance(r, dict) or "case" not in r:
        continue
    for c in r.get("checks", []):
        tier = c.get("tier", "?")
        if tier == "info":
            held = c.get("holds")
            result = "INFO" + ("" if held is None else " (met)" if held else " (not met)")
        else:
            result = "PASS" if c["pass"] else "FAIL"
        rows.append((r["case"], r.get("mode", "?"), tier, c["name"], c["measured"], c.get("target"), result))


def fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    return str(v).replace("|", "\\|")


lines = ["| case | mode | tier | check | measured | target | result |", "|---|---|---|---|---|---|---|"]
lines += [f"| {c} | {m} | {t} | {fmt(n)} | {fmt(v)} | {fmt(g)} | {s} |" for c, m, t, n, v, g, s in rows]

# Per case and mode: passes and failures of each asserted tier, and the info lines.
counts = {}
for c, m, t, *_, s in rows:
    k = counts.setdefault((c, m), {"physics": [0, 0], "regression": [0, 0], "?": [0, 0], "info": 0})
    if t == "info":
        k["info"] += 1
    else:
        k.setdefault(t, [0, 0])[0 if s == "PASS" else 1] += 1
lines += ["", "| case | mode | physics pass / fail | regression pass / fail | info |", "|---|---|---|---|---|"]
for (c, m), k in counts.items():
    lines.append(f"| {c} | {m} | {k['physics'][0]} / {k['physics'][1]} | {k['regression'][0]} / {k['regression'][1]} "
                 f"| {k['info']} |" + (f" untiered {k['?'][0]} / {k['?'][1]}" if sum(k["?"]) else ""))
text = "\n".join(lines) + "\n"
print(text)
with open(os.path.join(a.results, "summary.md"), "w") as f:
    f.write(text)
tot = {t: [sum(1 for r in rows if r[2] == t and r[6] == s) for s in ("PASS", "FAIL")]
       for t in ("physics", "regression", "?")}
info = sum(1 for r in rows if r[2] == "info")
passed = sum(v[0] for v in tot.values())
failed = sum(v[1] for v in tot.values())
print(f"{passed} passed, {failed} failed (physics {tot['physics'][0]} passed, {tot['physics'][1]} failed; regression "
      f"{tot['regression'][0]} passed, {tot['regression'][1]} failed"
      + (f"; untiered {tot['?'][0]} passed, {tot['?'][1]} failed" if sum(tot["?"]) else "") + f"); {info} info lines")

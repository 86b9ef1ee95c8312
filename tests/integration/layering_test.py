#!/usr/bin/python3
"""The module layering of ARCHITECTURE.md, enforced: every #include "materia/MODULE/..." in
src/materia/<module>/ must name the module itself or one it may include (the table below, which
ARCHITECTURE.md's module diagram shows). A new include across the layers fails here; the one known
exception (penalty obstacles deposit like P2G) is listed with its file. Threads are the parallel
layer's: no OpenMP and no thread_local state outside parallel/ and the application (app/ sets the
thread count).

Usage: layering_test.py [SRC_ROOT]
"""
import os
import re
import sys

LOWER = {
    "core": [],
    "parallel": [],
    "grid": ["core"],
    "shape": ["core", "grid"],
    "particles": ["core"],
    "transfer": ["core", "grid", "particles", "shape"],
    "materials": ["core", "particles"],
    "boundary": ["core", "grid", "particles"],
    "contact": ["core", "grid", "particles", "shape", "transfer"],
    "solver": ["core", "grid", "particles", "shape", "transfer", "materials", "boundary", "contact"],
    "scene": ["core", "grid", "particles", "shape", "transfer", "materials", "boundary", "contact", "solver"],
    "io": ["core", "grid", "particles", "solver"],
    "app": ["core", "grid", "particles", "shape", "transfer", "materials", "boundary", "contact", "solver", "scene",
            "io"],
}
# Every module above core may run loops through the parallel layer.
for m in LOWER:
    if m not in ("core", "parallel"):
        LOWER[m].append("parallel")
# Known crossings (file, included module): boundary/penalty.hpp and boundary/contact_walls.hpp
# deposit their springs through the P2G weights (ARCHITECTURE.md, modules).
EXCEPTIONS = {("boundary/penalty.hpp", "shape"), ("boundary/penalty.hpp", "transfer"),
              ("boundary/contact_walls.hpp", "shape"), ("boundary/contact_walls.hpp", "transfer")}
INCLUDE = re.compile(r'#include "materia/([a-z_0-9]+)/')
THREADING = re.compile(r'#\s*pragma\s+omp|#include\s*<omp\.h>|\bthread_local\b|\bomp_[a-z_]+\(')
THREAD_MODULES = ("parallel", "app")


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "src", "materia")
    bad, seen = [], 0
    for module in sorted(os.listdir(root)):
        path = os.path.join(root, module)
        if not os.path.isdir(path):
            continue
        if module not in LOWER:
            bad.append(f"{module}/: a module the layering table does not know (add it to LOWER and ARCHITECTURE.md)")
            continue
        for dirpath, _, files in os.walk(path):
            for f in files:
                rel = os.path.relpath(os.path.join(dirpath, f), root)
                with open(os.path.join(dirpath, f)) as fh:
                    for n, line in enumerate(fh, 1):
                        code = line.split("//", 1)[0]
                        if module not in THREAD_MODULES and THREADING.search(code):
                            bad.append(f"{rel}:{n}: OpenMP or thread_local outside the parallel layer "
                                       "(use parallel/exec.hpp and parallel/scratch.hpp)")
                        m = INCLUDE.match(line.strip())
                        if not m:
                            continue
                        seen += 1
                        dep = m.group(1)
                        if dep == module or dep in LOWER[module] or (rel, dep) in EXCEPTIONS:
                            continue
                        bad.append(f"{rel}:{n}: {module} includes {dep}, which it may not (ARCHITECTURE.md, modules)")
    for b in bad:
        print(b)
    print(f"{seen} includes checked, {len(bad)} violations")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The include graph follows the pipeline's layers (README, "Layout"): a folder of include/gransph/
or src/ includes only its own layer and the layers below it. io/ sits beside time/: it sees the
particles and scene data and the physics' stress invariants through a narrow view, never time/.
physics/ never includes parallel/ (the physics calls no MPI). Exits non-zero naming each
offending include."""
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
order = ["core", "geometry", "particles", "neighbours", "parallel", "physics", "scene", "time", "app"]
allowed = {layer: set(order[: i + 1]) for i, layer in enumerate(order)}
allowed["physics"].discard("parallel")
allowed["io"] = {"core", "geometry", "particles", "physics", "scene", "io"}
allowed["app"] |= {"io"}

include = re.compile(r'#include\s+"gransph/([a-z_]+)/')
bad, files = [], 0
for top in ("include/gransph", "src"):
    base = os.path.join(root, top)
    for dirpath, _, names in os.walk(base):
        rel = os.path.relpath(dirpath, base)
        if rel == ".":
            continue
        layer = rel.split(os.sep)[0]
        if layer not in allowed:
            bad.append(f"{top}/{rel}: not a known layer ({', '.join(order + ['io'])})")
            continue
        for name in names:
            if not name.endswith((".hpp", ".cpp")):
                continue
            files += 1
            path = os.path.join(dirpath, name)
            for n, line in enumerate(open(path, encoding="utf-8"), 1):
                m = include.search(line)
                if m and m.group(1) not in allowed[layer]:
                    bad.append(f"{os.path.relpath(path, root)}:{n}: {layer}/ includes {m.group(1)}/")
for b in bad:
    print(b)
print(f"layering: {files} files checked, {len(bad)} offending includes")
sys.exit(1 if bad or files == 0 else 0)

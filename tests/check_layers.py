#!/usr/bin/env python3
"""Every #include "engine/<folder>/..." in engine/ points to the file's own folder or one that engine/LAYERS
lets that folder use; prints each violation and exits 1 if there is one."""
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
engine = os.path.join(root, "engine")
allowed = {}
for line in open(os.path.join(engine, "LAYERS")):
    line = line.split("#")[0].strip()
    if line:
        name, _, deps = line.partition(":")
        allowed[name.strip()] = set(deps.split())
bad = []
for name, deps in allowed.items():  # each folder uses only folders listed above it: no cycles
    above = list(allowed)[:list(allowed).index(name)]
    bad += [f"engine/LAYERS: {name} uses {d}, which is not listed above it" for d in deps if d not in above]
seen = 0
include = re.compile(r'^\s*#\s*include\s+"engine/([^"/]+)/?([^"]*)"')
for folder in sorted(os.listdir(engine)):
    path = os.path.join(engine, folder)
    if not os.path.isdir(path):
        continue
    if folder not in allowed:
        bad.append(f"engine/{folder}/: not a folder of engine/LAYERS")
        continue
    for name in sorted(os.listdir(path)):
        for n, line in enumerate(open(os.path.join(path, name), errors="replace"), 1):
            m = include.match(line)
            if not m:
                continue
            seen += 1
            target = m.group(1)
            if not m.group(2):
                bad.append(f"engine/{folder}/{name}:{n}: includes engine/{target} outside every folder")
            elif target != folder and target not in allowed[folder]:
                bad.append(f"engine/{folder}/{name}:{n}: {folder} may not include engine/{target}/ "
                           f"(engine/LAYERS: {folder} uses {' '.join(sorted(allowed[folder])) or 'nothing'})")
for b in bad:
    print(b)
print(f"{seen} includes checked, {len(bad)} violations")
sys.exit(1 if bad or seen == 0 else 0)

#!/usr/bin/env python3
"""Lines per production file and per function (Universal Ctags' end lines) of a pursuit tree: production is
every module folder (core, world, protocol, coordinator, agents, dds, runtime, view, cli), not tests/, bench/,
examples/ or generated code. Usage: bench/code_size.py [TREE] (default: this checkout)."""
import json, os, statistics, subprocess, sys
root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
mods = ['core', 'world', 'protocol', 'coordinator', 'agents', 'dds', 'runtime', 'view', 'cli']
files = []
for m in mods:
    d = os.path.join(root, m)
    for dp, _, fs in os.walk(d):
        for f in fs:
            if f.endswith(('.cpp', '.hpp', '.h')):
                files.append(os.path.join(dp, f))
lines = {}
for f in files:
    with open(f, encoding='utf-8', errors='replace') as fh:
        lines[os.path.relpath(f, root)] = sum(1 for _ in fh)
vals = sorted(lines.values())
print(f"production files: {len(vals)}, lines max {max(vals)}, median {statistics.median(vals)}")
big = sorted(lines.items(), key=lambda kv: -kv[1])
print("over 400:", [f"{k} {v}" for k, v in big if v > 400])
print("largest 8:", [f"{k} {v}" for k, v in big[:8]])
out = subprocess.run(['ctags', '-x', '--_xformat=%N %F %n %e', '--kinds-c++=f', '--fields=+ne', '-R', '--languages=C++']
                     + [f for f in files if f.endswith('.cpp')], capture_output=True, text=True).stdout
funcs = []
for line in out.splitlines():
    parts = line.rsplit(' ', 3)
    if len(parts) != 4: continue
    name, path, start, end = parts
    try: n = int(end) - int(start) + 1
    except ValueError: continue
    funcs.append((n, os.path.relpath(path, root), name))
funcs.sort(reverse=True)
print(f"functions: {len(funcs)}, lines max {funcs[0][0]}, median {statistics.median(f[0] for f in funcs)}")
print("longest 10:", [f"{p}:{n} {l}" for l, p, n in funcs[:10]])
print("over 60:", len([f for f in funcs if f[0] > 60]))

#!/usr/bin/env python3
"""Repeats the four PFM scans of `btfx simulate` to N x N texels (periodic tiling; a scale test, not a material)."""
import sys

def read_pfm(path):
    with open(path, 'rb') as f:
        data = f.read()
    parts, at = [], 0
    while len(parts) < 3:
        end = data.index(b'\n', at)
        parts.append(data[at:end]); at = end + 1
    w, h = map(int, parts[1].split())
    ch = 3 if parts[0] == b'PF' else 1
    return parts[0], w, h, ch, parts[2], data[at:]

src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
for o in ('000', '090', '180', '270'):
    kind, w, h, ch, scale, body = read_pfm(f'{src}/scan_{o}.pfm')
    row = w * ch * 4
    reps, rest = divmod(n, w)
    rows = [body[y * row:(y + 1) * row] for y in range(h)]
    wide = [r * reps + r[:rest * ch * 4] for r in rows]
    with open(f'{dst}/scan_{o}.pfm', 'wb') as f:
        f.write(kind + b'\n' + f'{n} {n}'.encode() + b'\n' + scale + b'\n')
        for y in range(n):
            f.write(wide[y % h])

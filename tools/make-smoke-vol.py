#!/usr/bin/env python3
"""Writes a procedural smoke density as a Mitsuba .vol grid (version 3, float32, one channel),
for the heterogeneous-medium scenes of the peer benchmark: a few soft blobs rising in a column,
modulated by a sum of sines so that the density varies at several scales, zero at the box's
faces. Deterministic; standard library only.

Usage: tools/make-smoke-vol.py OUT.vol [RES] (default 48), the box [-0.6, 0.6] x [0.1, 1.5] x
[-0.6, 0.6] (the room of scenes/peer/room.xml)."""
import math
import struct
import sys

out = sys.argv[1]
res = int(sys.argv[2]) if len(sys.argv) > 2 else 48
lo, hi = (-0.6, 0.1, -0.6), (0.6, 1.5, 0.6)
blobs = [((0.0, 0.35, 0.0), 0.28), ((0.12, 0.75, -0.05), 0.24), ((-0.1, 1.1, 0.08), 0.2)]
values = []
for k in range(res):
    for j in range(res):
        for i in range(res):
            u = [(i + 0.5) / res, (j + 0.5) / res, (k + 0.5) / res]
            p = [lo[a] + u[a] * (hi[a] - lo[a]) for a in range(3)]
            d = 0.0
            for c, r in blobs:
                q = sum((p[a] - c[a]) ** 2 for a in range(3))
                d += math.exp(-q / (r * r))
            wisp = 0.5 + 0.25 * math.sin(9 * p[0] + 5 * p[1]) * math.sin(7 * p[2] - 4 * p[1]) \
                + 0.25 * math.sin(23 * p[0] + 17 * p[2] + 11 * p[1])
            edge = min(min(u[a], 1 - u[a]) for a in range(3)) * 10
            values.append(max(0.0, d * wisp * min(1.0, edge)))
with open(out, "wb") as f:
    f.write(b"VOL" + bytes([3]))
    f.write(struct.pack("<iiiii", 1, res, res, res, 1))
    f.write(struct.pack("<6f", *lo, *hi))
    f.write(struct.pack("<%df" % len(values), *values))

#!/usr/bin/env python3
"""Write mug.obj: a mug made by this project (no third-party mesh), metres, z up, bottom at z = 0.

The body is a closed solid of revolution (outer wall, rim, inner wall, inner floor); the handle is a
capped half torus whose ends sink into the wall. Run: python3 make_mug.py > mug.obj
"""
import math

SEGMENTS = 48          # around the body
R_OUT, R_IN = 0.040, 0.036
HEIGHT, FLOOR = 0.100, 0.008
HANDLE_CX, HANDLE_CZ = 0.045, 0.055   # centre of the handle's arc
HANDLE_A, HANDLE_B = 0.030, 0.007     # arc radius, tube radius
HANDLE_ARC, HANDLE_TUBE = 24, 12
HANDLE_SPAN = math.radians(100)

vertices, faces = [], []


def vertex(x, y, z):
    vertices.append((x, y, z))
    return len(vertices)


# body: profile (r, z) from the outer bottom centre round to the inner floor centre
profile = [(R_OUT, 0.0), (R_OUT, HEIGHT), (R_IN, HEIGHT), (R_IN, FLOOR)]
bottom = vertex(0, 0, 0)
rings = []
for r, z in profile:
    rings.append([vertex(r * math.cos(2 * math.pi * k / SEGMENTS), r * math.sin(2 * math.pi * k / SEGMENTS), z)
                  for k in range(SEGMENTS)])
top = vertex(0, 0, FLOOR)
for k in range(SEGMENTS):
    n = (k + 1) % SEGMENTS
    faces.append((bottom, rings[0][n], rings[0][k]))
    for a, b in zip(rings, rings[1:]):
        faces.append((a[k], a[n], b[n]))
        faces.append((a[k], b[n], b[k]))
    faces.append((top, rings[-1][k], rings[-1][n]))

# handle: a tube along an arc in the x-z plane, on the +x side
tube = []
for i in range(HANDLE_ARC + 1):
    t = -HANDLE_SPAN + 2 * HANDLE_SPAN * i / HANDLE_ARC
    cx, cz = HANDLE_CX + HANDLE_A * math.cos(t), HANDLE_CZ + HANDLE_A * math.sin(t)
    nx, nz = math.cos(t), math.sin(t)   # in-plane normal of the arc
    ring = []
    for j in range(HANDLE_TUBE):
        p = 2 * math.pi * j / HANDLE_TUBE
        ring.append(vertex(cx + HANDLE_B * math.cos(p) * nx, HANDLE_B * math.sin(p), cz + HANDLE_B * math.cos(p) * nz))
    tube.append(ring)
for a, b in zip(tube, tube[1:]):
    for j in range(HANDLE_TUBE):
        n = (j + 1) % HANDLE_TUBE
        faces.append((a[j], b[j], b[n]))
        faces.append((a[j], b[n], a[n]))
for ring in (tube[0], tube[-1]):
    for j in range(1, HANDLE_TUBE - 1):
        faces.append((ring[0], ring[j], ring[j + 1]))

print("# mug: made by make_mug.py (Tangent), metres, z up, bottom at z = 0")
for x, y, z in vertices:
    print(f"v {x:.6f} {y:.6f} {z:.6f}")
for a, b, c in faces:
    print(f"f {a} {b} {c}")

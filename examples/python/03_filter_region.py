"""Band enhancement inside a ball, the mesh unchanged outside, blended smoothly (Fig. 10).
Usage: ... 03_filter_region.py MESH OUT.off"""
import sys

import numpy as np

import meshemd

V, F = meshemd.read_mesh(sys.argv[1])
d = meshemd.decompose(V, F)
centre = V[np.argmax(V[:, 2])]                       # around the highest vertex
r = 0.25 * np.ptp(V, axis=0).max()
dist = np.linalg.norm(V - centre, axis=1)
weights = np.clip((1.5 * r - dist) / (0.5 * r), 0.0, 1.0)
W = d.filter_region(meshemd.preset_gains("band-enhancement"), weights)
meshemd.write_mesh(sys.argv[2], W, F)
print(f"{np.count_nonzero(weights)} vertices filtered; factorisations: {d.factorizations}")

"""Edit the signal (amplify its concave part) and rebuild the surface from it.
Usage: ... 02_edit_and_reconstruct.py MESH OUT.ply"""
import sys

import numpy as np

import meshemd

V, F = meshemd.read_mesh(sys.argv[1])
s = meshemd.signal(V, F)
edited = np.where(s > 0, 2.0 * s, s)  # s > 0: concave regions (s ~ -4A/r on convex ones)
W = meshemd.reconstruct(V, F, edited, laplacian_target="delta")
meshemd.write_mesh(sys.argv[2], W, F, fields={"signal": s, "edited": edited})
print(f"moved by {np.linalg.norm(W - V, axis=1).max():.4g} at most; wrote {sys.argv[2]}")

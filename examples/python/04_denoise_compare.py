"""Add noise to a clean mesh, denoise it, and measure the result against the clean mesh.
Usage: ... 04_denoise_compare.py MESH [K]"""
import sys

import meshemd

V, F = meshemd.read_mesh(sys.argv[1])
k = float(sys.argv[2]) if len(sys.argv) > 2 else 0.1
N = meshemd.add_noise(V, F, k, seed=1)
for name, W in (("noisy", N), ("fpmd (cad)", meshemd.denoise(N, F)), ("bilateral", meshemd.denoise(N, F, method="bilateral"))):
    q = meshemd.compare(W, F, V, F)
    print(f"{name:12s} Ea {q['Ea']:6.2f} deg   Ev {1e3 * q['Ev']:.3f} x1e-3")

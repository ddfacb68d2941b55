"""Decompose a mesh's signal by EMD and print each IMF's energy and extrema count.
Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/01_decompose_energy.py MESH"""
import sys

import numpy as np

import meshemd

V, F = meshemd.read_mesh(sys.argv[1])
d = meshemd.decompose(V, F, method="emd", levels=3)
print(f"{V.shape[0]} vertices, signal energy {np.sum(d.signal ** 2):.4g}")
for k, (imf, stats) in enumerate(zip(d.imfs, d.stats["levels"]), start=1):
    print(f"IMF {k}: energy {np.sum(imf ** 2):.4g}, {stats['maxima']} maxima, {stats['sifting_iterations']} sifting steps")
print(f"residue: energy {np.sum(d.residue ** 2):.4g} ({d.stats['stop_reason']})")

"""The Python bindings' own cost against the work they call, on a 104,002-vertex mesh
(armadillo Loop x1, made with the CLI). Prints the medians of 7 of: converting V and F in
(with the checks every call makes) and out again (meshemd._roundtrip), signal(), and one
Decomposition.filter() after the first. Usage (from the repository):
  PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py build/app/meshemd data/cgal/meshes"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import meshemd

cli, data = sys.argv[1], sys.argv[2]
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "armadillo_104k.off")
    subprocess.run([cli, "subdivide", os.path.join(data, "armadillo.off"), "--times", "1", "-o", path, "-q"], check=True)
    V, F = meshemd.read_mesh(path)


def median_ms(f, n=7):
    t = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        t.append(1e3 * (time.perf_counter() - t0))
    return statistics.median(t)


owning = meshemd.ExecutionPolicy.owning_process()
d = meshemd.decompose(V, F, execution=owning)
d.filter([1, 2, 1])  # the factorisation, once
gains = iter(np.linspace(1.0, 3.0, 100))
rows = [
    ("arrays in and out (_roundtrip)", median_ms(lambda: meshemd._roundtrip(V, F))),
    ("signal()", median_ms(lambda: meshemd.signal(V, F))),
    ("Decomposition.filter(), a further filter", median_ms(lambda: d.filter([1, next(gains), 1]))),
]
print(f"{V.shape[0]} vertices, {F.shape[0]} faces")
for name, ms in rows:
    print(f"| {name} | {ms:.2f} ms |")

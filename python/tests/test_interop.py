"""Our PLY files read by another program's reader (meshio, from Debian's python3-meshio): the
field arrives as MeshLab's float vertex 'quality' and as its own double property, the colours
as vertex red/green/blue that follow the field's sign, and --colors none leaves colours out."""
import os
import subprocess
import tempfile

import numpy as np
import pytest

meshio = pytest.importorskip("meshio", reason="python3-meshio is not installed (scripts/setup.sh installs it)")

DATA = os.environ.get("MESHEMD_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data", "cgal", "meshes"))
CLI = os.environ.get("MESHEMD_CLI", "")


def run(*args):
    subprocess.run([CLI, *args, "-q"], check=True)


@pytest.mark.skipif(not CLI, reason="MESHEMD_CLI not set")
@pytest.mark.parametrize("ascii", [False, True])
def test_signal_ply_has_quality_and_colours_for_another_reader(ascii):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "s.ply")
        run("signal", os.path.join(DATA, "fandisk.off"), "-o", out, *(["--ascii"] if ascii else []))
        m = meshio.read(out)
        assert len(m.points) == 6475 and m.cells[0].type == "triangle" and len(m.cells[0].data) == 12946
        s, q = m.point_data["signal"], m.point_data["quality"]
        assert q.dtype == np.float32
        np.testing.assert_allclose(q, s, rtol=1e-6, atol=1e-7 * np.abs(s).max())  # the field, as float
        # Coolwarm, symmetric about 0: red where the signal is clearly positive, blue where negative.
        r = m.point_data["red"].astype(np.int64) % 256
        b = m.point_data["blue"].astype(np.int64) % 256
        big = 0.5 * np.percentile(np.abs(s), 98)
        assert (s > big).sum() > 50 and (s < -big).sum() > 50
        assert np.all(r[s > big] > b[s > big]) and np.all(b[s < -big] > r[s < -big])


@pytest.mark.skipif(not CLI, reason="MESHEMD_CLI not set")
def test_colors_none_writes_the_field_without_colours():
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "d.ply")
        run("decompose", os.path.join(DATA, "fandisk.off"), "-o", out, "--colors", "none")
        m = meshio.read(out)
        assert {"signal", "imf1", "imf2", "imf3", "residue", "quality"} <= set(m.point_data)
        assert not {"red", "green", "blue"} & set(m.point_data)
        np.testing.assert_allclose(m.point_data["quality"], m.point_data["signal"], rtol=1e-6,
                                   atol=1e-7 * np.abs(m.point_data["signal"]).max())

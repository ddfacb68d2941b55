"""The Python module against mathematical facts and the command-line tool (run by ctest)."""
import os
import subprocess

import numpy as np
import pytest

import meshemd

DATA = os.environ.get("MESHEMD_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data", "cgal", "meshes"))
CLI = os.environ.get("MESHEMD_CLI", "")


def fandisk():
    return meshemd.read_mesh(os.path.join(DATA, "fandisk.off"))


def rotation(seed):
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def test_imfs_and_residue_sum_to_the_signal():
    V, F = fandisk()
    for method in ("emd", "fpmd"):
        d = meshemd.decompose(V, F, method=method)
        assert d.imfs.shape == (d.levels, V.shape[0])
        total = d.imfs.sum(axis=0) + d.residue
        assert np.max(np.abs(total - d.signal)) <= 1e-10 * np.max(np.abs(d.signal))


def test_a_rigid_motion_leaves_the_signal_and_the_imfs_unchanged():
    V, F = meshemd.read_mesh(os.path.join(DATA, "lion.off"))
    R = rotation(7)
    W = V @ R.T + np.array([0.3, -1.0, 2.0])
    a, b = meshemd.decompose(V, F), meshemd.decompose(W, F)
    scale = np.max(np.abs(a.signal))
    assert np.max(np.abs(a.signal - b.signal)) <= 1e-9 * scale
    assert a.levels == b.levels
    assert np.max(np.abs(a.imfs - b.imfs)) <= 1e-9 * scale


def test_the_signal_of_a_sphere_is_minus_four_area_over_radius():
    V, F = meshemd.generate("icosphere", 4)
    s = meshemd.signal(2.0 * V, F)
    # The sum of -4 A_i / r over a sphere of radius 2 is -4 * (4 pi r^2) / r = -32 pi.
    assert abs(s.sum() / (-32.0 * np.pi) - 1.0) < 0.02


@pytest.mark.skipif(not CLI, reason="MESHEMD_CLI (the command-line tool) not given")
def test_results_equal_the_command_line_tools(tmp_path):
    src = os.path.join(DATA, "fandisk.off")
    out = str(tmp_path / "emd.ply")
    subprocess.run([CLI, "decompose", src, "-o", out, "-q"], check=True)
    V, F, fields = meshemd.read_mesh(out, fields=True)
    V0, F0 = meshemd.read_mesh(src)
    assert np.array_equal(F, F0) and np.max(np.abs(V - V0)) == 0.0
    d = meshemd.decompose(V0, F0, execution=meshemd.ExecutionPolicy.owning_process())
    scale = np.max(np.abs(d.signal))
    assert np.max(np.abs(fields["signal"] - d.signal)) <= 1e-12 * scale
    for k in range(d.levels):
        assert np.max(np.abs(fields[f"imf{k + 1}"] - d.imfs[k])) <= 1e-12 * scale
    assert np.max(np.abs(fields["residue"] - d.residue)) <= 1e-12 * scale
    # The filter: the CLI's band enhancement against Decomposition.filter.
    filtered = str(tmp_path / "f.off")
    subprocess.run([CLI, "filter", src, "-o", filtered, "--gains", "1,2.5,1", "-q"], check=True)
    Vf, _ = meshemd.read_mesh(filtered)
    assert np.max(np.abs(Vf - d.filter([1, 2.5, 1]))) <= 1e-12 * np.ptp(V0)


def test_the_default_policy_agrees_with_the_owning_one():
    V, F = fandisk()
    a = meshemd.decompose(V, F)
    b = meshemd.decompose(V, F, execution=meshemd.ExecutionPolicy.owning_process())
    assert np.max(np.abs(a.imfs - b.imfs)) <= 1e-9 * np.max(np.abs(a.signal))


def test_filters_reuse_one_factorisation():
    V, F = fandisk()
    d = meshemd.decompose(V, F)
    assert d.factorizations == 0
    results = [d.filter([1.0, 1.0 + 0.25 * k, 1.0]) for k in range(10)]
    assert d.factorizations == 1
    # Gains of one give the mesh back (delta target), and the filters differ from each other.
    assert np.max(np.abs(results[0] - V)) < 1e-9 * np.ptp(V)
    assert np.max(np.abs(results[9] - V)) > 1e-4 * np.ptp(V)
    # A region: weight 1 on a few vertices, the outside gains (1) elsewhere; an empty region is
    # refused, as the command line refuses it.
    w = np.zeros(V.shape[0])
    w[:10] = 1
    region = d.filter_region([1, 2.5, 1], w)
    assert 0 < np.max(np.abs(region - V)) < np.max(np.abs(results[6] - V))
    with pytest.raises(ValueError, match="region_weights"):
        d.filter_region([1, 2.5, 1], np.zeros(V.shape[0]))
    with pytest.raises(ValueError, match="gains: 2 gains for levels 3"):
        d.filter([1, 2.5])
    with pytest.raises(ValueError, match="gains: 5 gains for levels 3"):
        d.filter([1, 2.5, 1, 7, 7])
    # Gains as text, as on the command line; a bad list is refused with its parameter's name.
    assert np.array_equal(d.filter("1,2.5,1"), d.filter([1, 2.5, 1]))
    with pytest.raises(ValueError, match="gains: '1,2,1,x' is not a list of numbers"):
        d.filter("1,2,1,x")
    assert d.factorizations == 1


def test_reconstruct_gives_the_mesh_back_for_its_own_signal():
    V, F = meshemd.read_mesh(os.path.join(DATA, "lion.off"))
    s = meshemd.signal(V, F)
    W = meshemd.reconstruct(V, F, s, laplacian_target="delta")
    assert np.max(np.abs(W - V)) < 1e-9 * np.ptp(V)


def test_transfer_of_a_mesh_onto_itself_adds_its_detail_once_more():
    V, F = fandisk()
    W = meshemd.transfer(V, V, F, levels=3)
    assert W.shape == V.shape and np.all(np.isfinite(W))
    assert np.max(np.abs(W - V)) > 0


def test_transfer_onto_another_connectivity_needs_an_aligned_target():
    V, F = meshemd.generate("icosphere", 4)
    N = meshemd.add_noise(V, F, 0.1, seed=1)
    U, G = meshemd.generate("uv-sphere")
    W = meshemd.transfer(N, U, F, F_target=G)
    assert W.shape == U.shape and np.all(np.isfinite(W))
    r = np.linalg.norm(W, axis=1)
    assert np.std(r) > 2 * np.std(np.linalg.norm(U, axis=1))  # the noise arrived
    with pytest.raises(ValueError, match=r"not aligned with the source: misfit 0\.0[5-9].*threshold 0\.02"):
        meshemd.transfer(N, U + 0.2, F, F_target=G)
    assert np.all(np.isfinite(meshemd.transfer(N, U + 0.2, F, F_target=G, max_misfit=0.5)))
    with pytest.raises(ValueError, match="needs F_target"):
        meshemd.transfer(N, U, F)
    with pytest.raises(ValueError, match="max_misfit must be a number from 0 to 100"):
        meshemd.transfer(N, U, F, F_target=G, max_misfit=-1)


def test_denoise_lowers_the_error_of_a_noisy_cad_mesh():
    V, F = fandisk()
    N = meshemd.add_noise(V, F, 0.1, seed=1)
    noisy = meshemd.compare(N, F, V, F)
    ours = meshemd.compare(meshemd.denoise(N, F), F, V, F)
    assert ours["Ea"] < 0.5 * noisy["Ea"] and ours["Ev"] < noisy["Ev"]
    same = meshemd.compare(V, F, V, F)
    assert same["Ea"] < 1e-5 and same["Ev"] == 0.0  # (acos of a unit dot product rounds)


def test_noise_level_finds_the_noise_added_and_the_bound_keeps_a_clean_mesh():
    V, F = meshemd.generate("octahedron", 5)
    assert meshemd.noise_level(V, F)["sigma"] < 1e-9
    N = meshemd.add_noise(V, F, 0.1, seed=2)
    level = meshemd.noise_level(N, F)
    assert abs(level["sigma"] * level["mean_edge"] - 0.1 * meshemd.noise_level(V, F)["mean_edge"]) < 0.015 * level["mean_edge"]
    # A clean mesh through the default denoising stays; without the bound it moves.
    assert np.array_equal(meshemd.denoise(V, F), V)
    assert np.max(np.abs(meshemd.denoise(V, F, noise="none") - V)) > 0
    # A given sigma of 0 allows no move at all.
    assert np.array_equal(meshemd.denoise(N, F, noise=0.0), N)
    with pytest.raises(ValueError, match="noise must be"):
        meshemd.denoise(N, F, noise="some")
    with pytest.raises(ValueError, match="noise_factor must be"):
        meshemd.denoise(N, F, noise_factor=0)
    with pytest.raises(ValueError, match="noise_vertex_factor must be"):
        meshemd.denoise(N, F, noise_vertex_factor=float("nan"))
def test_denoise_l0_lowers_the_error_and_checks_its_lambda():
    V, F = fandisk()
    N = meshemd.add_noise(V, F, 0.1, seed=1)
    noisy = meshemd.compare(N, F, V, F)
    l0 = meshemd.compare(meshemd.denoise(N, F, method="l0", l0_lambda=0.05), F, V, F)
    assert l0["Ea"] < 0.25 * noisy["Ea"] and l0["Ev"] < noisy["Ev"]
    with pytest.raises(ValueError, match="l0_lambda must be"):
        meshemd.denoise(N, F, method="l0", l0_lambda=0)


def test_features_of_a_cube_are_its_edges():
    V, F = meshemd.generate("cube", 3)
    idx = meshemd.features(V, F, method="dihedral")
    on_edge = np.sum(np.isclose(np.abs(V), np.max(np.abs(V))), axis=1) >= 2
    assert set(idx.tolist()) == set(np.nonzero(on_edge)[0].tolist())


def test_other_dtypes_and_layouts_give_the_same_result():
    V, F = fandisk()
    s = meshemd.signal(V, F)
    assert np.array_equal(meshemd.signal(np.asfortranarray(V), F.astype(np.int32)), s)
    wide = np.zeros((V.shape[0], 6))
    wide[:, ::2] = V
    assert np.array_equal(meshemd.signal(wide[:, ::2], F), s)  # a strided view
    s32 = meshemd.signal(V.astype(np.float32), F.astype(np.uint32))
    assert np.max(np.abs(s32 - s)) < 1e-4 * np.max(np.abs(s))


def test_bad_arrays_raise_the_documented_exceptions(tmp_path):
    V, F = meshemd.generate("octahedron", 1)
    with pytest.raises(ValueError, match="shape"):
        meshemd.signal(V[:, :2], F)
    bad = V.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        meshemd.signal(bad, F)
    out_of_range = F.copy()
    out_of_range[0, 0] = V.shape[0]
    with pytest.raises(ValueError, match="out of range"):
        meshemd.signal(V, out_of_range)
    with pytest.raises(ValueError, match="integer"):
        meshemd.signal(V, F.astype(float))
    with pytest.raises(ValueError, match="empty"):
        meshemd.signal(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))
    with pytest.raises(ValueError):
        meshemd.decompose(V, F, method="nope")
    with pytest.raises(ValueError):
        meshemd.decompose(V, F, levels=0)
    with pytest.raises(ValueError, match="weights"):
        meshemd.decompose(V, F).filter_region([1, 1, 1], np.full(V.shape[0], 2.0))
    with pytest.raises(OSError, match="nothing.off"):
        meshemd.read_mesh(str(tmp_path / "nothing.off"))


def test_write_and_read_back_fields(tmp_path):
    V, F = meshemd.generate("icosphere", 2)
    s = meshemd.signal(V, F)
    path = str(tmp_path / "s.ply")
    meshemd.write_mesh(path, V, F, fields={"signal": s})
    V2, F2, fields = meshemd.read_mesh(path, fields=True)
    assert np.array_equal(V2, V) and np.array_equal(F2, F) and np.array_equal(fields["signal"], s)
    # Fields in a format that cannot carry them are refused, as the CLI refuses them; nothing written.
    with pytest.raises(ValueError, match="only PLY files carry vertex fields"):
        meshemd.write_mesh(str(tmp_path / "s.off"), V, F, fields={"signal": s})
    assert not (tmp_path / "s.off").exists()


def test_progress_is_reported_and_its_errors_propagate():
    V, F = fandisk()
    calls = []
    meshemd.decompose(V, F, progress=lambda *a: calls.append(a))
    assert calls and all(c[0] == "sift" for c in calls)
    assert [c[1] for c in calls] == sorted(c[1] for c in calls)  # IMF 1 first
    levels = []
    meshemd.decompose(V, F, method="fpmd", progress=lambda *a: levels.append(a))
    assert [c[1] for c in levels] == [1, 2, 3]

    def stop(*_):
        raise KeyboardInterrupt("stop")

    with pytest.raises(KeyboardInterrupt):
        meshemd.decompose(V, F, progress=stop)


def test_denoise_options_override_the_preset_and_are_checked():
    V, F = meshemd.generate("octahedron", 3)
    N = meshemd.add_noise(V, F, 0.1, seed=2)
    plain = meshemd.denoise(N, F, vertex_update=0)
    default = meshemd.denoise(N, F)
    assert not np.array_equal(plain, default)  # the option reached the pipeline
    assert meshemd.compare(default, F, V, F)["Ea"] < meshemd.compare(N, F, V, F)["Ea"]
    # Without the tangential relaxation the vertex update's result: only the in-surface
    # positions differ (each vertex within 2 noise sigmas of it).
    unrelaxed = meshemd.denoise(N, F, tangential=0)
    assert not np.array_equal(unrelaxed, default)
    edge = meshemd.noise_level(N, F)
    assert np.max(np.linalg.norm(default - unrelaxed, axis=1)) <= 2 * edge["sigma"] * edge["mean_edge"] * (1 + 1e-9)
    with pytest.raises(ValueError, match="tangential must be"):
        meshemd.denoise(N, F, tangential=-1)
    with pytest.raises(ValueError):
        meshemd.denoise(N, F, tau=0.0)
    with pytest.raises(ValueError):
        meshemd.denoise(N, F, method="bilateral", sigma_s=-1.0)
    with pytest.raises(ValueError):
        meshemd.denoise(N, F, method="nope")


def test_feature_filter_and_denoise_methods_equal_the_command_line_tools(tmp_path):
    src = os.path.join(DATA, "fandisk.off")
    V0, F0 = meshemd.read_mesh(src)
    out = str(tmp_path / "fpmd.off")
    subprocess.run([CLI, "filter", src, "-o", out, "--method", "fpmd", "--gains", "1,2.5,1", "-q"], check=True)
    Vf, _ = meshemd.read_mesh(out)
    d = meshemd.decompose(V0, F0, method="fpmd")
    ours = d.filter([1, 2.5, 1])
    assert np.max(np.abs(Vf - ours)) <= 1e-9 * np.ptp(V0)
    assert np.max(np.abs(ours - V0)) > 1e-4 * np.ptp(V0)  # it did filter
    # Unit gains give the mesh back; the same decomposition serves both filters.
    assert np.max(np.abs(d.filter([1, 1, 1]) - V0)) <= 1e-9 * np.ptp(V0)
    assert d.factorizations == 1
    N = meshemd.add_noise(V0, F0, 0.1, seed=3)
    noisy = str(tmp_path / "noisy.off")
    meshemd.write_mesh(noisy, N, F0)
    for method in ("paper", "hybrid", "guided", "bilateral-normal"):
        res = str(tmp_path / f"{method}.off")
        subprocess.run([CLI, "denoise", noisy, "-o", res, "--method", method, "-q"], check=True)
        Vd, _ = meshemd.read_mesh(res)
        assert np.max(np.abs(Vd - meshemd.denoise(N, F0, method=method))) <= 1e-9 * np.ptp(V0), method


def test_paths_and_fields_are_as_strict_as_the_cli(tmp_path):
    V, F = meshemd.generate("icosphere", 1)
    s = meshemd.signal(V, F)
    # A NUL byte would truncate the name: the file written would be one the caller never named.
    with pytest.raises(ValueError, match="NUL byte"):
        meshemd.write_mesh(str(tmp_path / "a.ply") + "\0.off", V, F)
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(ValueError, match="NUL byte"):
        meshemd.read_mesh(str(tmp_path / "a.ply") + "\0")
    # A field may not take a name the PLY vertex has already (coordinates, colours), in any case.
    for name in ("x", "Z", "red", "alpha"):
        with pytest.raises(ValueError, match="is taken"):
            meshemd.write_mesh(str(tmp_path / "f.ply"), V, F, fields={name: s})
    with pytest.raises(ValueError, match="is taken"):
        meshemd.write_mesh(str(tmp_path / "f.ply"), V, F, fields={"k": s, "K": s})
    assert not (tmp_path / "f.ply").exists()
    # A file with a property given twice is refused, not read with the last one's values.
    path = tmp_path / "dup.ply"
    path.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                    "property double z\nproperty double x\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n0 0 0 5\n1 0 0 5\n0 1 0 5\n3 0 1 2\n")
    with pytest.raises(OSError, match="two properties named 'x'"):
        meshemd.read_mesh(str(path))
    # Sizes are bounded before anything is allocated.
    with pytest.raises(ValueError, match="levels must be from 1 to 20"):
        meshemd.preset_gains("low-pass", 10 ** 9)


def test_policies_and_gains_are_checked_as_values():
    V, F = meshemd.generate("icosphere", 2)
    p = meshemd.ExecutionPolicy()
    p.threads = -1
    with pytest.raises(ValueError, match="execution.threads must be from 0"):
        meshemd.decompose(V, F, execution=p)
    d = meshemd.decompose(V, F)
    for bad in ([1 + 2j, 1, 1], ["a", 1, 1], np.array([1, 1, 1], dtype=complex)):
        with pytest.raises(TypeError, match="gains must be a list of real numbers"):
            d.filter(bad)

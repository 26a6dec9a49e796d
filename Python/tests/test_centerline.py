"""tubevote.centerline / centerline_mesh / centerline_points / centerline_file on analytic
phantoms, the CLI's graph and files, thread-count invariance, geometry, errors."""
import filecmp
import json
import os

import numpy as np
import pytest

import tubevote
from conftest import (cylinder_mask, cylinder_mesh, run_cli, segment_distance, write_nrrd,
                      y_branch_mask)


def test_cylinder_mask_axis_radius_and_topology():
    mask = cylinder_mask(radius=6.0)
    c = tubevote.centerline(mask)
    assert c.vertices.shape[1] == 3 and c.vertices.dtype == np.float64
    assert len(c.radii) == len(c.vertices)
    d = segment_distance(c.vertices, (20, 20, 5), (20, 20, 54))
    assert d.max() < 1.0
    assert abs(np.median(c.radii) - 6.0) < 0.15 * 6.0
    assert len(c.endpoints) == 2 and len(c.junctions) == 0
    assert c.summary["branches"] == 1 and len(c.branches) == 1
    assert c.edges.shape[1] == 2 and c.edges.max() < len(c.vertices)
    assert c.branch_table["start_type"][0] == "endpoint"
    assert c.component_table["vertices"][0] == len(c.vertices)
    assert c.summary["input_kind"] == "volume" and "accumulation" in c.summary["step_times"]


@pytest.mark.parametrize("dtype", [np.bool_, np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32,
                                   np.int64, np.uint64])
def test_integer_dtypes_give_the_same_graph(dtype):
    reference = tubevote.centerline(cylinder_mask())
    c = tubevote.centerline(cylinder_mask(dtype=dtype))
    np.testing.assert_array_equal(c.vertices, reference.vertices)
    np.testing.assert_array_equal(c.edges, reference.edges)


def test_float_volume_needs_threshold():
    level = 6.0 - np.sqrt(np.sum((np.mgrid[0:60, 0:40, 0:40][[2, 1]] - 20.0) ** 2, axis=0))
    level[:5] = -1
    level[55:] = -1
    with pytest.raises(ValueError, match="threshold"):
        tubevote.centerline(level.astype(np.float32))
    c = tubevote.centerline(level.astype(np.float32), threshold=0.0, inside="above")
    assert segment_distance(c.vertices, (20, 20, 5), (20, 20, 54)).max() < 1.0


def test_y_branch_one_junction_three_endpoints():
    mask, segments = y_branch_mask()
    c = tubevote.centerline(mask)
    assert len(c.junctions) == 1
    assert len(c.endpoints) == 3
    d = np.min([segment_distance(c.vertices, a, b) for a, b in segments], axis=0)
    assert np.median(d) < 1.0
    assert len(c.branches) == 3


def test_thread_count_invariance():
    mask, _ = y_branch_mask()
    one = tubevote.centerline(mask, threads=1)
    two = tubevote.centerline(mask, threads=2)
    np.testing.assert_array_equal(one.vertices, two.vertices)
    np.testing.assert_array_equal(one.radii, two.radii)
    np.testing.assert_array_equal(one.edges, two.edges)
    np.testing.assert_array_equal(one.accumulation, two.accumulation)
    np.testing.assert_array_equal(one.confidence, two.confidence)


def test_zyx_indexing_spacing_origin_direction():
    # The cylinder along the array's last index (x), anisotropic spacing, a rotated direction.
    z, y, x = np.mgrid[0:30, 0:36, 0:70]
    # x, y, z spacing: the tube's radius is 3 mm, 6 voxels in y and 12 in z.
    mask = (((y - 18) ** 2 + ((z - 15) / 2.0) ** 2 <= 36) & (x >= 5) & (x < 65)).astype(np.uint8)
    spacing = (0.5, 0.5, 0.25)
    angle = np.radians(30)
    direction = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
    origin = (10.0, -5.0, 3.0)
    c = tubevote.centerline(mask, spacing=spacing, origin=origin, direction=direction)

    def physical(index):
        return np.asarray(origin) + direction @ (np.asarray(spacing) * np.asarray(index, float))

    a, b = physical((5, 18, 15)), physical((64, 18, 15))
    d = segment_distance(c.vertices, a, b)
    assert d.max() < 0.5  # one voxel (0.5 mm)
    axis = (b - a) / np.linalg.norm(b - a)
    assert np.ptp(c.vertices @ axis) > 20.0  # along the physical x axis rotated by 30 degrees
    assert abs(np.median(c.radii) - 3.0) < 0.15 * 3.0
    assert c.map_direction.shape == (3, 3)
    np.testing.assert_allclose(c.map_direction, direction, atol=1e-12)
    assert c.accumulation.ndim == 3


def test_anisotropic_volume_votes_at_its_finest_spacing():
    # The same x-axis tube on a 0.5 x 0.5 x 1 mm grid: resampled to 0.5 mm before the vote (the
    # maps lie there, over the same extent), or voted as it is with native_grid=True.
    z, y, x = np.mgrid[0:16, 0:30, 0:60]
    mask = (((y - 15) ** 2 * 0.25 + (z - 8) ** 2 <= 4.0) & (x >= 5) & (x < 55)).astype(np.uint8)
    spacing = (0.5, 0.5, 1.0)
    c = tubevote.centerline(mask, spacing=spacing)
    native = tubevote.centerline(mask, spacing=spacing, native_grid=True)
    assert c.summary["grid_step"] == 0.5 and native.summary["grid_step"] == 1.0
    np.testing.assert_allclose(c.map_spacing, (0.5, 0.5, 0.5))
    np.testing.assert_allclose(native.map_spacing, spacing)
    assert any("resampled" in note for note in c.summary["notes"])
    # The axis: x from 2.5 to 27 mm at y = 7.5, z = 8 mm; radius 2 mm.
    for run in (c, native):
        d = segment_distance(run.vertices, (2.5, 7.5, 8.0), (27.0, 7.5, 8.0))
        assert d.max() < 0.5
    assert abs(np.median(c.radii) - 2.0) < 0.2 * 2.0


def test_non_contiguous_array_is_accepted():
    mask = cylinder_mask()
    reference = tubevote.centerline(mask)
    fortran = np.asfortranarray(mask)
    c = tubevote.centerline(fortran)
    np.testing.assert_array_equal(c.vertices, reference.vertices)
    strided = np.zeros((60, 40, 80), np.uint8)
    strided[:, :, ::2] = mask
    c2 = tubevote.centerline(strided[:, :, ::2])
    np.testing.assert_array_equal(c2.vertices, reference.vertices)


def test_cylinder_mesh_from_arrays():
    vertices, faces = cylinder_mesh(radius=3.0, length=30.0)
    c = tubevote.centerline_mesh(vertices, faces, rmax=5.0)
    assert segment_distance(c.vertices, (0, 0, 0), (0, 0, 30)).max() < 0.5
    assert abs(np.median(c.radii) - 3.0) < 0.15 * 3.0
    assert len(c.endpoints) == 2 and len(c.junctions) == 0
    assert len(c.thickness) == len(faces)


def test_cylinder_cloud_with_and_without_normals():
    theta = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    zs = np.arange(0, 30, 0.3)
    t, z = np.meshgrid(theta, zs)
    points = np.stack([3 * np.cos(t).ravel(), 3 * np.sin(t).ravel(), z.ravel()], axis=1)
    normals = np.stack([np.cos(t).ravel(), np.sin(t).ravel(), 0 * z.ravel()], axis=1)
    for n in (normals, None):
        c = tubevote.centerline_points(points, n, rmax=5.0)
        inner = c.vertices[(c.vertices[:, 2] > 3) & (c.vertices[:, 2] < 27)]
        assert len(inner) > 3
        assert segment_distance(inner, (0, 0, 0), (0, 0, 30)).max() < 0.5
        assert abs(np.median(c.radii) - 3.0) < 0.15 * 3.0
        assert len(c.junctions) == 0
        assert len(c.thickness) == len(points)


def _cli_graph(folder):
    with open(os.path.join(folder, "centerline.json")) as f:
        data = json.load(f)
    vertices = np.array([v["position"] for v in data["vertices"]])
    edges = np.array([[e["source"], e["target"]] if isinstance(e, dict) else e for e in data["edges"]])
    return vertices, edges


FILES = ["centerline.vtp", "centerline.json", "centerline.mrk.json", "centerline.swc", "branches.csv",
         "components.csv", "thickness.vtp", "accumulation.nrrd", "confidence.nrrd", "radius.nrrd"]


def _compare_with_cli(tubevote_exe, tmp_path, path, cli_args, params):
    cli_out = tmp_path / "cli"
    # One run id for both: every file carries it (centerline.json's "run").
    r = run_cli(tubevote_exe, path, "-o", cli_out, "--run-id", "same-run", *cli_args)
    assert r.returncode == 0, r.stderr
    c = tubevote.centerline_file(path, **params)
    py_out = tmp_path / "py"
    c.write(py_out, run_id="same-run")
    # The same graph (vertices, edges) as the command line, and the same files, byte for byte.
    with open(cli_out / "centerline.json") as f:
        cli_json = json.load(f)
    np.testing.assert_array_equal(c.vertices, np.array([v["position"] for v in cli_json["vertices"]]))
    assert len(cli_json["edges"]) == len(c.edges)
    for name in FILES:
        if name == "centerline.json":
            # The same but for the command line's step timings (each run its own).
            with open(py_out / name) as f:
                py_json = json.load(f)
            cli_json.pop("timings", None)
            assert cli_json == py_json, name
            continue
        assert filecmp.cmp(cli_out / name, py_out / name, shallow=False), name
    return c


def test_same_graph_and_files_as_cli_on_the_sample_mesh(tubevote_exe, source_dir, tmp_path):
    path = os.path.join(source_dir, "Examples", "Data", "partial-scan-tree.off")
    _compare_with_cli(tubevote_exe, tmp_path, path, ["--rmax", 5], {"rmax": 5})


def test_same_graph_and_files_as_cli_on_a_volume(tubevote_exe, tmp_path):
    mask, _ = y_branch_mask()
    path = tmp_path / "y.nrrd"
    write_nrrd(path, mask, spacing=(0.5, 0.5, 0.7), origin=(1.0, 2.0, 3.0))
    c = _compare_with_cli(tubevote_exe, tmp_path, path, [], {})
    # The array call sees the same volume: the same graph.
    a = tubevote.centerline(mask, spacing=(0.5, 0.5, 0.7), origin=(1.0, 2.0, 3.0))
    np.testing.assert_array_equal(a.vertices, c.vertices)
    np.testing.assert_array_equal(a.edges, c.edges)


def test_same_graph_as_cli_on_a_cloud(tubevote_exe, tmp_path):
    theta = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    t, z = np.meshgrid(theta, np.arange(0, 20, 0.4))
    points = np.stack([3 * np.cos(t).ravel(), 3 * np.sin(t).ravel(), z.ravel()], axis=1)
    normals = points * [1, 1, 0] / 3.0
    path = tmp_path / "cloud.xyz"
    np.savetxt(path, np.hstack([points, normals]), fmt="%.17g")
    c = _compare_with_cli(tubevote_exe, tmp_path, path, ["--rmax", 5], {"rmax": 5})
    a = tubevote.centerline_points(points, normals, rmax=5)
    np.testing.assert_array_equal(a.edges, c.edges)
    np.testing.assert_allclose(a.vertices, c.vertices, atol=1e-6)


def test_tables_and_optional_packages():
    c = tubevote.centerline(cylinder_mask())
    assert set(c.branch_table) >= {"id", "length_mm", "mean_radius_mm", "angle_deg", "closed"}
    assert abs(c.branch_table["length_mm"][0] - c.summary["total_length"]) < 1e-9
    try:
        import pandas  # noqa: F401
        assert len(c.branch_dataframe()) == 1
        assert len(c.component_dataframe()) == 1
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            c.branch_dataframe()
    try:
        import networkx  # noqa: F401
        g = c.to_networkx()
        assert g.number_of_nodes() == len(c.vertices) and g.number_of_edges() == len(c.edges)
    except ImportError:
        with pytest.raises(ImportError, match="networkx"):
            c.to_networkx()


def test_maps_false_keeps_no_maps():
    c = tubevote.centerline(cylinder_mask(), maps=False)
    assert c.accumulation is None and c.confidence is None and c.radius is None
    assert len(c.vertices) > 0


def test_label_selects_one_label_of_a_label_map():
    labels = cylinder_mask(shape=(60, 40, 80), axis_xy=(20.0, 20.0))
    labels += 2 * cylinder_mask(shape=(60, 40, 80), axis_xy=(60.0, 20.0))
    c = tubevote.centerline(labels, label=2)
    assert segment_distance(c.vertices, (60, 20, 5), (60, 20, 54)).max() < 1.0
    both = tubevote.centerline(labels)
    assert both.summary["components"] == 2

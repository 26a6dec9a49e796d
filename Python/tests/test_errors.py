"""Bad input raises ValueError / TypeError / MemoryError with the CLI's one-line message."""
import numpy as np
import pytest

import tubevote
from conftest import cylinder_mask, cylinder_mesh, run_cli, write_nrrd


def test_empty_mask():
    with pytest.raises(ValueError) as e:
        tubevote.centerline(np.zeros((20, 20, 20), np.uint8))
    assert "\n" not in str(e.value) and "array" in str(e.value)


def test_empty_mask_file_has_the_cli_message(tubevote_exe, tmp_path):
    path = tmp_path / "empty.nrrd"
    write_nrrd(path, np.zeros((10, 10, 10), np.uint8))
    r = run_cli(tubevote_exe, path, "-o", tmp_path / "out")
    assert r.returncode == 2
    cli_message = r.stderr.strip().splitlines()[-1].replace("tubevote: error: ", "", 1)
    with pytest.raises(ValueError) as e:
        tubevote.centerline_file(path)
    assert str(e.value) == cli_message


def test_bad_geometry():
    mask = cylinder_mask()
    with pytest.raises(ValueError, match="spacing"):
        tubevote.centerline(mask, spacing=(1, float("nan"), 1))
    with pytest.raises(ValueError, match="spacing"):
        tubevote.centerline(mask, spacing=(1, 0, 1))
    with pytest.raises(ValueError, match="origin"):
        tubevote.centerline(mask, origin=(1, float("inf"), 1))
    with pytest.raises(ValueError, match="direction"):
        tubevote.centerline(mask, direction=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="3-D"):
        tubevote.centerline(mask[0])


def test_wrong_dtype():
    with pytest.raises(TypeError):
        tubevote.centerline(cylinder_mask().astype(np.complex64))
    with pytest.raises(TypeError):
        tubevote.centerline(np.array([[["a"]]]))
    with pytest.raises(TypeError):
        tubevote.centerline("mask.nrrd")
    vertices, faces = cylinder_mesh()
    with pytest.raises(TypeError):
        tubevote.centerline_mesh(vertices, faces.astype(float), rmax=5)


def test_out_of_range_face_index_has_the_cli_message(tubevote_exe, tmp_path):
    vertices, faces = cylinder_mesh()
    faces[7, 1] = len(vertices) + 3
    with pytest.raises(ValueError) as e:
        tubevote.centerline_mesh(vertices, faces, rmax=5)
    message = str(e.value)
    assert "face 7" in message and str(len(vertices) + 3) in message and "\n" not in message
    # The CLI on the same mesh as an OFF file: the same message, but for the name.
    path = tmp_path / "bad.off"
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(vertices), len(faces)))
        for v in vertices:
            f.write("%r %r %r\n" % tuple(v))
        for t in faces:
            f.write("3 %d %d %d\n" % tuple(t))
    r = run_cli(tubevote_exe, path, "--rmax", 5, "-o", tmp_path / "out")
    assert r.returncode == 2
    cli = r.stderr.strip().splitlines()[-1].replace("tubevote: error: ", "", 1)
    assert cli.replace(str(path), "mesh") == message


def test_bad_parameters():
    mask = cylinder_mask()
    with pytest.raises(TypeError, match="unknown parameter"):
        tubevote.centerline(mask, grid_stp=1.0)
    with pytest.raises(ValueError, match="orientation"):
        tubevote.centerline(mask, orientation="sideways")
    with pytest.raises(ValueError, match="confidence"):
        tubevote.centerline(mask, confidence_threshold=1.5)
    with pytest.raises(ValueError, match="rmax"):
        tubevote.centerline_points(np.zeros((10, 3)))
    with pytest.raises(ValueError, match="no such file"):
        tubevote.centerline_file("/nonexistent/mesh.off", rmax=3)


def test_memory_budget_refusal():
    with pytest.raises(MemoryError, match="memory budget"):
        tubevote.centerline(cylinder_mask(), max_memory="1K")
    with pytest.raises(ValueError, match="max_memory"):
        tubevote.centerline(cylinder_mask(), max_memory="lots")


def test_cloud_errors():
    with pytest.raises(ValueError, match="non-finite"):
        tubevote.centerline_points(np.array([[0, 0, float("nan")]] * 5), rmax=3)
    with pytest.raises(ValueError, match="no points"):
        tubevote.centerline_points(np.zeros((0, 3)), rmax=3)
    with pytest.raises(ValueError, match="normals"):
        tubevote.centerline_points(np.zeros((5, 3)), np.zeros((4, 3)), rmax=3)

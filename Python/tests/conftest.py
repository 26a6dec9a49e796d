"""Shared phantoms and helpers of the tubevote Python tests (analytic truth)."""
import os
import shutil
import subprocess

import numpy as np
import pytest


def cylinder_mask(shape=(60, 40, 40), radius=6.0, z_range=(5, 55), axis_xy=(20.0, 20.0), dtype=np.uint8):
    """A straight cylinder along the array's first index (z), [z, y, x]."""
    z, y, x = np.mgrid[0:shape[0], 0:shape[1], 0:shape[2]]
    mask = ((x - axis_xy[0]) ** 2 + (y - axis_xy[1]) ** 2 <= radius ** 2) & (z >= z_range[0]) & (z < z_range[1])
    return mask.astype(dtype)


def segment_distance(p, a, b):
    """Distance of the points p (N x 3) to the segment ab."""
    p, a, b = np.asarray(p, float), np.asarray(a, float), np.asarray(b, float)
    d = b - a
    t = np.clip((p - a) @ d / (d @ d), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * d), axis=1)


def y_branch_mask(nx=70, ny=70, nz=20, radius=5.0):
    """A Y in the z = nz/2 plane: a trunk along y, two arms at +-37 degrees. Indexed [z, y, x];
    returns the mask and the three axis segments (index x, y, z)."""
    z, y, x = np.mgrid[0:nz, 0:ny, 0:nx]
    p = np.stack([x, y, z], axis=-1).reshape(-1, 3).astype(float)
    zc = nz / 2.0
    segments = [((35.0, 8.0, zc), (35.0, 35.0, zc)), ((35.0, 35.0, zc), (15.0, 62.0, zc)),
                ((35.0, 35.0, zc), (55.0, 62.0, zc))]
    d = np.min([segment_distance(p, a, b) for a, b in segments], axis=0)
    return (d <= radius).reshape(nz, ny, nx).astype(np.uint8), segments


def write_nrrd(path, array, spacing=(1, 1, 1), origin=(0, 0, 0), direction=np.eye(3)):
    """A raw NRRD of a [z, y, x] uint8 array (the CLI reads it with ITK)."""
    array = np.ascontiguousarray(array, dtype=np.uint8)
    d = np.asarray(direction, float)
    # NRRD space directions: one vector per axis (the columns of ITK's direction, scaled).
    vectors = " ".join("(%r,%r,%r)" % tuple(d[:, k] * spacing[k]) for k in range(3))
    header = ("NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\n"
              "sizes: %d %d %d\nspace directions: %s\nkinds: domain domain domain\nendian: little\n"
              "encoding: raw\nspace origin: (%r,%r,%r)\n\n") % (
        array.shape[2], array.shape[1], array.shape[0], vectors, *[float(v) for v in origin])
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(array.tobytes())


def cylinder_mesh(radius=3.0, length=30.0, segments=48, rings=60):
    """A closed cylinder along z, wound outward: vertices, faces."""
    theta = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    zs = np.linspace(0, length, rings)
    vertices = [[radius * np.cos(t), radius * np.sin(t), z] for z in zs for t in theta]
    faces = []
    for r in range(rings - 1):
        for s in range(segments):
            a, b = r * segments + s, r * segments + (s + 1) % segments
            c, d = a + segments, b + segments
            faces += [[a, b, d], [a, d, c]]
    bottom, top = len(vertices), len(vertices) + 1
    vertices += [[0, 0, 0], [0, 0, length]]
    for s in range(segments):
        a, b = s, (s + 1) % segments
        faces.append([bottom, b, a])
        top_a, top_b = (rings - 1) * segments + s, (rings - 1) * segments + (s + 1) % segments
        faces.append([top, top_a, top_b])
    return np.array(vertices, float), np.array(faces, np.int64)


@pytest.fixture(scope="session")
def tubevote_exe():
    exe = os.environ.get("TUBEVOTE_EXECUTABLE") or shutil.which("tubevote")
    if not exe or not os.path.exists(exe):
        pytest.skip("the tubevote executable is not known (TUBEVOTE_EXECUTABLE)")
    return exe


@pytest.fixture(scope="session")
def source_dir():
    return os.environ.get("TUBEVOTE_SOURCE_DIR",
                          os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))


def run_cli(exe, *args):
    return subprocess.run([exe, "centerline", *map(str, args), "-q"], capture_output=True, text=True, timeout=600)

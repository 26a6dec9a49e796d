"""TubeVote: centerlines, radii and branching graphs of tubular shapes.

The Python face of ``tubevote centerline``: one call per kind of input, on
numpy arrays or on a file, and a :class:`Centerline` result with the graph,
the tables and the maps. The keyword parameters are the command line's
options in snake_case, with the same defaults (see ``tubevote centerline
--help`` and Documentation/Python.md)::

    import tubevote
    c = tubevote.centerline(mask, spacing=(0.5, 0.5, 1.0))   # mask indexed [z, y, x]
    c.vertices, c.radii, c.edges, c.branches
    c.write("out")                                             # the CLI's output folder

Errors raise ValueError (bad input or parameters: the CLI's one-line
message), TypeError (an unsupported array dtype or an unknown keyword),
MemoryError (a run over the memory budget, or out of memory) and
KeyboardInterrupt (Ctrl-C stops the run within about 0.1 s).
"""

import os as _os
import re as _re

import numpy as _np

from . import _core

__all__ = ["centerline", "centerline_mesh", "centerline_points", "centerline_file", "Centerline"]

_CHOICES = {
    "orientation": ("auto", "winding", "outward", "inward"),
    "start_rule": ("accumulation", "radius"),
    "inside": ("below", "above"),
}
_PARAMETERS = (
    "rmax", "grid_step", "confidence_threshold", "min_accumulation", "orientation", "normal_smoothing",
    "sample_spacing", "dilation", "geodesic_interval", "start_rule", "cleanup", "refine", "spur_length",
    "bridge_gap", "bridge_angle", "min_length", "reference_axis", "label", "threshold", "inside", "sigma",
    "native_grid", "threads", "max_memory", "maps",
)
_UNITS = {"": 1, "b": 1, "k": 1024, "kb": 1024, "kib": 1024, "m": 1024 ** 2, "mb": 1024 ** 2, "mib": 1024 ** 2,
          "g": 1024 ** 3, "gb": 1024 ** 3, "gib": 1024 ** 3, "t": 1024 ** 4, "tb": 1024 ** 4, "tib": 1024 ** 4}


def _bytes(value):
    """max_memory: a number of bytes or a text such as '8G' or '512M' (the CLI's --max-memory)."""
    if isinstance(value, str):
        match = _re.fullmatch(r"\s*([0-9.eE+-]+)\s*([A-Za-z]*)\s*", value)
        if not match or match.group(2).lower() not in _UNITS:
            raise ValueError("max_memory: cannot read '%s' (use e.g. 8G, 512M or a number of bytes)" % value)
        try:
            number = float(match.group(1)) * _UNITS[match.group(2).lower()]
        except ValueError:
            raise ValueError("max_memory: cannot read '%s' (use e.g. 8G, 512M or a number of bytes)" % value)
    else:
        number = float(value)
    if not (number > 0 and _np.isfinite(number)):
        raise ValueError("max_memory must be positive, got '%s'" % (value,))
    return number


def _parameters(params, maps_default=True):
    """The keyword parameters, checked by name and choice, as _core takes them."""
    unknown = sorted(set(params) - set(_PARAMETERS))
    if unknown:
        raise TypeError("unknown parameter(s) %s; the parameters are %s" % (", ".join(unknown), ", ".join(_PARAMETERS)))
    out = {}
    for name, value in params.items():
        if value is None:
            continue
        if name in _CHOICES:
            if value not in _CHOICES[name]:
                raise ValueError("%s: '%s' is not one of %s" % (name, value, ", ".join(_CHOICES[name])))
        elif name == "max_memory":
            value = _bytes(value)
        elif name == "reference_axis":
            if isinstance(value, str):
                value = [float(v) for v in value.split(",")]
            value = [float(v) for v in value]
        elif name in ("cleanup", "refine", "maps", "native_grid"):
            value = bool(value)
        elif name in ("min_accumulation", "threads"):
            if int(value) < 0:
                raise ValueError("%s must be >= 0, got %s" % (name, value))
            value = int(value)
        else:
            value = float(value)
        out[name] = value
    out.setdefault("maps", maps_default)
    return out


class Centerline:
    """The result of a run.

    - ``vertices``: N x 3 float64, physical positions in mm (LPS, as in the files);
    - ``radii``: N; ``edges``: E x 2 vertex indices; ``branches``: a list of vertex-index arrays
      (maximal chains between junctions and endpoints, the order of branches.csv);
    - ``junctions``, ``endpoints``: vertex indices; ``labels``: per-vertex label;
    - ``branch_table``, ``component_table``: dicts of numpy arrays with the columns of branches.csv and
      components.csv (``branch_dataframe()``, ``component_dataframe()``: the same as pandas DataFrames);
    - ``accumulation``, ``confidence``, ``radius``: the maps as numpy arrays [z, y, x] (read-only
      views, no copy) when the run kept them (``maps=True``, the default), with ``map_spacing``,
      ``map_origin`` and ``map_direction`` (x, y, z order) of their grid (a volume's: its foreground
      box), else None;
    - ``thickness``: per mesh face or per point, mm (NaN where no ray found one);
    - ``summary``: counts, parameters in use, ``step_times`` (seconds) and ``notes``;
    - ``to_networkx()``: the graph as a networkx.Graph; ``write(folder)``: the CLI's output folder.
    """

    def __init__(self, run, input_name, input_path=""):
        self._run = run
        self._input_name = input_name
        self._input_path = input_path
        self.vertices = run.vertices
        self.radii = run.radii
        self.labels = run.vertex_labels
        self.edges = run.edges
        self.branches = run.branches
        self.junctions = run.junctions
        self.endpoints = run.endpoints
        self.thickness = run.thickness
        self.branch_table = run.branch_table
        self.component_table = run.component_table
        self.summary = run.summary
        self.accumulation = self.confidence = self.radius = None
        self.map_spacing = self.map_origin = self.map_direction = None
        for name in ("accumulation", "confidence", "radius"):
            view = getattr(run, name)
            if view is not None:
                array, spacing, origin, direction = view
                setattr(self, name, array)
                self.map_spacing, self.map_origin = spacing, origin
                self.map_direction = _np.array(direction)

    @property
    def components(self):
        """The component table (alias of ``component_table``)."""
        return self.component_table

    def __repr__(self):
        s = self.summary
        return "<tubevote.Centerline: %d vertices, %d edges, %d branches, %d junctions, %d endpoints, %.1f mm>" % (
            s["vertices"], s["edges"], s["branches"], s["junctions"], s["endpoints"], s["total_length"])

    @staticmethod
    def _dataframe(table):
        try:
            import pandas
        except ImportError:
            raise ImportError("pandas is not installed (Debian: apt-get install python3-pandas); "
                              "the table is also a dict of numpy arrays") from None
        return pandas.DataFrame(table)

    def branch_dataframe(self):
        """branches.csv as a pandas DataFrame (needs pandas)."""
        return self._dataframe(self.branch_table)

    def component_dataframe(self):
        """components.csv as a pandas DataFrame (needs pandas)."""
        return self._dataframe(self.component_table)

    def to_networkx(self):
        """The graph as a networkx.Graph: nodes are vertex ids with ``position``, ``radius`` and
        ``label``; edges have ``length`` (mm). Needs networkx."""
        try:
            import networkx
        except ImportError:
            raise ImportError("networkx is not installed (Debian: apt-get install python3-networkx)") from None
        g = networkx.Graph()
        for i, (p, r, l) in enumerate(zip(self.vertices, self.radii, self.labels)):
            g.add_node(i, position=tuple(float(x) for x in p), radius=float(r), label=int(l))
        for a, b in self.edges:
            g.add_edge(int(a), int(b), length=float(_np.linalg.norm(self.vertices[a] - self.vertices[b])))
        return g

    def write(self, folder, maps=True, run_id=None):
        """Writes the CLI's output folder: centerline.vtp/.json/.mrk.json/.swc, branches.csv,
        components.csv, thickness.vtp and, when the run kept them and ``maps``, the three maps as
        NRRD. The same writers as the CLI (tvRunOutputs.h); all files appear at once (written to
        a staging folder next to it, then swapped in: the folder is always one run's). ``run_id``
        names the run in every file (as the CLI's ``--run-id``; default: generated); the input
        file's CRC-32 is recorded for ``centerline_file`` runs."""
        _os.makedirs(folder, exist_ok=True)
        self._run.write(str(folder), self._input_name, bool(maps) and self.accumulation is not None,
                        run_id or "", self._input_path)
        return folder


def _identity():
    return _np.eye(3)


def centerline(mask, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), direction=None, label=None, **params):
    """Centerline graph of a segmented volume.

    - mask: 3-D numpy array indexed [z, y, x] (as ITK's and SimpleITK's array views and Slicer's
      arrayFromVolume give it), of a bool, integer or float dtype; float needs ``threshold=``.
      A C-contiguous array is used in place (no copy); other layouts are copied once.
    - spacing, origin: (x, y, z), mm; direction: 3 x 3, row-major as ITK's GetDirection() matrix
      (default identity).
    - label: the foreground is this label value (default: every non-zero voxel).
    - params: the options of ``tubevote centerline`` in snake_case (rmax: default estimated).
    """
    if not isinstance(mask, _np.ndarray):
        if hasattr(mask, "__array__") or isinstance(mask, (list, tuple)):
            mask = _np.asarray(mask)
        else:
            raise TypeError("mask must be a numpy array, got %s" % type(mask).__name__)
    if mask.dtype.kind not in "biuf" or (mask.dtype.kind == "f" and mask.dtype.itemsize not in (4, 8)):
        raise TypeError("the volume's dtype %s is not supported: use a bool, integer or float array" % mask.dtype)
    spacing = _triple(spacing, "spacing")
    origin = _triple(origin, "origin")
    direction = _identity() if direction is None else _np.asarray(direction, dtype=float)
    if direction.shape != (3, 3):
        raise ValueError("direction must be a 3x3 matrix, got shape %s" % (direction.shape,))
    if label is not None:
        params["label"] = label
    run = _core.centerline_volume(mask, spacing, origin, [float(v) for v in direction.ravel()], "array",
                                  _parameters(params))
    return Centerline(run, "array")


def _triple(value, name):
    values = [float(v) for v in value]
    if len(values) != 3:
        raise ValueError("%s must have 3 values (x, y, z), got %d" % (name, len(values)))
    return values


def centerline_mesh(vertices, faces, rmax, **params):
    """Centerline graph of a triangle mesh: vertices #V x 3 (mm), faces #F x 3 vertex indices
    (wound outward unless ``orientation=`` says otherwise). rmax: the largest tube radius, mm."""
    vertices = _np.asarray(vertices)
    faces = _np.asarray(faces)
    if vertices.dtype.kind not in "iuf":
        raise TypeError("vertices must be numbers, got dtype %s" % vertices.dtype)
    if faces.dtype.kind not in "iu":
        raise TypeError("faces must be integer vertex indices, got dtype %s" % faces.dtype)
    params["rmax"] = rmax
    return Centerline(_core.centerline_mesh(vertices, faces, "mesh", _parameters(params)), "mesh")


def centerline_points(points, normals=None, rmax=None, **params):
    """Centerline graph of a point cloud: points #P x 3 (mm), normals #P x 3 (outward unless
    ``orientation='inward'``) or None (estimated by PCA). rmax: the largest tube radius, mm
    (required)."""
    if rmax is None:
        raise ValueError("--rmax R (the largest tube radius, mm) is required for meshes and point clouds")
    points = _np.asarray(points)
    if points.dtype.kind not in "iuf":
        raise TypeError("points must be numbers, got dtype %s" % points.dtype)
    if normals is not None:
        normals = _np.asarray(normals)
        if normals.dtype.kind not in "iuf":
            raise TypeError("normals must be numbers, got dtype %s" % normals.dtype)
    params["rmax"] = rmax
    return Centerline(_core.centerline_points(points, normals, "points", _parameters(params)), "points")


def centerline_file(path, **params):
    """Centerline graph of a file, read as ``tubevote centerline`` reads it: a mesh (.off .ply .stl
    .obj .vtk .vtp), a point cloud (.ply without faces, .xyz .txt .pts .asc) or a volume (.nrrd
    .nhdr .nii .nii.gz .mha .mhd). Meshes and clouds need rmax."""
    path = _os.fspath(path)
    return Centerline(_core.centerline_file(path, _parameters(params)), _os.path.basename(path), path)

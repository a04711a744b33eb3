"""Results for other tools: VTK time series for ParaView (``.pvd`` of ``.vtp``) and CSV time series.

VTK (XML PolyData, appended nowhere: each ``.vtp`` holds its arrays inline, base64 binary):

- ``cable.pvd`` -> ``cable_NNNNN.vtp``, one per output sample: points are the nodes (positions in M, m),
  cells are the links (a two-point line each, from its upper node to its lower node; unused feed-mode
  slots are left out). Cell data: ``tension`` (N), ``slack`` (1 where the tension is negative),
  ``link_length`` (m). Point data: ``velocity`` (m/s): the file's ``node_velocity`` (velocity in R,
  components on M's axes) when it has one, else central differences of ``node_position`` in time
  (velocity relative to M; the field data ``velocity_source`` says which).
- ``bodies.pvd`` -> ``bodies_NNNNN.vtp``: one vertex per body at its mass centre, point data ``axis``
  (the body's x axis in M, for ParaView's Glyph filter), ``length``, ``diameter`` (m) and ``euler``
  (yaw, pitch, roll, deg; 0 for point bodies).
"""

from __future__ import annotations

import base64
import csv
import math
import struct
from pathlib import Path

import numpy as np
import xarray as xr

VTK_TYPES = {np.dtype("<f8"): "Float64", np.dtype("<f4"): "Float32", np.dtype("<i8"): "Int64", np.dtype("<u1"): "UInt8"}


def _array(name: str, values: np.ndarray, components: int = 1) -> str:
    values = np.ascontiguousarray(values)
    raw = values.astype(values.dtype.newbyteorder("<")).tobytes()
    data = base64.b64encode(struct.pack("<Q", len(raw)) + raw).decode("ascii")
    kind = VTK_TYPES[values.dtype.newbyteorder("<")]
    return (
        f'<DataArray type="{kind}" Name="{name}" NumberOfComponents="{components}" format="binary">{data}</DataArray>'
    )


def _polydata(points: np.ndarray, point_data: str, cells: tuple[str, int, str], cell_data: str, field: str = "") -> str:
    """A .vtp document; cells = (tag "Lines" or "Verts", count, connectivity and offsets arrays)."""
    tag, count, arrays = cells
    return (
        '<?xml version="1.0"?>\n'
        '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">\n'
        f"<PolyData>{field}\n"
        f'<Piece NumberOfPoints="{len(points)}" NumberOfVerts="{count if tag == "Verts" else 0}" '
        f'NumberOfLines="{count if tag == "Lines" else 0}" NumberOfStrips="0" NumberOfPolys="0">\n'
        f"<Points>{_array('Points', points.astype('<f8'), 3)}</Points>\n"
        f"<PointData>{point_data}</PointData>\n<CellData>{cell_data}</CellData>\n"
        f"<{tag}>{arrays}</{tag}>\n</Piece>\n</PolyData>\n</VTKFile>\n"
    )


def _cells(tag: str, connectivity: np.ndarray, offsets: np.ndarray) -> tuple[str, int, str]:
    arrays = _array("connectivity", connectivity.astype("<i8")) + _array("offsets", offsets.astype("<i8"))
    return tag, len(offsets), arrays


def node_velocity(ds: xr.Dataset) -> tuple[np.ndarray, str]:
    """Node velocities (K, N+1, 3), m/s, and where they come from (see the module docstring)."""
    if "node_velocity" in ds:
        return ds["node_velocity"].values, "node_velocity of the result (velocity in R, components on M's axes)"
    pos, t = ds["node_position"].values, ds["time"].values
    if len(t) < 2:
        return np.zeros_like(pos), "zero: a single instant without node_velocity"
    return np.gradient(pos, t, axis=0), "central differences of node_position (velocity relative to M)"


def _pvd(path: Path, files: list[str], times: np.ndarray) -> None:
    rows = "\n".join(
        f'<DataSet timestep="{t!r}" part="0" file="{f}"/>' for t, f in zip(times.tolist(), files, strict=True)
    )
    path.write_text(
        f'<?xml version="1.0"?>\n<VTKFile type="Collection" version="1.0" byte_order="LittleEndian">\n'
        f"<Collection>\n{rows}\n</Collection>\n</VTKFile>\n"
    )


def write_vtk(ds: xr.Dataset, folder: str | Path) -> list[Path]:
    """Write ``cable.pvd`` and ``bodies.pvd`` with their ``.vtp`` files into ``folder``; returns the two .pvd paths."""
    folder = Path(folder)
    folder.mkdir(exist_ok=True)
    times = ds["time"].values
    pos = ds["node_position"].values
    ten = ds["link_tension"].values
    length = ds["link_length"].values
    up = ds["link_up"].values.astype(np.int64)
    vel, source = node_velocity(ds)
    digits = max(5, len(str(len(times) - 1)))
    field = "<FieldData>" + _string_array("velocity_source", source) + "</FieldData>"
    cable_files, body_files = [], []
    nb = ds.sizes.get("body", 0)
    bpos = ds["body_position"].values if nb else np.zeros((len(times), 0, 3))
    euler = np.nan_to_num(ds["body_euler"].values) if nb else np.zeros((len(times), 0, 3))
    blen = ds["body_length"].values if "body_length" in ds else np.zeros(nb)
    bdia = ds["body_diameter"].values if "body_diameter" in ds else np.zeros(nb)
    for k in range(len(times)):
        used = np.flatnonzero(np.isfinite(ten[k]))
        conn = np.column_stack([up[used], used + 1]).ravel()
        cells = _cells("Lines", conn, 2 * np.arange(1, len(used) + 1))
        cell_data = (
            _array("tension", ten[k, used])
            + _array("slack", (ten[k, used] < 0).astype(np.uint8))
            + _array("link_length", length[k, used])
        )
        name = f"cable_{k:0{digits}d}.vtp"
        (folder / name).write_text(_polydata(pos[k], _array("velocity", vel[k], 3), cells, cell_data, field))
        cable_files.append(name)
        yaw, pitch = np.radians(euler[k, :, 0]), np.radians(euler[k, :, 1])
        axis = np.column_stack([np.cos(yaw) * np.cos(pitch), np.sin(yaw) * np.cos(pitch), -np.sin(pitch)])
        point_data = (
            _array("axis", axis, 3) + _array("length", blen) + _array("diameter", bdia) + _array("euler", euler[k], 3)
        )
        verts = _cells("Verts", np.arange(nb), np.arange(1, nb + 1))
        name = f"bodies_{k:0{digits}d}.vtp"
        (folder / name).write_text(_polydata(bpos[k], point_data, verts, ""))
        body_files.append(name)
    out = [folder / "cable.pvd", folder / "bodies.pvd"]
    _pvd(out[0], cable_files, times)
    _pvd(out[1], body_files, times)
    return out


def _string_array(name: str, text: str) -> str:
    codes = " ".join(str(b) for b in (text.encode("ascii", "replace") + b"\0"))
    return f'<DataArray type="UInt8" Name="{name}" NumberOfTuples="{len(text) + 1}" format="ascii">{codes}</DataArray>'


def csv_columns(ds: xr.Dataset) -> list[tuple[str, np.ndarray]]:
    """(header, values (K,)) of every variable with one value per sample and per entry of a small
    dimension (body, cable, surface, axis, angle): "tow_tension (N)", "body_depth[fish] (m)", ..."""
    cols = [("time (s)", ds["time"].values)]
    small = {"body", "cable", "surface", "axis", "angle"}
    for name, da in ds.data_vars.items():
        if not da.dims or da.dims[0] != "time" or not set(da.dims[1:]) <= small or da.dtype.kind not in "fiub":
            continue
        unit = da.attrs.get("units", "")
        suffix = f" ({unit})" if unit and unit != "1" else ""
        flat = da.values.reshape(da.sizes["time"], -1)
        labels = (
            [""]
            if da.ndim == 1
            else [
                "[" + ",".join(str(v) for v in combo) + "]"
                for combo in np.array(np.meshgrid(*[da[d].values for d in da.dims[1:]], indexing="ij"))
                .reshape(da.ndim - 1, -1)
                .T
            ]
        )
        cols += [(f"{name}{lab}{suffix}", flat[:, j].astype(float)) for j, lab in enumerate(labels)]
    return cols


def write_csv(ds: xr.Dataset, path: str | Path) -> Path:
    """Write the per-sample time series of ``ds`` (see csv_columns) as one CSV table; returns the path."""
    path = Path(path)
    cols = csv_columns(ds)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow([h for h, _ in cols])
        for row in zip(*(v for _, v in cols), strict=True):
            w.writerow(["" if not math.isfinite(x) else repr(float(x)) for x in row])
    return path

"""A netCDF classic file (64-bit offset format, CDF-2) grown record by record, consistent at every instant.

The classic format stores the time-dependent variables record by record after everything else, and
the header holds the record count. An append writes whole records past the committed ones, syncs
them to the disk, then rewrites the start of the header (record count, status and statistics
attributes: one write within the first 4 KiB) and syncs again. A reader (any netCDF library, plain
``xarray.open_dataset``) sees exactly the committed records: a process killed inside an append, or a
write refused because the disk is full, leaves the previous commit intact, since bytes past the
committed records are ignored. An append costs O(records appended), whatever the size of the file.

The file is created under a temporary name in the same directory and renamed onto the path, so the
path never holds a half-written header. Reference: the NetCDF Classic Format Specification
(Unidata, netCDF-C documentation, "File Format Specifications").
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import xarray as xr
from xarray.backends.netcdf3 import encode_nc3_attr_value, encode_nc3_variable
from xarray.conventions import cf_encoder, encode_dataset_coordinates

NC_DIMENSION, NC_VARIABLE, NC_ATTRIBUTE = 10, 11, 12
NC_TYPES = {"i1": 1, "S1": 2, "i2": 3, "i4": 4, "f4": 5, "f8": 6}
RECORD_DIM = "time"
HEADER_BLOCK = 4096  # the commit rewrites bytes [0, mutable end) of the header, which must fit in this
STATUS_WIDTH = 1024  # characters reserved for the status attribute (longer texts are cut)
MAX_RECORDS = 2**31 - 1
EMPTY_ATTR = "tocabs_empty_variables"  # variables left out of the file (see storable)


class ResultFileError(OSError):
    """The results file could not be created or written (message names the path and the reason)."""


class ResultReadError(ValueError):
    """A file that is not a readable results file (message names the path and the reason)."""


def _name(text: str) -> bytes:
    raw = text.encode("utf-8")
    return _int(len(raw)) + raw + b"\0" * (-len(raw) % 4)


def _values(value: np.ndarray) -> tuple[int, bytes]:
    """(nc_type, nelems + padded values) of an encoded attribute or variable value."""
    if isinstance(value, bytes):  # text kept as it is (NUL padding included)
        return NC_TYPES["S1"], _int(len(value)) + value + b"\0" * (-len(value) % 4)
    a = np.atleast_1d(np.asarray(value))
    kind = "S1" if a.dtype.kind == "S" else a.dtype.str[1:]
    if a.dtype.kind == "S":
        raw = b"".join(a.tolist())
        n = len(raw)
    else:
        raw = a.astype(">" + kind).tobytes()
        n = a.size
    if kind not in NC_TYPES:
        raise TypeError(f"type {a.dtype} has no netCDF classic equivalent")
    return NC_TYPES[kind], _int(n) + raw + b"\0" * (-len(raw) % 4)


def _attributes(attrs: dict) -> bytes:
    if not attrs:
        return b"\0" * 8
    parts = [np.array([NC_ATTRIBUTE, len(attrs)], ">i4").tobytes()]
    for key, value in attrs.items():
        kind, body = _values(value if isinstance(value, bytes) else encode_nc3_attr_value(value))
        parts.append(_name(key) + _int(kind) + body)
    return b"".join(parts)


def storable(ds: xr.Dataset) -> xr.Dataset:
    """``ds`` less the variables over an empty dimension other than time (no surfaces, no bodies): the
    classic format reads a dimension of length 0 as the record dimension. What was left out is described
    in the attribute EMPTY_ATTR, from which :func:`open_result` puts it back."""
    empty = [d for d, n in ds.sizes.items() if n == 0 and d != RECORD_DIM]
    if not empty:
        return ds
    left = {k: v for k, v in ds.variables.items() if set(v.dims) & set(empty)}
    described = {
        k: {"dims": list(v.dims), "dtype": "str" if v.dtype.kind in "OUS" else v.dtype.str,
            "coord": k in ds.coords, "attrs": {a: _plain(x) for a, x in v.attrs.items()}}
        for k, v in left.items()
    }  # fmt: skip
    return ds.drop_dims(empty).assign_attrs({EMPTY_ATTR: json.dumps(described)})


def _plain(value: object) -> object:
    if isinstance(value, np.generic):
        return value.item()
    return value if isinstance(value, (str, int, float)) else str(value)


def encode(ds: xr.Dataset) -> tuple[dict[str, xr.Variable], dict]:
    """The variables and attributes of ``ds`` as xarray writes them to a netCDF classic file."""
    variables, attrs = encode_dataset_coordinates(storable(ds))
    variables, attrs = cf_encoder(variables, attrs)
    return {k: encode_nc3_variable(v, name=k) for k, v in variables.items()}, attrs


def open_result(path: str | Path) -> xr.Dataset:
    """The dataset of a results file, loaded into memory: a file this module wrote (netCDF classic, the
    variables over empty dimensions put back) or any netCDF-4/HDF5 file (sweeps, results of tocabs
    before 0.2). Raises :class:`ResultReadError` naming the path for a file that is neither."""
    path = Path(path)
    try:
        with open(path, "rb") as f:
            magic = f.read(8)
    except OSError as e:
        raise ResultReadError(f"cannot read the results file {path}: {e.strerror or e}") from None
    engine = "scipy" if magic[:3] == b"CDF" else "h5netcdf" if magic == b"\x89HDF\r\n\x1a\n" else None
    if engine is None:
        raise ResultReadError(f"cannot read the results file {path}: it is not a readable netCDF file "
                              "(neither netCDF classic nor netCDF-4/HDF5)")  # fmt: skip
    try:
        with xr.open_dataset(path, engine=engine) as opened:
            ds = opened.load()
    except Exception as e:  # the readers' many errors on a damaged file (ValueError, OSError, TypeError...)
        raise ResultReadError(
            f"cannot read the results file {path}: it is not a readable netCDF file ({type(e).__name__}: {e})"
        ) from None
    return _restore_empty(ds)


def _restore_empty(ds: xr.Dataset) -> xr.Dataset:
    described = json.loads(ds.attrs.pop(EMPTY_ATTR, "{}"))
    for name, d in described.items():
        shape = tuple(ds.sizes.get(dim, 0) for dim in d["dims"])
        empty = np.zeros(shape, dtype=object if d["dtype"] == "str" else np.dtype(d["dtype"]))
        variable = xr.Variable(d["dims"], empty, d["attrs"])
        if d["coord"]:
            ds = ds.assign_coords({name: variable})
        else:
            ds[name] = variable
    return ds


def _sync_dir(path: Path) -> None:
    fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


class RecordFile:
    """A results file at ``path`` defined by ``template`` (a dataset whose time-dependent variables have
    ``time`` as their first dimension), grown by :meth:`append`, committed with :meth:`commit`.

    ``status`` and ``stats`` (names of numeric attributes, values as float) are the attributes a commit
    may change; they come first in the header. ``overwrite``: replace an existing file (else refuse).
    """

    def __init__(self, path: str | Path, template: xr.Dataset, status: str, stats: dict[str, float],
                 *, overwrite: bool = False) -> None:  # fmt: skip
        self.path = Path(path)
        check_output_path(self.path, overwrite)
        variables, attrs = encode(template.isel({RECORD_DIM: slice(0, 0)}))
        self.stat_names = tuple(stats)
        self.attrs = {k: v for k, v in attrs.items() if k != "status" and k not in stats}
        self.records = [k for k, v in variables.items() if v.dims[:1] == (RECORD_DIM,)]
        self.fixed = [k for k, v in variables.items() if v.dims[:1] != (RECORD_DIM,)]
        self.variables = variables
        dims: dict[str, int] = {}
        for v in variables.values():
            for d, n in zip(v.dims, v.shape, strict=True):
                dims[d] = 0 if d == RECORD_DIM else n
        dims.setdefault(RECORD_DIM, 0)
        self.dims = dims
        self.slice_bytes = {k: _slice_size(variables[k]) for k in self.records}
        self.numrecs = 0
        self._layout()
        self._create(status, stats)

    def _head(self, status: str, stats: dict[str, float]) -> bytes:
        """Magic, record count, dimensions and the mutable attributes (status, statistics)."""
        text = status.encode("utf-8")[:STATUS_WIDTH].decode("utf-8", "ignore").encode("utf-8")
        mutable: dict[str, object] = {"status": text.ljust(STATUS_WIDTH, b"\0")}
        mutable.update({k: np.float64(stats.get(k, np.nan)) for k in self.stat_names})
        names = list(self.dims)
        dim_list = np.array([NC_DIMENSION, len(names)], ">i4").tobytes() + b"".join(
            _name(d) + _int(self.dims[d]) for d in names
        )
        body = _attributes({**mutable, **self.attrs})
        head = b"CDF\x02" + _int(self.numrecs) + dim_list + body
        return head

    def _layout(self) -> None:
        """Header bytes and every variable's begin offset (fixed variables, then the records)."""
        probe = self._head("", {})
        self.mutable_end = len(self._head("", {})) - len(_attributes(self.attrs)) + 8
        if self.mutable_end > HEADER_BLOCK:
            raise ValueError("too many dimensions for the results file header")
        names = list(self.dims)
        var_entries = []
        offsets = {}
        header_len = len(probe) + 8 + sum(
            len(self._var_entry(k, names, 0, 0)) for k in self.variables
        )  # entries have a fixed size whatever the begin offset (int64)
        pos = header_len
        for k in self.fixed:
            offsets[k] = pos
            pos += _padded(self.variables[k].size * self.variables[k].dtype.itemsize)
        for k in self.records:
            offsets[k] = pos
            pos += self.slice_bytes[k]
        self.offsets, self.data_start = offsets, header_len
        self.record_start = offsets[self.records[0]] if self.records else pos
        self.record_size = sum(self.slice_bytes.values())
        for k in self.variables:
            v = self.variables[k]
            vsize = self.slice_bytes[k] if k in self.slice_bytes else _padded(v.size * v.dtype.itemsize)
            var_entries.append(self._var_entry(k, names, vsize, offsets[k]))
        self.var_list = np.array([NC_VARIABLE, len(var_entries)], ">i4").tobytes() + b"".join(var_entries)

    def _var_entry(self, k: str, names: list[str], vsize: int, begin: int) -> bytes:
        v = self.variables[k]
        kind = NC_TYPES["S1" if v.dtype.kind == "S" else v.dtype.str[1:]]
        return (
            _name(k)
            + np.array([len(v.dims), *(names.index(d) for d in v.dims)], ">i4").tobytes()
            + _attributes(dict(v.attrs))
            + np.array([kind, min(vsize, 2**32 - 1)], ">u4").tobytes()
            + np.array([begin], ">i8").tobytes()
        )

    def _create(self, status: str, stats: dict[str, float]) -> None:
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        try:
            with open(tmp, "wb") as f:
                f.write(self._head(status, stats) + self.var_list)
                for k in self.fixed:
                    f.seek(self.offsets[k])
                    f.write(_bytes(self.variables[k].values, self.variables[k].dtype))
                f.truncate(self.record_start)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.path)
            _sync_dir(self.path)
        except OSError as e:
            tmp.unlink(missing_ok=True)
            raise ResultFileError(f"cannot write the results file {self.path}: {e.strerror or e}") from None
        self.fd = os.open(self.path, os.O_RDWR)

    def append(self, chunk: xr.Dataset) -> None:
        """Write the time steps of ``chunk`` (same variables as the template) past the committed records.
        They become visible at the next :meth:`commit`."""
        k = chunk.sizes.get(RECORD_DIM, 0)
        if k == 0:
            return
        variables, _ = encode(chunk)
        buf = np.zeros((k, self.record_size), np.uint8)
        col = 0
        for name in self.records:
            v = self.variables[name]
            data = np.ascontiguousarray(np.asarray(variables[name].values, dtype=v.dtype.newbyteorder(">")))
            raw = data.reshape(k, -1).view(np.uint8)
            buf[:, col : col + raw.shape[1]] = raw
            col += self.slice_bytes[name]
        self._write(buf.tobytes(), self.record_start + (self.numrecs + self.pending) * self.record_size)
        self.pending += k

    pending = 0

    def set_fixed(self, ds: xr.Dataset, names: list[str]) -> None:
        """Overwrite the values of fixed (time-independent) variables ``names`` (same shapes)."""
        variables, _ = encode(ds)
        for name in names:
            self._write(_bytes(variables[name].values, self.variables[name].dtype), self.offsets[name])

    def commit(self, status: str, stats: dict[str, float]) -> None:
        """Make the appended records durable and visible, with this status and these statistics."""
        if self.numrecs + self.pending > MAX_RECORDS:
            raise ResultFileError(f"cannot write the results file {self.path}: more than {MAX_RECORDS} time steps")
        self._sync()
        self.numrecs += self.pending
        self.pending = 0
        self._write(self._head(status, stats)[: self.mutable_end], 0)
        self._sync()

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1

    def _write(self, data: bytes, offset: int) -> None:
        try:
            view = memoryview(data)
            while view:
                n = os.pwrite(self.fd, view, offset)
                view, offset = view[n:], offset + n
        except OSError as e:
            raise ResultFileError(f"cannot write the results file {self.path}: {e.strerror or e}") from None

    def _sync(self) -> None:
        try:
            os.fsync(self.fd)
        except OSError as e:
            raise ResultFileError(f"cannot write the results file {self.path}: {e.strerror or e}") from None


def check_output_path(path: Path, overwrite: bool) -> None:
    """Refuse an output path whose folder is missing or cannot be written, that is a folder, or that
    exists while ``overwrite`` is false (FileNotFoundError, PermissionError, IsADirectoryError,
    FileExistsError: messages name the path)."""
    if not path.parent.is_dir():
        raise FileNotFoundError(f"the folder {path.parent} of the output {path} does not exist (create it first)")
    if path.is_dir():
        raise IsADirectoryError(f"the output {path} is a folder, expected a file name")
    if not os.access(path.parent, os.W_OK | os.X_OK):
        raise PermissionError(f"the folder {path.parent} of the output {path} cannot be written (permission denied)")
    if path.exists() and not overwrite:
        raise FileExistsError(f"the output {path} exists; give --force (Python: overwrite=True) to replace it")


def write_dataset(ds: xr.Dataset, path: str | Path, *, overwrite: bool = False) -> Path:
    """Write a whole result dataset to ``path`` (created atomically: the path holds the old file or the
    complete new one at every instant)."""
    attrs = dict(ds.attrs)
    status = str(attrs.pop("status", ""))
    if RECORD_DIM not in ds.dims:
        raise ValueError("a results dataset has a time dimension")
    f = RecordFile(path, ds.assign_attrs(attrs), status, {}, overwrite=overwrite)
    try:
        f.append(ds)
        f.commit(status, {})
    finally:
        f.close()
    return Path(path)


def _int(n: int) -> bytes:
    return np.array([n], ">i4").tobytes()


def _slice_size(v: xr.Variable) -> int:
    return _padded(int(np.prod(v.shape[1:], dtype=np.int64)) * v.dtype.itemsize)


def _padded(n: int) -> int:
    return n + (-n % 4)


def _bytes(values: np.ndarray, dtype: np.dtype) -> bytes:
    raw = np.ascontiguousarray(np.asarray(values, dtype=dtype.newbyteorder(">"))).tobytes()
    return raw + b"\0" * (-len(raw) % 4)

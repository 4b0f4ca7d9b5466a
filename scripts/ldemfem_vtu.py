"""Read the files ldemfem writes for ParaView, with numpy only.

    import ldemfem_vtu
    grid = ldemfem_vtu.read_vtu("ldemfem-output/fields/lattice-000003.vtu")
    grid["points"]            # (n_points, 3) reference coordinates [m]
    grid["connectivity"]      # (n_cells, 2) point indices of each bar
    grid["cell"]["state"]     # 0 undamaged, 1 damaged, 2 broken
    grid["point"]["displacement"]  # (n_points, 3) [m]
    grid["field"]["TimeValue"]     # [s]
    ldemfem_vtu.read_pvd("ldemfem-output/fields.pvd")  # [(time, part, file)]
    fe = ldemfem_vtu.read_far_field("ldemfem-output/fields/fe_lower-000003.pvtu")
    fe["quads"]               # (n_cells, 4, 2) corners of the 2D far field's cells [m]
    fe["cell"]["damage"]      # per cell (its points' mean: deal.II writes cell data at them)

Only what ldemfem writes is supported: the lattice's UnstructuredGrid with raw
appended data and header_type UInt64; the far fields' deal.II pieces (inline
base64, zlib-compressed, UInt32 headers) of 2D quadrilaterals.
"""

import base64
import os
import struct
import xml.etree.ElementTree as ET
import zlib

import numpy as np

_TYPES = {
    "UInt8": np.uint8,
    "Int32": np.int32,
    "Int64": np.int64,
    "UInt32": np.uint32,
    "Float32": np.float32,
    "Float64": np.float64,
}


def read_vtu(path):
    """The arrays of the .vtu file at path, as a dict (see the module doc)."""
    with open(path, "rb") as f:
        data = f.read()
    start = data.find(b"<AppendedData")
    if start < 0:
        raise ValueError(f"{path}: no AppendedData section")
    underscore = data.find(b"_", start)
    root = ET.fromstring(data[:start].decode() + "</VTKFile>")
    if root.get("type") != "UnstructuredGrid" or root.get("header_type") != "UInt64":
        raise ValueError(f"{path}: not an UnstructuredGrid with UInt64 headers")
    order = "<" if root.get("byte_order") == "LittleEndian" else ">"
    base = underscore + 1

    def array(element):
        offset = base + int(element.get("offset"))
        n_bytes = int(np.frombuffer(data, dtype=order + "u8", count=1, offset=offset)[0])
        dtype = np.dtype(_TYPES[element.get("type")]).newbyteorder(order)
        if offset + 8 + n_bytes > len(data):
            raise ValueError(f"{path}: array {element.get('Name')} is truncated")
        values = np.frombuffer(data, dtype=dtype, count=n_bytes // dtype.itemsize, offset=offset + 8)
        components = int(element.get("NumberOfComponents", "1"))
        return values.reshape(-1, components) if components > 1 else values

    grid = root.find("UnstructuredGrid")
    piece = grid.find("Piece")
    out = {
        "n_points": int(piece.get("NumberOfPoints")),
        "n_cells": int(piece.get("NumberOfCells")),
        "point": {a.get("Name"): array(a) for a in piece.find("PointData")},
        "cell": {a.get("Name"): array(a) for a in piece.find("CellData")},
        "field": {},
    }
    field = grid.find("FieldData")
    if field is not None:
        out["field"] = {a.get("Name"): array(a)[0] for a in field}
    out["points"] = array(piece.find("Points").find("DataArray"))
    cells = {a.get("Name"): array(a) for a in piece.find("Cells")}
    out["offsets"] = cells["offsets"]
    out["types"] = cells["types"]
    out["connectivity"] = cells["connectivity"].reshape(-1, 2)
    return out


def _deal_ii_array(element):
    """A DataArray of a deal.II .vtu (binary, zlib-compressed, UInt32 header)."""
    text = "".join(element.text.split())
    n_blocks = struct.unpack("<I", base64.b64decode(text[:8])[:4])[0]
    header_chars = 4 * ((4 * (3 + n_blocks) + 2) // 3)
    header = struct.unpack("<%dI" % (3 + n_blocks), base64.b64decode(text[:header_chars])[: 4 * (3 + n_blocks)])
    raw = base64.b64decode(text[header_chars:])
    data, pos = b"", 0
    for size in header[3:]:
        data += zlib.decompress(raw[pos : pos + size])
        pos += size
    values = np.frombuffer(data, dtype=_TYPES[element.get("type")])
    n = int(element.get("NumberOfComponents", "1"))
    return values.reshape(-1, n) if n > 1 else values


def read_far_field(pvtu):
    """The 2D far field of a .pvtu record (all its pieces): "quads", the
    (n_cells, 4, 2) corners of its cells, counter-clockwise, and "cell", each
    scalar point array averaged over each cell's points (deal.II writes a
    cell's data at its patch's points)."""
    quads, cell = [], {}
    for p in ET.parse(pvtu).getroot().iter("Piece"):
        root = ET.parse(os.path.join(os.path.dirname(pvtu), p.get("Source"))).getroot()
        piece = root.find("UnstructuredGrid").find("Piece")
        pts = _deal_ii_array(piece.find("Points").find("DataArray"))
        cells = {d.get("Name"): _deal_ii_array(d) for d in piece.find("Cells")}
        conn = cells["connectivity"].reshape(-1, 4)
        quads.append(pts[conn][:, :, :2])
        for d in piece.find("PointData"):
            values = _deal_ii_array(d)
            if values.ndim == 1:
                cell.setdefault(d.get("Name"), []).append(values[conn].mean(axis=1))
    return {"quads": np.concatenate(quads), "cell": {k: np.concatenate(v) for k, v in cell.items()}}


def read_pvd(path):
    """The data sets of the time record at path: [(time, part, file path)],
    file paths relative to the working directory."""
    root = ET.parse(path).getroot()
    here = os.path.dirname(path)
    return [
        (float(d.get("timestep")), int(d.get("part", "0")), os.path.join(here, d.get("file")))
        for d in root.find("Collection")
    ]

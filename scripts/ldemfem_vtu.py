"""Read the files ldemfem writes for ParaView, with numpy only.

    import ldemfem_vtu
    grid = ldemfem_vtu.read_vtu("ldemfem-output/fields/lattice-000003.vtu")
    grid["points"]            # (n_points, 3) reference coordinates [m]
    grid["connectivity"]      # (n_cells, 2) point indices of each bar
    grid["cell"]["state"]     # 0 undamaged, 1 damaged, 2 broken
    grid["point"]["displacement"]  # (n_points, 3) [m]
    grid["field"]["TimeValue"]     # [s]
    ldemfem_vtu.read_pvd("ldemfem-output/fields.pvd")  # [(time, part, file)]

Only what ldemfem writes is supported: UnstructuredGrid, raw appended data,
header_type UInt64.
"""

import os
import xml.etree.ElementTree as ET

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


def read_pvd(path):
    """The data sets of the time record at path: [(time, part, file path)],
    file paths relative to the working directory."""
    root = ET.parse(path).getroot()
    here = os.path.dirname(path)
    return [
        (float(d.get("timestep")), int(d.get("part", "0")), os.path.join(here, d.get("file")))
        for d in root.find("Collection")
    ]

"""Minimal PLY reader (ascii and binary little/big endian): vertex positions and triangles."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import DataError

PLY_TYPES = {
    "char": "i1",
    "int8": "i1",
    "uchar": "u1",
    "uint8": "u1",
    "short": "i2",
    "int16": "i2",
    "ushort": "u2",
    "uint16": "u2",
    "int": "i4",
    "int32": "i4",
    "uint": "u4",
    "uint32": "u4",
    "float": "f4",
    "float32": "f4",
    "double": "f8",
    "float64": "f8",
}


def read_ply(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """→ vertices [V, 3] float64 (file units), faces [F, 3] int64 (polygons fanned)."""
    if not path.is_file():
        raise DataError(path, "file", "model PLY not found")
    data = path.read_bytes()
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise DataError(path, "header", "not a PLY file")
    header = data[:end].decode("ascii", "replace").splitlines()
    body_start = data.index(b"\n", end) + 1
    fmt, elements = "ascii", []
    for line in header:
        words = line.split()
        if not words:
            continue
        if words[0] == "format":
            fmt = words[1]
        elif words[0] == "element":
            elements.append({"name": words[1], "count": int(words[2]), "props": []})
        elif words[0] == "property" and elements:
            elements[-1]["props"].append(words[1:])
    names = [e["name"] for e in elements]
    if "vertex" not in names:
        raise DataError(path, "element vertex", "missing")
    endian = {"binary_little_endian": "<", "binary_big_endian": ">"}.get(fmt)
    if fmt != "ascii" and endian is None:
        raise DataError(path, "format", f"unsupported {fmt!r}")
    try:
        if endian is None:
            return _read_ascii(elements, data[body_start:].decode("ascii").split())
        return _read_binary(elements, data[body_start:], endian)
    except (ValueError, IndexError, KeyError) as err:
        raise DataError(path, "body", f"cannot parse: {err}") from err


def _vertex_xyz(props: list[list[str]], values: np.ndarray) -> np.ndarray:
    columns = [p[-1] for p in props]
    return np.stack([values[:, columns.index(axis)] for axis in "xyz"], 1).astype(np.float64)


def _fan(polygons: list[np.ndarray]) -> np.ndarray:
    tris = [[poly[0], poly[k], poly[k + 1]] for poly in polygons for k in range(1, len(poly) - 1)]
    return np.asarray(tris, dtype=np.int64).reshape(-1, 3)


def _read_ascii(elements, tokens: list[str]):
    pos, vertices, faces = 0, None, np.zeros((0, 3), np.int64)
    for element in elements:
        rows = []
        for _ in range(element["count"]):
            row = []
            for prop in element["props"]:
                if prop[0] == "list":
                    count = int(tokens[pos])
                    row.append(np.asarray(tokens[pos + 1 : pos + 1 + count], dtype=np.int64))
                    pos += 1 + count
                else:
                    row.append(float(tokens[pos]))
                    pos += 1
            rows.append(row)
        if element["name"] == "vertex":
            vertices = _vertex_xyz(element["props"], np.asarray(rows, dtype=np.float64))
        elif element["name"] == "face":
            faces = _fan([r[0] for r in rows])
    return vertices, faces


def _read_binary(elements, body: bytes, endian: str):
    pos, vertices, faces = 0, None, np.zeros((0, 3), np.int64)
    for element in elements:
        props = element["props"]
        if all(p[0] != "list" for p in props):
            dtype = np.dtype([(p[1], endian + PLY_TYPES[p[0]]) for p in props])
            table = np.frombuffer(body, dtype, element["count"], pos)
            pos += dtype.itemsize * element["count"]
            if element["name"] == "vertex":
                values = np.stack([table[p[1]].astype(np.float64) for p in props], 1)
                vertices = _vertex_xyz(props, values)
            continue
        polygons = []
        for _ in range(element["count"]):
            for prop in props:
                if prop[0] == "list":
                    count_t = np.dtype(endian + PLY_TYPES[prop[1]])
                    item_t = np.dtype(endian + PLY_TYPES[prop[2]])
                    count = int(np.frombuffer(body, count_t, 1, pos)[0])
                    pos += count_t.itemsize
                    polygons.append(np.frombuffer(body, item_t, count, pos).astype(np.int64))
                    pos += item_t.itemsize * count
                else:
                    pos += np.dtype(PLY_TYPES[prop[0]]).itemsize
        if element["name"] == "face":
            faces = _fan(polygons)
    return vertices, faces


def sample_surface(vertices: np.ndarray, faces: np.ndarray, count: int, seed: int) -> np.ndarray:
    """Area-weighted uniform points on the triangles (the vertices if there are none)."""
    rng = np.random.default_rng(seed)
    if len(faces) == 0:
        return vertices[rng.choice(len(vertices), count, replace=len(vertices) < count)]
    tri = vertices[faces]
    area = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    pick = rng.choice(len(faces), count, p=area / area.sum())
    a, b = rng.random((2, count, 1))
    flip = (a + b) > 1
    a, b = np.where(flip, 1 - a, a), np.where(flip, 1 - b, b)
    t = tri[pick]
    return t[:, 0] + a * (t[:, 1] - t[:, 0]) + b * (t[:, 2] - t[:, 0])

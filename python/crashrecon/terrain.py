"""The case file's `terrain:` section: the ground under 3D vehicles (`dynamics: 3d`) as a
regular height grid, which the core interpolates bilinearly
(`crates/crashrecon-core/src/terrain.rs`).

A terrain comes from one of:
- `shapes`: the usual primitives (crown, bank, kerb, ditch, ramp) about a straight road
  axis, their heights added on a grid (`TerrainShapes`);
- `grid`: a plain YAML grid for small cases (origin, spacing, rows of heights along X, the
  rows going along Y);
- `file`: an ESRI ASCII grid (`.asc`, the plain raster format GIS tools export), a triangle
  mesh (`.obj`, `.ply`, `.stl`, `.off`, read by `trimesh`) or a point cloud (`.las`, `.laz`,
  read by `laspy`, e.g. from a drone survey). Meshes and point clouds are resampled onto a
  grid of `spacing` (default 0.5 m): a mesh by the highest triangle above each node, a point
  cloud by linear interpolation of its points (scipy's Delaunay `griddata`), nodes outside
  the data taking the nearest node's height.

`offset` moves the file's coordinates into the scene's: scene = file − offset (a survey's
easting/northing to the scene origin); `elevation_offset` is subtracted from the heights.
Planar vehicles ignore the terrain (they use `road.grade`)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, Optional

from pydantic import BeforeValidator, Field, WithJsonSchema, model_validator

from .case_fields import CoordinatePoint, Q, _errors, _fail as _field_error, _Model, check_relative_path
from .errors import CaseError, Problem

if TYPE_CHECKING:  # numpy is imported where a terrain is read: `crashrecon check` stays light
    import numpy as np

#: Most grid nodes per side (the core's `MAX_GRID_NODES_PER_SIDE`).
MAX_NODES_PER_SIDE = 4096

MESH_SUFFIXES = (".obj", ".ply", ".stl", ".off")
CLOUD_SUFFIXES = (".las", ".laz")


def _check_terrain_path(raw: Any) -> Any:
    # the rules of every file a case names (case_fields.check_relative_path), and inside the
    # case's folder tree
    check_relative_path(raw, "a terrain file")
    if ".." in Path(raw).parts:
        raise _field_error(f"must lie in the case file's folder or below it (no `..`), got '{raw}'")
    if not raw.lower().endswith((".asc",) + MESH_SUFFIXES + CLOUD_SUFFIXES):
        raise _field_error(f"must name a .asc, {', '.join(MESH_SUFFIXES)}, .las or .laz file, got '{raw}'")
    return raw


TerrainPath = Annotated[str, BeforeValidator(_check_terrain_path), WithJsonSchema({"type": "string"})]


class TerrainGrid(_Model):
    """A regular grid of heights: `heights[j][i]` at (origin_x + i·spacing_x, origin_y + j·spacing_y)."""

    origin: CoordinatePoint = Field(description="World position of the first node (heights[0][0]).")
    spacing: tuple[Q("length", gt=0, le=1000), Q("length", gt=0, le=1000)] = Field(description="Node spacing [along X, along Y].")
    heights: list[list[Q("length", ge=-1e4, le=1e4)]] = Field(min_length=2, description="Heights, one row per Y node (from origin_y up), each row along X (at least 2 x 2).")

    @model_validator(mode="after")
    def _rectangular(self):
        n = len(self.heights[0])
        errors = []
        if n < 2:
            errors.append((("heights", 0), f"needs at least 2 values, got {n}", None))
        for j, row in enumerate(self.heights):
            if len(row) != n:
                errors.append((("heights", j), f"every row needs {n} values (as row 0), got {len(row)}", None))
                break
        if errors:
            raise _errors(errors, "TerrainGrid")
        return self


PRIMITIVE_KINDS = ("crown", "bank", "kerb", "ditch", "ramp")


class TerrainPrimitive(_Model):
    """One shape of a terrain built from primitives, relative to the road `axis` (a straight
    line; `offset` is the distance to its left, + left of the direction from `from` to `to`;
    `at` the distance along it from `from`): `crown` (parabolic camber of `height` at the axis
    falling to 0 at ±`width`/2), `bank` (a cross-slope of `angle`, rising to the left), `kerb`
    (a step of `height` beyond `offset`, away from the axis, over a ramp of `width`), `ditch`
    (a V of `depth` and top `width` centred at `offset`), `ramp` (a rise of `height` over
    `length` from `at` along the axis, held after it). Heights add up."""

    kind: Literal["crown", "bank", "kerb", "ditch", "ramp"] = Field(description="The shape.")
    offset: Q("length", ge=-1e4, le=1e4) = Field(0.0, description="Distance left of the axis (kerb, ditch).")
    at: Q("length", ge=-1e4, le=1e4) = Field(0.0, description="Distance along the axis from `from` (ramp).")
    height: Q("length", ge=-100, le=100) = Field(0.0, description="Height (crown, kerb, ramp).")
    depth: Q("length", ge=0, le=100) = Field(0.0, description="Depth (ditch).")
    width: Q("length", ge=0, le=1e3) = Field(0.0, description="Width (crown: the carriageway; kerb: its ramp, 0 = a step of one grid cell; ditch: at the top).")
    length: Q("length", ge=0, le=1e4) = Field(0.0, description="Length (ramp; 0 = a step of one grid cell).")
    angle: Q("angle", gt=-math.pi / 4, lt=math.pi / 4) = Field(0.0, description="Cross-slope (bank), + rising to the left.")

    @model_validator(mode="after")
    def _needs(self):
        need = {"crown": ("width",), "ditch": ("width", "depth")}.get(self.kind, ())
        missing = [n for n in need if getattr(self, n) <= 0]
        if missing:
            raise _errors([((n,), f"must be > 0 for `kind: {self.kind}`", None) for n in missing], "TerrainPrimitive")
        return self


class TerrainShapes(_Model):
    """A terrain built from primitives on a grid over `min` … `max` at `spacing`."""

    min: CoordinatePoint = Field(description="Grid corner with the smallest X and Y.")
    max: CoordinatePoint = Field(description="Grid corner with the largest X and Y.")
    spacing: Q("length", gt=0, le=100) = Field(0.25, description="Grid spacing.")
    axis_from: CoordinatePoint = Field((0.0, 0.0), alias="from", description="Start of the road axis.")
    axis_to: CoordinatePoint = Field((1.0, 0.0), alias="to", description="A second point of the road axis (its direction).")
    items: list[TerrainPrimitive] = Field(min_length=1, description="The shapes, heights added.")

    @model_validator(mode="after")
    def _box(self):
        errors = []
        if not (self.max[0] > self.min[0] and self.max[1] > self.min[1]):
            errors.append((("max",), "must be above `min` in both X and Y", None))
        if math.hypot(self.axis_to[0] - self.axis_from[0], self.axis_to[1] - self.axis_from[1]) < 1e-6:
            errors.append((("to",), "must differ from `from` (the axis needs a direction)", None))
        if not errors:
            n = [math.floor((self.max[k] - self.min[k]) / self.spacing) + 1 for k in (0, 1)]
            if max(n) > MAX_NODES_PER_SIDE:
                errors.append((("spacing",), f"gives {n[0]} x {n[1]} nodes; at most {MAX_NODES_PER_SIDE} per side: give a larger spacing", None))
        if errors:
            raise _errors(errors, "TerrainShapes")
        return self


def primitive_heights(t: TerrainShapes) -> tuple[tuple[float, float], tuple[float, float], "np.ndarray"]:
    """The grid (origin, spacing, heights[j][i]) of a terrain built from primitives."""
    import numpy as np

    xs = t.min[0] + t.spacing * np.arange(math.floor((t.max[0] - t.min[0]) / t.spacing) + 1)
    ys = t.min[1] + t.spacing * np.arange(math.floor((t.max[1] - t.min[1]) / t.spacing) + 1)
    gx, gy = np.meshgrid(xs, ys)
    ax, ay = t.axis_from
    dx, dy = t.axis_to[0] - ax, t.axis_to[1] - ay
    norm = math.hypot(dx, dy)
    ex, ey = dx / norm, dy / norm
    along = (gx - ax) * ex + (gy - ay) * ey
    left = -(gx - ax) * ey + (gy - ay) * ex  # + to the left of the axis direction
    z = np.zeros_like(gx)
    cell = t.spacing
    for p in t.items:
        if p.kind == "crown":
            u = np.clip(2.0 * np.abs(left) / p.width, 0.0, 1.0)
            z += p.height * (1.0 - u * u)
        elif p.kind == "bank":
            z += math.tan(p.angle) * left
        elif p.kind == "kerb":
            # beyond the offset, away from the axis (the side the offset lies on)
            side = 1.0 if p.offset >= 0 else -1.0
            beyond = side * (left - p.offset)
            z += p.height * np.clip(beyond / max(p.width, cell) + 0.5, 0.0, 1.0)
        elif p.kind == "ditch":
            z -= p.depth * np.clip(1.0 - 2.0 * np.abs(left - p.offset) / p.width, 0.0, 1.0)
        elif p.kind == "ramp":
            z += p.height * np.clip((along - p.at) / max(p.length, cell), 0.0, 1.0)
    return (float(xs[0]), float(ys[0])), (cell, cell), z


class Terrain(_Model):
    """The ground under 3D vehicles: a `grid`, a `file` or `shapes` (see the module text)."""

    grid: Optional[TerrainGrid] = Field(None, description="A plain height grid.")
    shapes: Optional[TerrainShapes] = Field(None, description="Primitives (crown, bank, kerb, ditch, ramp) about a road axis, on a grid.")
    file: Optional[TerrainPath] = Field(None, description="An ESRI ASCII grid (.asc), a mesh (.obj, .ply, .stl, .off) or a point cloud (.las, .laz), relative to the case file.")
    spacing: Optional[Q("length", gt=0, le=100)] = Field(None, description="Grid spacing a mesh or point cloud is resampled to (default 0.5 m).")
    offset: CoordinatePoint = Field((0.0, 0.0), description="The scene origin in the file's coordinates (scene = file - offset).")
    elevation_offset: Q("length", ge=-1e5, le=1e5) = Field(0.0, description="Subtracted from the file's heights.")

    @model_validator(mode="after")
    def _one(self):
        if sum(x is not None for x in (self.grid, self.file, self.shapes)) != 1:
            raise _errors([((), "give exactly one of `grid`, `file` or `shapes`", None)], "Terrain")
        if self.spacing is not None and (self.file is None or not self.file.lower().endswith(MESH_SUFFIXES + CLOUD_SUFFIXES)):
            raise _errors([(("spacing",), "is only used with a mesh or point-cloud `file`", None)], "Terrain")
        return self


def _fail(message: str, source: Optional[str]) -> CaseError:
    return CaseError([Problem("terrain.file", message)], source)


def read_ascii_grid(path: Path) -> tuple[tuple[float, float], tuple[float, float], np.ndarray]:
    """An ESRI ASCII grid: (origin of node [0][0], spacing, heights rows from south)."""
    import numpy as np

    lines = path.read_text().split("\n")
    header: dict[str, float] = {}
    k = 0
    while k < len(lines) and lines[k].split() and lines[k].split()[0].lower() in (
        "ncols", "nrows", "xllcorner", "yllcorner", "xllcenter", "yllcenter", "cellsize", "nodata_value", "dx", "dy",
    ):
        key, value = lines[k].split()[:2]
        header[key.lower()] = float(value)
        k += 1
    for need in ("ncols", "nrows"):
        if need not in header:
            raise ValueError(f"an ESRI ASCII grid needs a `{need}` line")
    dx = header.get("dx", header.get("cellsize"))
    dy = header.get("dy", header.get("cellsize"))
    if dx is None or dy is None:
        raise ValueError("an ESRI ASCII grid needs `cellsize` (or `dx` and `dy`)")
    ncols, nrows = int(header["ncols"]), int(header["nrows"])
    values = np.array(" ".join(lines[k:]).split(), dtype=float)
    if values.size != ncols * nrows:
        raise ValueError(f"expected {nrows} x {ncols} = {ncols * nrows} heights, got {values.size}")
    z = values.reshape(nrows, ncols)[::-1]  # the file lists the northernmost row first
    nodata = header.get("nodata_value")
    if nodata is not None and np.any(z == nodata):
        raise ValueError(f"{int(np.sum(z == nodata))} cells hold NODATA ({format(nodata, 'g')}); fill them before use")
    # cell-registered (corner) grids: the node is the cell centre
    x0 = header["xllcenter"] if "xllcenter" in header else header.get("xllcorner", 0.0) + 0.5 * dx
    y0 = header["yllcenter"] if "yllcenter" in header else header.get("yllcorner", 0.0) + 0.5 * dy
    return (x0, y0), (dx, dy), z


def _nodes(xmin: float, xmax: float, ymin: float, ymax: float, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    import numpy as np

    nx = int(math.floor((xmax - xmin) / spacing)) + 1
    ny = int(math.floor((ymax - ymin) / spacing)) + 1
    if max(nx, ny) > MAX_NODES_PER_SIDE:
        raise ValueError(f"the data span {xmax - xmin:.1f} x {ymax - ymin:.1f} m needs {nx} x {ny} nodes at {spacing} m; at most {MAX_NODES_PER_SIDE} per side: give a larger `spacing`")
    return xmin + spacing * np.arange(max(nx, 2)), ymin + spacing * np.arange(max(ny, 2))


def _fill_nearest(z: np.ndarray) -> np.ndarray:
    """Nodes without data (NaN) take the nearest node's height."""
    import numpy as np

    missing = np.isnan(z)
    if not missing.any():
        return z
    if missing.all():
        raise ValueError("no grid node lies under the data")
    from scipy import ndimage

    index = ndimage.distance_transform_edt(missing, return_distances=False, return_indices=True)
    return z[tuple(index)]


def rasterize_mesh(vertices: np.ndarray, faces: np.ndarray, spacing: float) -> tuple[tuple[float, float], tuple[float, float], np.ndarray]:
    """The highest triangle above each node of a grid over the mesh's plan extent."""
    import numpy as np

    xs, ys = _nodes(vertices[:, 0].min(), vertices[:, 0].max(), vertices[:, 1].min(), vertices[:, 1].max(), spacing)
    z = np.full((ys.size, xs.size), np.nan)
    x0, y0 = xs[0], ys[0]
    for tri in vertices[faces]:
        (ax, ay, az), (bx, by, bz), (cx, cy, cz) = tri
        det = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy)
        if abs(det) < 1e-12:
            continue  # a vertical or degenerate triangle has no plan area
        i0 = max(int(math.ceil((min(ax, bx, cx) - x0) / spacing - 1e-9)), 0)
        i1 = min(int(math.floor((max(ax, bx, cx) - x0) / spacing + 1e-9)), xs.size - 1)
        j0 = max(int(math.ceil((min(ay, by, cy) - y0) / spacing - 1e-9)), 0)
        j1 = min(int(math.floor((max(ay, by, cy) - y0) / spacing + 1e-9)), ys.size - 1)
        if i1 < i0 or j1 < j0:
            continue
        px, py = np.meshgrid(xs[i0:i1 + 1], ys[j0:j1 + 1])
        l1 = ((by - cy) * (px - cx) + (cx - bx) * (py - cy)) / det
        l2 = ((cy - ay) * (px - cx) + (ax - cx) * (py - cy)) / det
        l3 = 1.0 - l1 - l2
        inside = (l1 >= -1e-9) & (l2 >= -1e-9) & (l3 >= -1e-9)
        h = l1 * az + l2 * bz + l3 * cz
        block = z[j0:j1 + 1, i0:i1 + 1]
        better = inside & ~(block >= h)  # NaN or lower
        block[better] = h[better]
    return (float(x0), float(y0)), (spacing, spacing), _fill_nearest(z)


def resample_points(points: np.ndarray, spacing: float) -> tuple[tuple[float, float], tuple[float, float], np.ndarray]:
    """Linear interpolation of a point cloud (x, y, z) onto a grid over its plan extent."""
    import numpy as np

    from scipy.interpolate import griddata

    xs, ys = _nodes(points[:, 0].min(), points[:, 0].max(), points[:, 1].min(), points[:, 1].max(), spacing)
    gx, gy = np.meshgrid(xs, ys)
    z = griddata(points[:, :2], points[:, 2], (gx, gy), method="linear")
    return (float(xs[0]), float(ys[0])), (spacing, spacing), _fill_nearest(z)


def load_terrain_file(path: Path, spacing: float) -> tuple[tuple[float, float], tuple[float, float], np.ndarray]:
    """Read a terrain file as (origin, spacing, heights[j][i]) in the file's coordinates."""
    import numpy as np

    suffix = path.suffix.lower()
    if suffix == ".asc":
        return read_ascii_grid(path)
    if suffix in MESH_SUFFIXES:
        import trimesh

        mesh = trimesh.load(path, force="mesh")
        if len(mesh.faces) == 0:
            raise ValueError("the mesh has no triangles")
        return rasterize_mesh(np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces), spacing)
    if suffix in CLOUD_SUFFIXES:
        import laspy

        try:
            cloud = laspy.read(path)
        except laspy.errors.LaspyException as exc:
            raise ValueError(f"{exc} (a .laz file needs a LAZ backend: pip install 'laspy[lazrs]')") from None
        points = np.column_stack([np.asarray(cloud.x, float), np.asarray(cloud.y, float), np.asarray(cloud.z, float)])
        if len(points) < 3:
            raise ValueError(f"the point cloud has {len(points)} points; at least 3 are needed")
        return resample_points(points, spacing)
    raise ValueError(f"unknown terrain file type {suffix or '(none)'}: use .asc, {', '.join(MESH_SUFFIXES)} or {', '.join(CLOUD_SUFFIXES)}")


def terrain_spec(t: Terrain, source: Optional[str]) -> dict[str, Any]:
    """The core's `TerrainSpec` (`{"grid": {...}}`) of a case's terrain; a file is read
    relative to the case file (`source`)."""
    if t.grid is not None:
        return {"grid": {"origin": [float(t.grid.origin[0]), float(t.grid.origin[1])],
                         "spacing": [float(t.grid.spacing[0]), float(t.grid.spacing[1])],
                         "heights": [[float(h) for h in row] for row in t.grid.heights]}}
    if t.shapes is not None:
        origin, step, z = primitive_heights(t.shapes)
        return {"grid": {"origin": list(origin), "spacing": list(step), "heights": z.tolist()}}
    assert t.file is not None
    path = Path(t.file)
    if not path.is_absolute() and source:
        path = Path(source).resolve().parent / path
    if not path.is_file():
        raise _fail(f"no such file: {path}", source)
    try:
        origin, step, z = load_terrain_file(path, t.spacing or 0.5)
    except (ValueError, OSError) as exc:
        raise _fail(f"cannot read {path.name}: {exc}", source) from None
    if z.shape[0] > MAX_NODES_PER_SIDE or z.shape[1] > MAX_NODES_PER_SIDE:
        raise _fail(f"{path.name} has {z.shape[0]} x {z.shape[1]} nodes; at most {MAX_NODES_PER_SIDE} per side", source)
    return {"grid": {"origin": [origin[0] - t.offset[0], origin[1] - t.offset[1]],
                     "spacing": [float(step[0]), float(step[1])],
                     "heights": (z - t.elevation_offset).tolist()}}

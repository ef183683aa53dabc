"""Solid bodies, as fluid regions (their lattice sites filled) and as walls in the fluid (rows
of boundary particles inside their surface): an obstacle box, a sphere or disc, a cylinder, a 2D
polygon and the solid a closed triangle mesh bounds."""
from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .geometry import (
    box_face,
    check_whole_spacings,
    inside_box,
    lattice,
    nearest_face,
    origin_lattice,
    reflection,
    side_names,
)

if TYPE_CHECKING:
    import trimesh


class SolidBody(abc.ABC):
    """A solid: as a fluid region its lattice sites are filled with fluid; as a wall (an obstacle
    in the fluid) its ``layers`` rows of boundary particles lie inside it, on the lattice, within
    ``layers`` spacings below its closed surface, mirrored through their nearest surface point.

    The rows are lattice sites rather than shells parallel to the surface: the fluid around the
    solid sits on the same lattice (boxes whose corners are whole multiples of dx), so fluid and
    wall particles start a whole spacing apart, none closer, each owning a cell of dx^D (the
    walls' mass rho0 dx^D is exact) and a kernel sum over fluid and rows together sees an
    unbroken lattice. The price is a surface stepped by up to a spacing, which the mirror images
    (taken through the true surface) and the kernel's width smooth over."""

    @abc.abstractmethod
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper): the box the solid lies in."""

    @abc.abstractmethod
    def inside(self, points: np.ndarray) -> np.ndarray:
        """Which points lie inside the solid."""

    @abc.abstractmethod
    def nearest(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(depth, closest point, outward unit normal there) of points inside the solid, on the
        part of its surface that carries a wall (a face left open has no rows under it)."""

    def fill(self, dx: float) -> np.ndarray:
        """The sites of the origin lattice (``origin_lattice``) inside the solid: a fluid region."""
        points = origin_lattice(*self.bounds(), dx)
        return np.ascontiguousarray(points[self.inside(points)])

    def _row_sites(self, spacing: float, layers: int, first_row: str) -> tuple[np.ndarray, float]:
        """(candidate sites of the rows, the depth they end at). A curved surface has no lattice
        row on it, so ``"on_boundary"`` takes the same sites as ``"half_spacing"``: the first row
        is the sites within a spacing below the surface."""
        return self.fill(spacing), layers * spacing

    def particles(self, spacing: float, layers: int, first_row: str) -> np.ndarray:
        """The rows: the candidate sites less deep than ``layers`` spacings below the closed surface."""
        points, reach = self._row_sites(spacing, layers, first_row)
        return np.ascontiguousarray(points[self.nearest(points)[0] < reach])

    def mirror(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(images, linear parts of the mirror maps): each point reflected through its nearest
        point on the closed surface, out into the fluid, across the tangent plane there."""
        _, closest, normal = self.nearest(points)
        return reflection(points, closest, normal)

    def behind(self, points: np.ndarray, thickness: float) -> np.ndarray:
        """Points inside the solid (at any depth)."""
        return self.inside(points)

    def encloses(self, points: np.ndarray) -> None:
        return None

    def sites(self, dx: float, layers: int) -> float:
        """An upper bound of the particle count: the lattice of the whole bounding box."""
        lower, upper = self.bounds()
        return float(np.prod((upper - lower) / dx + 1))


@dataclass(frozen=True)
class ObstacleWall(SolidBody):
    """A solid box [lower, upper] in the fluid (an obstacle): the walls fill it from its faces
    inwards, leaving the faces in ``open_sides`` without a wall (one standing on a floor). Its
    rows continue the lattice anchored at its lower corner."""

    lower: np.ndarray
    upper: np.ndarray
    open_sides: tuple[str, ...] = ()

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.lower, self.upper

    def inside(self, points: np.ndarray) -> np.ndarray:
        return inside_box(points, self.lower, self.upper)

    def nearest(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """At the nearest closed face: for a point inside a box its nearest surface point is its
        projection on that face."""
        faces = [box_face(points, axis, level, outward)
                 for axis, sides in enumerate(side_names(len(self.lower)))
                 for side, level, outward in zip(sides, (self.lower[axis], self.upper[axis]), (-1.0, 1.0))
                 if side not in self.open_sides]
        return nearest_face(faces)

    def _row_sites(self, spacing: float, layers: int, first_row: str) -> tuple[np.ndarray, float]:
        """The lattice inside the box: cell centres, the first row half a spacing inside
        (``"half_spacing"``), or nodes, the first row on the faces (``"on_boundary"``; the sides
        must be whole multiples of the spacing)."""
        if first_row == "half_spacing":
            return lattice(self.lower, self.upper, spacing), layers * spacing
        check_whole_spacings(self.lower, self.upper, spacing)
        return lattice(self.lower - 0.5 * spacing, self.upper + 0.5 * spacing, spacing), (layers - 0.5) * spacing


def _unit(vectors: np.ndarray, fallback: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lengths, unit vectors) of the rows of ``vectors``; ``fallback`` for a zero vector."""
    length = np.sqrt((vectors**2).sum(axis=1))
    unit = np.where(length[:, None] > 0.0, vectors / np.where(length > 0.0, length, 1.0)[:, None], fallback)
    return length, unit


@dataclass(frozen=True)
class Sphere(SolidBody):
    """A ball (3D) or a disc (2D) of ``radius`` about ``centre``."""

    centre: np.ndarray
    radius: float

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.centre - self.radius, self.centre + self.radius

    def inside(self, points: np.ndarray) -> np.ndarray:
        return ((points - self.centre) ** 2).sum(axis=1) < self.radius**2

    def nearest(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Along the radius through the point (the centre itself: straight up)."""
        distance, normal = _unit(points - self.centre, np.eye(len(self.centre))[-1])
        return self.radius - distance, self.centre + self.radius * normal, normal


@dataclass(frozen=True)
class Cylinder(SolidBody):
    """A circular cylinder (3D) of ``radius`` and ``length`` along the coordinate ``axis``
    (0, 1, 2), centred on ``centre``, with flat end caps; a cap named in ``open_sides`` (the
    lower or upper side along the axis, e.g. ``bottom`` of one standing on a floor) has no wall."""

    centre: np.ndarray
    radius: float
    length: float
    axis: int
    open_sides: tuple[str, ...] = ()

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        half = np.full(3, self.radius)
        half[self.axis] = 0.5 * self.length
        return self.centre - half, self.centre + half

    def _radial(self, points: np.ndarray) -> np.ndarray:
        """The points' offsets from the axis, perpendicular to it."""
        offset = points - self.centre
        offset[:, self.axis] = 0.0
        return offset

    def inside(self, points: np.ndarray) -> np.ndarray:
        along = np.abs(points[:, self.axis] - self.centre[self.axis])
        return (along < 0.5 * self.length) & ((self._radial(points) ** 2).sum(axis=1) < self.radius**2)

    def nearest(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """At the mantle (radially; from the axis itself, towards the next coordinate axis) or at
        a closed cap, whichever is nearer."""
        distance, normal = _unit(self._radial(points), np.eye(3)[(self.axis + 1) % 3])
        mantle = (self.radius - distance, points + (self.radius - distance)[:, None] * normal, normal)
        ends = (self.centre[self.axis] - 0.5 * self.length, self.centre[self.axis] + 0.5 * self.length)
        caps = [box_face(points, self.axis, level, outward)
                for side, level, outward in zip(side_names(3)[self.axis], ends, (-1.0, 1.0))
                if side not in self.open_sides]
        return nearest_face([mantle, *caps])


@dataclass(frozen=True, eq=False)
class Polygon(SolidBody):
    """A 2D solid bounded by a closed polygon (the last vertex joins the first), e.g. a sea wall
    with its crest, a rubble-mound breakwater's outline or a dike. Points are inside by the parity
    of the crossings of a ray along +x (Shimrat 1962, Algorithm 112); the nearest surface point is
    the nearest point of the nearest edge. Near a vertex sharper than a right angle (a slope's
    toe) the mirror image of a row can cross the other edge back into the solid."""

    vertices: np.ndarray

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.vertices.min(axis=0), self.vertices.max(axis=0)

    def _edges(self) -> tuple[np.ndarray, np.ndarray]:
        return self.vertices, np.roll(self.vertices, -1, axis=0)

    def inside(self, points: np.ndarray) -> np.ndarray:
        inside = np.zeros(len(points), dtype=bool)
        x, y = points[:, 0], points[:, 1]
        for a, b in zip(*self._edges(), strict=True):
            straddles = (a[1] > y) != (b[1] > y)
            with np.errstate(divide="ignore", invalid="ignore"):
                crossing = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            inside ^= straddles & (x < crossing)
        return inside

    def nearest(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The nearest point over the edges; the normal points from the point to it (outwards
        for a point inside), the edge's own where the point lies on the surface."""
        best = np.full(len(points), np.inf)
        closest = np.zeros_like(points)
        for a, b in zip(*self._edges(), strict=True):
            edge = b - a
            along = np.clip((points - a) @ edge / (edge @ edge), 0.0, 1.0)
            foot = a + along[:, None] * edge
            distance = np.sqrt(((foot - points) ** 2).sum(axis=1))
            nearer = distance < best
            best[nearer], closest[nearer] = distance[nearer], foot[nearer]
        outward = self._outward_normal_near(closest)
        return best, closest, _unit(closest - points, outward)[1]

    def _outward_normal_near(self, closest: np.ndarray) -> np.ndarray:
        """The outward normal of the edge each surface point lies on (for points on the surface)."""
        a, b = self._edges()
        area = 0.5 * np.sum(a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1])  # > 0: anticlockwise
        edge = b - a
        normals = np.stack([edge[:, 1], -edge[:, 0]], axis=1) * np.sign(area)
        normals /= np.sqrt((normals**2).sum(axis=1))[:, None]
        offset = closest[:, None] - a[None]
        to_edge = np.abs(edge[None, :, 0] * offset[..., 1] - edge[None, :, 1] * offset[..., 0]) / np.sqrt((edge**2).sum(axis=1))
        return normals[np.argmin(to_edge, axis=1)]


def _ragged(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(owner, rank) of the items of groups of ``counts`` items each, laid end to end."""
    owner = np.repeat(np.arange(len(counts)), counts)
    return owner, np.arange(len(owner)) - np.repeat(np.cumsum(counts) - counts, counts)


def _triangles_over(corners: np.ndarray, columns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Candidate (triangle, column) pairs: each triangle (corners (F, 3, 2) in x, y) with the
    columns (C, 2) in the cells its bounding box covers, of a grid of about four columns a cell."""
    lower, upper = columns.min(axis=0), columns.max(axis=0)
    cells = max(1, int(np.sqrt(len(columns) / 4.0)))
    size = np.where(upper > lower, (upper - lower) / cells, 1.0)

    def cell(xy: np.ndarray) -> np.ndarray:
        return np.clip(np.floor((xy - lower) / size).astype(np.int64), 0, cells - 1)

    column_cell = cell(columns) @ np.array([cells, 1])
    order = np.argsort(column_cell, kind="stable")
    per_cell = np.bincount(column_cell, minlength=cells * cells)
    first = np.cumsum(per_cell) - per_cell
    tri_lower, tri_upper = corners.min(axis=1), corners.max(axis=1)
    overlapping = np.flatnonzero(np.all((tri_upper >= lower) & (tri_lower <= upper), axis=1))
    low, high = cell(tri_lower[overlapping]), cell(tri_upper[overlapping])
    width = high - low + 1
    tri, rank = _ragged(width[:, 0] * width[:, 1])
    covered = (low[tri, 0] + rank // width[tri, 1]) * cells + low[tri, 1] + rank % width[tri, 1]
    pair, within = _ragged(per_cell[covered])
    return overlapping[tri[pair]], order[first[covered[pair]] + within]


def mesh_inside(vertices: np.ndarray, faces: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Which points lie inside a closed triangle mesh: the parity of the triangles the ray from
    each point up along z crosses. The crossings are found per column (the points' distinct x, y:
    a lattice's sites share theirs), then counted above each point. A column through an edge or a
    vertex in projection is decided as if moved by an infinitesimal (1, eps) in x, y (simulation
    of simplicity), each edge evaluated once, in one orientation, for both its triangles: exactly
    one of two triangles meeting over a column counts it, so no column's parity is lost."""
    columns, column_of = np.unique(points[:, :2], axis=0, return_inverse=True)
    column_of = column_of.ravel()
    tri, col = _triangles_over(vertices[faces][:, :, :2], columns)
    q = columns[col]
    signs, weights = [], []
    for k in range(3):  # edge k runs from corner k to corner k + 1 and faces corner k + 2
        u, v = faces[tri, k], faces[tri, (k + 1) % 3]
        a, b = vertices[np.minimum(u, v), :2], vertices[np.maximum(u, v), :2]
        w = (b[:, 0] - a[:, 0]) * (q[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (q[:, 0] - a[:, 0])
        tie = np.where(b[:, 1] != a[:, 1], a[:, 1] - b[:, 1], b[:, 0] - a[:, 0])  # d w / d(x + eps y)
        direction = np.where(u < v, 1.0, -1.0)
        signs.append(np.sign(np.where(w != 0.0, w, tie)) * direction)
        weights.append(w * direction)
    over = (signs[0] == signs[1]) & (signs[1] == signs[2]) & (signs[0] != 0.0)
    heights = vertices[faces[tri[over]], 2]  # (M, 3)
    w = np.stack(weights, axis=1)[over]  # barycentric weights of corners 2, 0, 1
    crossing = (w * heights[:, [2, 0, 1]]).sum(axis=1) / w.sum(axis=1)
    crossing_column = col[over]
    # per point, the crossings in its column above it: sort crossings and points by (column, z)
    column = np.concatenate([crossing_column, column_of])
    z = np.concatenate([crossing, points[:, 2]])
    is_crossing = np.r_[np.ones(len(crossing), dtype=np.int64), np.zeros(len(points), dtype=np.int64)]
    order = np.lexsort((1 - is_crossing, z, column))
    counted = np.cumsum(is_crossing[order])
    column_start = np.searchsorted(column[order], column[order], side="left")
    up_to = counted - (counted - is_crossing[order])[column_start]
    above = np.bincount(crossing_column, minlength=len(columns))[column[order]] - up_to
    inside = np.empty(len(points), dtype=bool)
    is_point = order >= len(crossing)
    inside[order[is_point] - len(crossing)] = above[is_point] % 2 == 1
    return inside


@dataclass(frozen=True, eq=False)
class Surface(SolidBody):
    """The solid a closed triangle mesh (``load_surface``) bounds."""

    mesh: trimesh.Trimesh

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lower, upper = np.asarray(self.mesh.bounds, dtype=float)
        return lower, upper

    def inside(self, points: np.ndarray) -> np.ndarray:
        """``mesh_inside``, for the points in the bounding box."""
        inside = inside_box(points, *self.bounds())
        if inside.any():
            inside[inside] = mesh_inside(np.asarray(self.mesh.vertices), np.asarray(self.mesh.faces),
                                         points[inside])
        return inside

    def nearest(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The closest point on any triangle (trimesh's, through an r-tree of the triangles).
        Where the way there runs along the triangle's normal (its plane as near as the
        triangle, to 1e-4), that normal and the point's projection on the plane, exact (trimesh's
        point is good to about 1e-8 m); where it ends on an edge or a vertex, the normal along
        the way, so that a point behind a concave edge mirrors through the edge."""
        if len(points) == 0:
            return np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3))
        p = points
        closest, distance, triangle = self.mesh.nearest.on_surface(p)
        face = np.asarray(self.mesh.face_normals)[triangle]
        to_plane = ((np.asarray(self.mesh.triangles)[triangle, 0] - p) * face).sum(axis=1)
        along_normal = to_plane >= (1.0 - 1e-4) * distance
        depth = np.where(along_normal, to_plane, distance)
        closest = np.where(along_normal[:, None], p + to_plane[:, None] * face, closest)
        normal = np.where(along_normal[:, None], face, _unit(closest - p, face)[1])
        return depth, closest, normal

    def _row_sites(self, spacing: float, layers: int, first_row: str) -> tuple[np.ndarray, float]:
        """The sites inside, less those surely deeper than the rows: a point of a triangle lies
        within the triangle's longest edge of each of its corners, so a site that far beyond the
        rows from every vertex is deeper than them (the nearest-point query is costly inside)."""
        sites, reach = super()._row_sites(spacing, layers, first_row)
        to_vertex = self.mesh.kdtree.query(sites)[0] if len(sites) else np.zeros(0)
        return sites[to_vertex < reach + float(self.mesh.edges_unique_length.max())], reach

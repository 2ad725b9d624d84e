"""Rasterisation of GenCase shapes onto the node lattice (vectorised numpy).

GenCase is closed source; these are our rules, chosen to reproduce its documented behaviour and the particle
counts of the DualSPHysics examples. ε = TOL·dp everywhere (see :mod:`pysphys.geometry.lattice`).

*Inside.* Each closed shape has a membership test on node positions:

* box ``[p, p + size]`` (``<size>`` or ``<endpoint>``): ``p - ε <= u <= p + size + ε`` on every axis, where u
  is the node in the box frame (the inverse of the current transformation matrix). ``setboxlimitmode full``
  widens the box by dp/2 on each side, i.e. takes every node whose dp-cell overlaps the box.
* cylinder (axis p1 → p2, radius r): axial ``-ε <= t <= L + ε`` and radial ``ρ <= r + ε``. In 2-D an axis
  along y gives a disc.
* sphere: ``|x - c| <= r + ε``.
* prism, pyramid: the convex hull of the points (every facet plane within ε).
* beach: a profile polygon in the x-z plane (the points, closed by vertical drops to the lowest point's z and
  the floor between), extruded in y over the points' y span (the whole lattice in y when the points share
  one y). Points at two or more y (the 4 corners of a sloped plane) give the profile of their distinct
  (x, z) pairs, in order.

*Surface.* A surface node is an inside node with at least one lattice neighbour (±dp along x, y, z; x and z
in 2-D) outside the shape. For an axis-aligned box these are exactly the boundary node planes, so box *faces*
are: ``left`` the nodes whose distance to the box's −x plane is below dp − ε (the first node plane inside),
``right`` +x, ``front`` −y, ``back`` +y, ``bottom`` −z, ``top`` +z. In 2-D ``front``/``back`` select nothing.

*Draw modes* (``setdrawmode``): ``full`` inside nodes; ``solid`` inside minus surface; ``face`` surface;
``wire`` box edges (nodes on two faces), the surface for other shapes. ``drawbox`` uses its ``<boxfill>``.

*Masks* (``mask="1 | 3"``) omit surface nodes of the numbered parts: cylinder 1 the cover at the first
point, 2 the cover at the second, 3 the tube; beach 1 the floor, 2 the slope (profile), 3 the end under the
first point, 4 the end under the last point, 5 front (−y), 6 back (+y); prism 1 the base of the first half of
its points, 2 the other base, 2 + i the side from point i to point i + 1 (DualSPHysics' wave examples drop 1|2|3|6
to keep a 2-D beach's floor and slope); a masked prism draws its remaining faces only, in any draw mode (those
examples draw it in "full" mode and fill the water inside it). A surface node belongs to the part nearest to it.

*Layers* (``<layers vdp="a,b*,...">``): the shape is drawn once per offset o (in dp), grown outwards by o·dp
(inwards when negative); ``N*`` stands for every integer offset from 0 to N. Without ``<layers>`` offset 0.

*Planar shapes* (``drawtriangle``, ``drawquadri``, ``drawpolygon``): nodes with signed distance to the plane
in ``(-dp/2, dp/2]`` whose projection lies inside the polygon (or within ε of its edges): one node layer.
In face/wire mode only the outline (lines) is drawn.

*Lines* (``drawline``, ``drawlines``): a DDA line: one node per lattice plane crossed along the dominant
axis, the other coordinates rounded to the nearest node.
"""

from __future__ import annotations

import math

import numpy as np

from .lattice import TOL, Lattice
from .transform import apply, uniform_scale

FACES = ("left", "right", "front", "back", "bottom", "top")


def parse_layers(text: str | None) -> list[float]:
    """``"1,-1*,3*"`` → sorted unique offsets in dp: ``N*`` expands to 0..N (integers), others as given."""
    if text is None or str(text).strip() == "":
        return [0.0]
    out: set[float] = set()
    for tok in str(text).split(","):
        tok = tok.strip()
        if not tok:
            continue
        if tok.endswith("*"):
            n = float(tok[:-1])
            k = int(math.floor(abs(n) + 1e-9))
            sgn = 1 if n >= 0 else -1
            out.update(float(sgn * i) for i in range(k + 1))
        else:
            out.add(float(tok))
    return sorted(out) if out else [0.0]


# ------------------------------------------------------------------------------------------------------
# generic machinery
# ------------------------------------------------------------------------------------------------------
class Shape:
    """A closed shape: ``bbox() -> (lo, hi)`` world box and ``contains(pts) -> bool``."""

    def bbox(self) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def contains(self, pts: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def part(self, pts: np.ndarray, surf: np.ndarray, lat: Lattice) -> np.ndarray | None:
        """Part number (1-based) of each node (used by ``mask``); None if the shape has no parts."""
        return None


def surface_of(shape: Shape, pts: np.ndarray, inside: np.ndarray, lat: Lattice) -> np.ndarray:
    """Inside nodes with at least one lattice neighbour outside the shape."""
    allin = inside.copy()
    if not allin.any():
        return allin
    sub = pts[allin]
    keep = np.ones(len(sub), dtype=bool)
    for a in lat.axes:
        for s in (-1.0, 1.0):
            q = sub.copy()
            q[:, a] += s * lat.dp
            keep &= shape.contains(q)
    allin[allin] = keep
    return inside & ~allin


def select_nodes(shape: Shape, pts: np.ndarray, lat: Lattice, mode: str,
                 mask_parts: frozenset[int] = frozenset()) -> np.ndarray:
    """Nodes of ``pts`` selected by draw mode (full, solid, face, wire) and the parts ``mask`` omits."""
    inside = shape.contains(pts)
    if mode == "full" and not mask_parts:
        return inside
    surf = surface_of(shape, pts, inside, lat)
    if mask_parts:
        part = shape.part(pts, surf, lat)
        if part is not None:
            masked = surf & np.isin(part, list(mask_parts))
        else:
            masked = np.zeros_like(surf)
    else:
        masked = np.zeros_like(surf)
    if mode == "full":
        return inside & ~masked
    if mode == "solid":
        return inside & ~surf
    return surf & ~masked


def draw_shape(lat: Lattice, shape: Shape, code: int, mode: str = "full",
               mask_parts: frozenset[int] = frozenset(), selector=None) -> int:
    """Mark the selected nodes of a shape with ``code``; returns the number of nodes marked."""
    lo, hi = shape.bbox()
    m = 2.0 * lat.dp
    sl = lat.block(lo - m, hi + m)
    n = 0
    for sub in lat.chunks(sl):
        pts = lat.block_points(sub)
        if selector is not None:
            sel = selector(pts)
        else:
            sel = select_nodes(shape, pts, lat, mode, mask_parts)
        n += lat.mark(sub, sel, code)
    return n


# ------------------------------------------------------------------------------------------------------
# box
# ------------------------------------------------------------------------------------------------------
class Box(Shape):
    """Box ``[lo, hi]`` in the frame of the matrix ``m`` (world = m · local)."""

    def __init__(self, lo, hi, m: np.ndarray, dp: float, grow: float = 0.0):
        lo = np.asarray(lo, dtype=np.float64)
        hi = np.asarray(hi, dtype=np.float64)
        self.lo = np.minimum(lo, hi) - grow
        self.hi = np.maximum(lo, hi) + grow
        self.m = m
        self.minv = np.linalg.inv(m)
        k = uniform_scale(m) or 1.0
        self.dpl = dp / k
        self.epsl = TOL * dp / k

    def bbox(self):
        c = np.array([[x, y, z] for x in (self.lo[0], self.hi[0]) for y in (self.lo[1], self.hi[1])
                      for z in (self.lo[2], self.hi[2])])
        w = apply(self.m, c)
        return w.min(axis=0), w.max(axis=0)

    def distances(self, pts):
        """(n, 6) distances to the left, right, front, back, bottom, top planes (box frame units)."""
        u = apply(self.minv, pts)
        return np.stack([u[:, 0] - self.lo[0], self.hi[0] - u[:, 0], u[:, 1] - self.lo[1],
                         self.hi[1] - u[:, 1], u[:, 2] - self.lo[2], self.hi[2] - u[:, 2]], axis=1)

    def contains(self, pts):
        return np.all(self.distances(pts) >= -self.epsl, axis=1)

    def select_faces(self, pts, faces: set[str], is2d: bool, wire: bool = False) -> np.ndarray:
        d = self.distances(pts)
        inside = np.all(d >= -self.epsl, axis=1)
        near = d < self.dpl - self.epsl
        if is2d:
            near[:, 2] = False
            near[:, 3] = False
        if wire:            # edges: near the faces of two different axes
            axes_near = near[:, 0::2] | near[:, 1::2]
            return inside & (np.count_nonzero(axes_near, axis=1) >= 2)
        sel = np.zeros(len(pts), dtype=bool)
        for f in faces:
            sel |= near[:, FACES.index(f)]
        return inside & sel


def parse_boxfill(text: str) -> tuple[bool, set[str]]:
    """``solid`` → (True, {}); ``left | right`` → (False, {left, right}); ``all``; ``all^top``.

    Raises ValueError with the offending word.
    """
    t = (text or "").strip().lower()
    if t in ("", "solid"):
        return True, set()
    faces: set[str] = set()
    for tok in t.split("|"):
        tok = tok.strip()
        if not tok:
            continue
        if tok.startswith("all"):
            rest = tok[3:].replace(" ", "")
            base = set(FACES)
            for ex in [e for e in rest.split("^") if e]:
                if ex not in FACES:
                    raise ValueError(ex)
                base.discard(ex)
            faces |= base
        elif tok == "solid":
            return True, set()
        elif tok in FACES:
            faces.add(tok)
        else:
            raise ValueError(tok)
    return False, faces


def _aligned(m: np.ndarray) -> bool:
    """M maps axis-aligned boxes to axis-aligned boxes without permuting axes (translation + positive scale)."""
    lin = m[:3, :3]
    return bool(np.all(np.abs(lin - np.diag(np.diag(lin))) < 1e-14) and np.all(np.diag(lin) > 0))


def _draw_box_aligned(lat: Lattice, lo, hi, m: np.ndarray, code: int, solid: bool, faces: set[str],
                      wire: bool = False) -> int:
    """Separable fast path of :class:`Box` for a translation + positive-scale matrix (same rule).

    Per axis a, the 1-D node distances to the two box planes decide inside and near-face; the 3-D selection
    is their outer product, so no per-node coordinates are built.
    """
    s = np.diag(m[:3, :3])
    t = m[:3, 3]
    wlo = s * lo + t
    whi = s * hi + t
    sl = lat.block(wlo - 2 * lat.dp, whi + 2 * lat.dp)
    ins, nlo, nhi = [], [], []
    for a in range(3):
        x = lat.axis_coords(a, sl[a].start, sl[a].stop)
        u = (x - t[a]) / s[a]
        dl, dh = u - lo[a], hi[a] - u
        dpl, epsl = lat.dp / s[a], lat.eps / s[a]
        ins.append((dl >= -epsl) & (dh >= -epsl))
        skip = lat.is2d and a == 1
        nlo.append((dl < dpl - epsl) & (not skip))
        nhi.append((dh < dpl - epsl) & (not skip))
    shp = [(-1, 1, 1), (1, -1, 1), (1, 1, -1)]
    inside = ins[0].reshape(shp[0]) & ins[1].reshape(shp[1]) & ins[2].reshape(shp[2])
    if solid:
        sel = inside
    else:
        flags = []
        for a, (fl, fh) in enumerate(zip(("left", "front", "bottom"), ("right", "back", "top"))):
            f = np.zeros(len(ins[a]), dtype=bool)
            if wire:
                flags.append((nlo[a] | nhi[a]).astype(np.int8).reshape(shp[a]))
                continue
            if fl in faces:
                f |= nlo[a]
            if fh in faces:
                f |= nhi[a]
            flags.append(f.reshape(shp[a]))
        if wire:
            sel = inside & ((flags[0] + flags[1] + flags[2]) >= 2)
        else:
            sel = inside & (flags[0] | flags[1] | flags[2])
    return lat.mark(sl, np.broadcast_to(sel, lat.codes[sl].shape), code)


def draw_box(lat: Lattice, p, size, m: np.ndarray, code: int, boxfill: str = "solid",
             layers: list[float] = (0.0,), limitmode: str = "inner") -> int:
    """``<drawbox>``: mark a box (solid or faces) for each layer offset; returns nodes marked."""
    solid, faces = parse_boxfill(boxfill)
    p = np.asarray(p, dtype=np.float64)
    q = p + np.asarray(size, dtype=np.float64)
    n = 0
    extra = 0.5 * lat.dp - 2.0 * lat.eps if limitmode == "full" else 0.0
    if _aligned(m):
        k = uniform_scale(m) or 1.0
        for o in layers:
            g = (o * lat.dp + extra) / k
            lo, hi = np.minimum(p, q) - g, np.maximum(p, q) + g
            n += _draw_box_aligned(lat, lo, hi, m, code, solid, faces)
        return n
    for o in layers:
        k = uniform_scale(m) or 1.0
        box = Box(p, q, m, lat.dp, grow=(o * lat.dp + extra) / k)
        if solid:
            n += draw_shape(lat, box, code, selector=box.contains)
        else:
            n += draw_shape(lat, box, code, selector=lambda pts, b=box: b.select_faces(pts, faces, lat.is2d))
    return n


# ------------------------------------------------------------------------------------------------------
# cylinder, sphere
# ------------------------------------------------------------------------------------------------------
class Cylinder(Shape):
    """Cylinder of radius r along p1 → p2 (world coordinates); parts 1 cover at p1, 2 cover at p2, 3 tube."""

    def __init__(self, p1, p2, r: float, dp: float, grow: float = 0.0):
        self.p1 = np.asarray(p1, dtype=np.float64)
        self.p2 = np.asarray(p2, dtype=np.float64)
        ax = self.p2 - self.p1
        self.L = float(np.linalg.norm(ax))
        self.a = ax / self.L if self.L > 0 else np.array([0.0, 1.0, 0.0])
        self.r = float(r) + grow
        self.grow = grow
        self.dp = dp
        self.eps = TOL * dp

    def bbox(self):
        lo = np.minimum(self.p1, self.p2) - self.r - abs(self.grow)
        hi = np.maximum(self.p1, self.p2) + self.r + abs(self.grow)
        return lo, hi

    def _tr(self, pts):
        d = pts - self.p1
        t = d @ self.a
        rho2 = np.maximum(np.einsum("ij,ij->i", d, d) - t * t, 0.0)
        return t, rho2

    def contains(self, pts):
        t, rho2 = self._tr(pts)
        re = self.r + self.eps
        return (t >= -self.grow - self.eps) & (t <= self.L + self.grow + self.eps) & (rho2 <= re * re)

    def part(self, pts, surf, lat):
        t, _ = self._tr(pts)
        part = np.full(len(pts), 3, dtype=np.int8)
        part[t < -self.grow + self.dp - self.eps] = 1
        part[t > self.L + self.grow - self.dp + self.eps] = 2
        return part


class Sphere(Shape):
    def __init__(self, c, r: float, dp: float):
        self.c = np.asarray(c, dtype=np.float64)
        self.r = float(r)
        self.eps = TOL * dp

    def bbox(self):
        return self.c - self.r, self.c + self.r

    def contains(self, pts):
        d = pts - self.c
        re = self.r + self.eps
        return np.einsum("ij,ij->i", d, d) <= re * re


class ConvexHull(Shape):
    """Convex hull of points (``drawprism``, ``drawpyramid``): inside when every facet plane has the node
    on its inner side (within ε). In 2-D, a hull of points in the x-z plane is taken as a prism across y."""

    def __init__(self, pts, dp: float, is2d: bool = False):
        from scipy.spatial import ConvexHull as _Hull

        p = np.asarray(pts, dtype=np.float64)
        self.eps = TOL * dp
        self.lo, self.hi = p.min(axis=0), p.max(axis=0)
        self.flat_y = bool(np.ptp(p[:, 1]) == 0)
        if self.flat_y:
            h = _Hull(p[:, [0, 2]])
            self.eq = h.equations                   # (m, 3): a x + b z + c <= 0 inside
        else:
            h = _Hull(p)
            self.eq = h.equations                   # (m, 4)

    def bbox(self):
        return self.lo, self.hi

    def contains(self, pts):
        if self.flat_y:
            d = pts[:, [0, 2]] @ self.eq[:, :2].T + self.eq[:, 2]
            return np.all(d <= self.eps, axis=1)
        d = pts @ self.eq[:, :3].T + self.eq[:, 3]
        return np.all(d <= self.eps, axis=1)


class Prism(ConvexHull):
    """``drawprism`` of 2n points (the first n one base, the last n the other, point i above point i): the convex
    hull, with parts for ``mask``: 1 the first base, 2 the second, 2 + i the side through points i, i + 1 and their
    partners (i = 1..n). A surface node belongs to the face plane nearest to it."""

    def __init__(self, pts, dp: float, is2d: bool = False):
        super().__init__(pts, dp, is2d)
        p = np.asarray(pts, dtype=np.float64)
        m = len(p) // 2
        planes = [_plane_of(p[:m]), _plane_of(p[m:])]
        for i in range(m):
            j = (i + 1) % m
            planes.append(_plane_of(np.array([p[i], p[j], p[m + j], p[m + i]])))
        self.faces = planes                             # [(unit normal (3,), point (3,)) or None]

    def part(self, pts, surf, lat):
        d = np.full((len(pts), len(self.faces)), np.inf)
        for k, f in enumerate(self.faces):
            if f is not None:
                d[:, k] = np.abs((pts - f[1]) @ f[0])
        return (np.argmin(d, axis=1) + 1).astype(np.int16)


def _plane_of(q: np.ndarray):
    """(unit normal, point) of the best plane through points q (k, 3); None when they are collinear."""
    c = q.mean(axis=0)
    _, sv, vt = np.linalg.svd(q - c)
    if len(sv) < 2 or sv[1] <= 1e-12 * max(1.0, sv[0]):
        return None
    return vt[-1], c


# ------------------------------------------------------------------------------------------------------
# beach (extruded x-z profile)
# ------------------------------------------------------------------------------------------------------
def _point_in_polygon_2d(px, pz, poly: np.ndarray) -> np.ndarray:
    """Even-odd test of points (px, pz) against the closed polygon poly (m, 2)."""
    inside = np.zeros(len(px), dtype=bool)
    m = len(poly)
    for i in range(m):
        x1, z1 = poly[i]
        x2, z2 = poly[(i + 1) % m]
        if z1 == z2:
            continue
        cond = (z1 > pz) != (z2 > pz)
        xint = x1 + (pz - z1) * (x2 - x1) / (z2 - z1)
        inside ^= cond & (px < xint)
    return inside


def _dist_to_segments_2d(px, pz, poly: np.ndarray, closed: bool = True) -> np.ndarray:
    """(n, nseg) distances from points to the polygon's edges."""
    m = len(poly)
    nseg = m if closed else m - 1
    out = np.empty((len(px), nseg))
    for i in range(nseg):
        a = poly[i]
        b = poly[(i + 1) % m]
        ab = b - a
        L2 = float(ab @ ab)
        if L2 == 0:
            t = np.zeros(len(px))
        else:
            t = np.clip(((px - a[0]) * ab[0] + (pz - a[1]) * ab[1]) / L2, 0.0, 1.0)
        cx = a[0] + t * ab[0]
        cz = a[1] + t * ab[1]
        out[:, i] = np.hypot(px - cx, pz - cz)
    return out


class Beach(Shape):
    """Extruded x-z profile, solid down to its lowest point (unmasked ``<drawbeach>``).

    With ``direct`` (a masked ``<drawbeach>``) the polygon is the points in order, closed straight from the last
    back to the first, as GenCase's masked beaches are drawn (their faces only, see ``commands``): parts 1 the
    front (lowest y) and 2 the back (highest y) faces, 2 + i the side from point i to point i + 1 (i = 1..n, the
    last one the closing side). That numbering is the one every mask in DualSPHysics' files needs: ``1|2|5`` on
    the 14_DEM bowling alley's three points (slope and floor, not the closing diagonal), ``1|2|6`` on four-point
    wave beaches, ``1|2`` on CasePeriodicity's closed wall outlines (filled by ``fillvoidpoint`` afterwards)."""

    def __init__(self, pts_world: np.ndarray, ylo: float, yhi: float, dp: float, direct: bool = False):
        p = np.asarray(pts_world, dtype=np.float64)
        zmin = float(p[:, 2].min())
        prof = [(x, z) for x, z in p[:, [0, 2]]]
        if direct:
            self.poly = np.array(prof, dtype=np.float64)
            self.labels = (3 + np.arange(len(prof))).astype(np.int16)
        else:
            first, last = prof[0], prof[-1]
            poly = list(prof)
            labels = [4] * (len(prof) - 1)
            if last[1] != zmin:
                poly.append((last[0], zmin))
                labels.append(3)
            labels.append(1)
            if first[1] != zmin:
                poly.append((first[0], zmin))
                labels.append(2)
            self.poly = np.array(poly, dtype=np.float64)
            self.labels = np.array(labels[: len(self.poly)], dtype=np.int16)
        self.direct = direct
        self.ylo, self.yhi = float(ylo), float(yhi)
        self.eps = TOL * dp
        self.dp = dp

    def bbox(self):
        lo = np.array([self.poly[:, 0].min(), self.ylo, self.poly[:, 1].min()])
        hi = np.array([self.poly[:, 0].max(), self.yhi, self.poly[:, 1].max()])
        return lo, hi

    def contains(self, pts):
        px, pz = pts[:, 0], pts[:, 2]
        inside = _point_in_polygon_2d(px, pz, self.poly)
        near = _dist_to_segments_2d(px, pz, self.poly).min(axis=1) <= self.eps
        yok = (pts[:, 1] >= self.ylo - self.eps) & (pts[:, 1] <= self.yhi + self.eps)
        return (inside | near) & yok

    def faces_within(self, pts, mask: frozenset, is2d: bool) -> np.ndarray:
        """Nodes within dp/2 of a face not in ``mask`` (a masked beach's faces only, as a lattice rasterises a
        surface): the sides by their distance in x-z, the front/back faces (3-D) inside the polygon within dp/2
        of their y."""
        half = 0.5 * self.dp + self.eps
        px, pz = pts[:, 0], pts[:, 2]
        keep = ~np.isin(self.labels, list(mask))
        sel = np.zeros(len(pts), dtype=bool)
        if keep.any():
            d = _dist_to_segments_2d(px, pz, self.poly)
            sel = d[:, keep].min(axis=1) <= half
        sel &= (pts[:, 1] >= self.ylo - self.eps) & (pts[:, 1] <= self.yhi + self.eps)
        if not is2d:
            inside = _point_in_polygon_2d(px, pz, self.poly)
            for face, y in ((1, self.ylo), (2, self.yhi)):
                if face not in mask:
                    sel |= inside & (np.abs(pts[:, 1] - y) <= half)
        return sel

    def part(self, pts, surf, lat):
        d = _dist_to_segments_2d(pts[:, 0], pts[:, 2], self.poly)
        part = self.labels[np.argmin(d, axis=1)].copy()
        if not lat.is2d:
            front, back = (1, 2) if self.direct else (5, 6)
            part[pts[:, 1] < self.ylo + self.dp - self.eps] = front
            part[pts[:, 1] > self.yhi - self.dp + self.eps] = back
        return part


# ------------------------------------------------------------------------------------------------------
# planar polygons and lines
# ------------------------------------------------------------------------------------------------------
def draw_planar_polygon(lat: Lattice, verts: np.ndarray, code: int) -> int:
    """A filled planar polygon (world vertices (m, 3)): one node layer, signed distance in (-dp/2, dp/2]."""
    v = np.asarray(verts, dtype=np.float64)
    # Newell normal
    n = np.zeros(3)
    for i in range(len(v)):
        a, b = v[i], v[(i + 1) % len(v)]
        n += np.array([(a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]),
                       (a[0] - b[0]) * (a[1] + b[1])])
    nn = float(np.linalg.norm(n))
    if nn == 0.0:
        return draw_polyline(lat, v, code, closed=True)
    n /= nn
    e1 = v[1] - v[0] if np.linalg.norm(v[1] - v[0]) > 0 else np.cross(n, [1.0, 0, 0])
    e1 = e1 - (e1 @ n) * n
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    poly = np.stack([(v - v[0]) @ e1, (v - v[0]) @ e2], axis=1)
    eps = lat.eps
    half = 0.5 * lat.dp

    def selector(pts):
        d = (pts - v[0]) @ n
        ok = (d > -half + eps) & (d <= half + eps)
        if lat.is2d and abs(n[1]) > 1 - 1e-9:
            ok = np.abs(d) <= eps          # polygon in the 2-D plane: the plane itself
        out = np.zeros(len(pts), dtype=bool)
        if ok.any():
            q = pts[ok] - v[0]
            u, w = q @ e1, q @ e2
            ins = _point_in_polygon_2d(u, w, poly) | (_dist_to_segments_2d(u, w, poly).min(axis=1) <= eps)
            out[ok] = ins
        return out

    lo = v.min(axis=0) - half
    hi = v.max(axis=0) + half
    sl = lat.block(lo, hi)
    total = 0
    for sub in lat.chunks(sl):
        total += lat.mark(sub, selector(lat.block_points(sub)), code)
    return total


def line_nodes(lat: Lattice, p, q) -> np.ndarray:
    """Local indices (n, 3) of the DDA line p → q (nodes outside the lattice dropped)."""
    p = np.asarray(p, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    d = q - p
    axes = lat.axes
    dom = max(axes, key=lambda a: abs(d[a]))
    if abs(d[dom]) < lat.eps:
        idx = lat.nearest_index(p)
        return np.array([idx], dtype=np.int64) if idx is not None else np.zeros((0, 3), dtype=np.int64)
    lo, hi = (p[dom], q[dom]) if d[dom] > 0 else (q[dom], p[dom])
    g0 = math.ceil((lo - lat.pointref[dom]) / lat.dp - TOL)
    g1 = math.floor((hi - lat.pointref[dom]) / lat.dp + TOL)
    if g1 < g0:
        return np.zeros((0, 3), dtype=np.int64)
    g = np.arange(g0, g1 + 1)
    xd = lat.pointref[dom] + g * lat.dp
    t = (xd - p[dom]) / d[dom]
    pts = p[None, :] + t[:, None] * d[None, :]
    idx = np.empty((len(g), 3), dtype=np.int64)
    for a in range(3):
        if lat.is2d and a == 1:
            idx[:, a] = 0
        elif a == dom:
            idx[:, a] = g - lat.i0[a]
        else:
            idx[:, a] = np.rint((pts[:, a] - lat.pointref[a]) / lat.dp).astype(np.int64) - lat.i0[a]
    ok = np.all((idx >= 0) & (idx < np.array(lat.shape)), axis=1)
    return idx[ok]


def draw_polyline(lat: Lattice, pts, code: int, closed: bool = False) -> int:
    """``drawline``/``drawlines``: DDA segments through consecutive points."""
    pts = np.asarray(pts, dtype=np.float64)
    segs = list(zip(pts[:-1], pts[1:]))
    if closed and len(pts) > 2:
        segs.append((pts[-1], pts[0]))
    idx = [line_nodes(lat, a, b) for a, b in segs]
    if not idx:
        return 0
    allidx = np.unique(np.concatenate(idx), axis=0)
    lat.mark_indices(allidx, code)
    return len(allidx)


def draw_points(lat: Lattice, pts, code: int) -> int:
    """``drawpoint``/``drawpoints``: the node nearest to each point."""
    n = 0
    for p in np.atleast_2d(np.asarray(pts, dtype=np.float64)):
        idx = lat.nearest_index(p)
        if idx is not None:
            lat.mark_indices(np.array([idx], dtype=np.int64), code)
            n += 1
    return n

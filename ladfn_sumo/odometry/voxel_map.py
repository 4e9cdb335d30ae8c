"""A local map of LOAM feature points for scan-to-map registration, in compiled code.

At most one point per voxel of ``voxel`` metres (what is mapped stays put). Each point
carries the geometry of its neighbourhood, the ``neighbours`` nearest map points within
``radius``: a plane normal (plane map) or a line direction (edge map), and whether that
neighbourhood is a plane or a line at all. The geometry is fitted when a registration
first pairs a feature with the point and again once the fit is ``max_age`` sweeps old,
so no sweep refits the whole map (what made the old backend's slow sweeps).

Storage: cells of ``radius`` metres in an open-addressing hash table, each holding its
points inline (at most 4 x 4 x 4 voxels, a 64-bit occupancy mask), so a neighbourhood
search reads a few contiguous blocks. Map point ids are cell * 64 + place in the cell.
Everything runs sequentially in a fixed order: the same input gives the same bits.
"""

from __future__ import annotations

import os

import numba
import numpy as np
from numba import njit, prange

if "NUMBA_THREADING_LAYER" not in os.environ:  # OpenMP first: no probe of an older TBB, and its warning
    numba.config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]

EMPTY = -1  # a free hash-table entry; cell keys are non-negative
UNKNOWN, VALID, INVALID = 0, 1, 2  # state of a point's geometry
PER_CELL = 64  # 4 x 4 x 4 voxels
_OFFSET = 1 << 20  # 21 bits per axis: +-10^6 cells each way
# The 27 cells around a cell, by distance: itself, 6 faces, 12 edges, 8 corners.
_AROUND = np.array(sorted(((x, y, z) for x in (-1, 0, 1) for y in (-1, 0, 1) for z in (-1, 0, 1)),
                          key=lambda d: abs(d[0]) + abs(d[1]) + abs(d[2])), dtype=np.int64)


def use_threads(threads: int) -> None:
    """Threads for the pairing (0: every core). Pairs do not depend on it; a process
    that shares the cores with others (a sweep's worker) should take its share."""
    numba.set_num_threads(min(threads or os.cpu_count() or 1, numba.config.NUMBA_NUM_THREADS))


class VoxelMap:
    def __init__(self, voxel: float, radius: float, neighbours: int, lines: bool, dominance: float,
                 max_age: int, capacity: int = 1024, ground: bool = False) -> None:
        if radius > 4 * voxel + 1e-9:
            raise ValueError(f"the neighbourhood radius ({radius} m) may be at most 4 map voxels ({4 * voxel} m)")
        self.voxel, self.cell, self.neighbours = voxel, radius, neighbours
        self.lines, self.dominance, self.max_age = lines, dominance, max_age
        self.ground = ground  # near-level surfaces: a line-like neighbourhood still gives a normal
        self.cells = 0  # cell slots ever used; a cropped cell's slot is reused
        self._allocate(capacity)

    def _allocate(self, capacity: int) -> None:
        self.origin = np.zeros((capacity, 3))  # corner of each cell
        self.count = np.zeros(capacity, dtype=np.int64)  # points in each cell
        self.occupied = np.zeros(capacity, dtype=np.uint64)  # voxel occupancy bits
        # float32: 0.1 mm at 2 km from the start, and half the memory of a mostly empty layout
        self.points = np.zeros((capacity, PER_CELL, 3), dtype=np.float32)
        self.axis = np.zeros((capacity, PER_CELL, 3), dtype=np.float32)  # unit normal (planes) or direction (lines)
        self.state = np.zeros((capacity, PER_CELL), dtype=np.int8)
        self.stamp = np.zeros((capacity, PER_CELL), dtype=np.int32)  # sweep of the fit
        self.keys = np.full(capacity, EMPTY, dtype=np.int64)  # hash key of each cell (EMPTY: free slot)
        self.free = np.zeros(capacity, dtype=np.int64)
        self.free_count = 0
        self._index()

    def _index(self) -> None:
        table = 1 << int(np.ceil(np.log2(4 * len(self.count))))  # load <= 1/4: short probes
        self.table_keys = np.full(table, EMPTY, dtype=np.int64)
        self.table_cell = np.full(table, EMPTY, dtype=np.int64)
        _reindex(self.keys, self.cells, self.table_keys, self.table_cell)

    def __len__(self) -> int:
        return int(self.count[: self.cells].sum())

    @property
    def ready(self) -> bool:
        return len(self) >= 10

    def flat_points(self) -> np.ndarray:
        """(cells * 64, 3): indexable by map point id."""
        return self.points.reshape(-1, 3)

    def flat_axis(self) -> np.ndarray:
        return self.axis.reshape(-1, 3)

    def add(self, points: np.ndarray) -> None:
        """Add points where their voxel holds none yet."""
        points = np.ascontiguousarray(points, dtype=np.float64)
        while True:
            self.cells, self.free_count, done = _insert(
                points, self.cells, self.free, self.free_count, self.voxel, self.cell, self.keys, self.origin,
                self.count, self.occupied, self.points, self.state, self.table_keys, self.table_cell)
            if done:
                return
            self._resize(2 * len(self.count))  # out of cells: what is not added yet is added next round

    def _resize(self, capacity: int) -> None:
        old = {name: getattr(self, name)[: self.cells] for name in
               ("origin", "count", "occupied", "points", "axis", "state", "stamp", "keys")}
        free, free_count = self.free[: self.free_count].copy(), self.free_count
        self._allocate(capacity)
        for name, values in old.items():
            getattr(self, name)[: len(values)] = values
        self.free[:free_count], self.free_count = free, free_count
        self._index()

    def crop(self, centre: np.ndarray, radius: float) -> None:
        """Forget the cells whose centre is farther than ``radius`` from ``centre``; their
        slots are reused, nothing is copied."""
        middle = self.origin[: self.cells] + 0.5 * self.cell
        far = np.flatnonzero((self.keys[: self.cells] != EMPTY) & (np.linalg.norm(middle - centre, axis=1) >= radius))
        if not len(far):
            return
        self.keys[far], self.count[far], self.occupied[far] = EMPTY, 0, 0
        self.free[self.free_count: self.free_count + len(far)] = far
        self.free_count += len(far)
        self._index()

    def pair(self, query: np.ndarray, reach: float, sweep: int) -> np.ndarray:
        """For each query point the id of the map point it pairs with (-1: none): the
        nearest within ``reach`` whose neighbourhood is a plane (plane map), or the nearest
        if its neighbourhood is a line (edge map), its fit brought up to date first."""
        out = np.full(len(query), EMPTY, dtype=np.int64)
        _pair(np.ascontiguousarray(query, dtype=np.float64), reach, sweep, self.cell, self.neighbours, self.lines,
              self.ground, self.dominance, self.max_age, self.origin, self.count, self.points, self.axis, self.state,
              self.stamp, self.table_keys, self.table_cell, out)
        return out


# ---------------------------------------------------------------------------------------
# The hash table of cells


@njit(cache=True, inline="always")
def _cell_key(ix, iy, iz):
    return ((ix + _OFFSET) << 42) | ((iy + _OFFSET) << 21) | (iz + _OFFSET)


@njit(cache=True, inline="always")
def _find(keys, key):
    """Entry of ``key`` in an open-addressing table, or the free entry where it would go."""
    mask = np.uint64(len(keys) - 1)
    h = np.uint64(key)
    h = (h ^ (h >> np.uint64(31))) * np.uint64(0x9E3779B97F4A7C15)
    i = np.int64((h ^ (h >> np.uint64(29))) & mask)
    while keys[i] != EMPTY and keys[i] != key:
        i = (i + 1) & np.int64(mask)
    return i


@njit(cache=True, inline="always")
def _lookup(table_keys, table_cell, ix, iy, iz):
    """The cell at integer coordinates (ix, iy, iz), or -1."""
    i = _find(table_keys, _cell_key(ix, iy, iz))
    return table_cell[i] if table_keys[i] != EMPTY else EMPTY


@njit(cache=True)
def _reindex(keys, cells, table_keys, table_cell):
    for c in range(cells):
        if keys[c] == EMPTY:
            continue
        i = _find(table_keys, keys[c])
        table_keys[i] = keys[c]
        table_cell[i] = c


@njit(cache=True)
def _insert(new, cells, free, free_count, voxel, size, keys, origin, count, occupied, points, state, table_keys,
            table_cell):
    """Add each point whose voxel is free, a new cell in a freed slot first. Returns the
    slots used, the freed slots left and False when the cell arrays filled up first (what
    was added stays; adding again skips it)."""
    per_axis = np.int64(np.ceil(size / voxel - 1e-9))
    for k in range(len(new)):
        p = new[k]
        ix, iy, iz = np.int64(np.floor(p[0] / size)), np.int64(np.floor(p[1] / size)), np.int64(np.floor(p[2] / size))
        key = _cell_key(ix, iy, iz)
        i = _find(table_keys, key)
        if table_keys[i] == EMPTY:
            if free_count > 0:
                free_count -= 1
                slot = free[free_count]
            elif cells < len(count):
                slot = cells
                cells += 1
            else:
                return cells, free_count, False
            table_keys[i], table_cell[i] = key, slot
            keys[slot] = key
            origin[slot, 0], origin[slot, 1], origin[slot, 2] = ix * size, iy * size, iz * size
            count[slot], occupied[slot] = 0, np.uint64(0)
        c = table_cell[i]
        vx = min(np.int64((p[0] - origin[c, 0]) / voxel), per_axis - 1)
        vy = min(np.int64((p[1] - origin[c, 1]) / voxel), per_axis - 1)
        vz = min(np.int64((p[2] - origin[c, 2]) / voxel), per_axis - 1)
        bit = np.uint64(1) << np.uint64((vx * 4 + vy) * 4 + vz)
        if occupied[c] & bit:
            continue
        occupied[c] |= bit
        points[c, count[c]] = p
        state[c, count[c]] = UNKNOWN
        count[c] += 1
    return cells, free_count, True


# ---------------------------------------------------------------------------------------
# Search and geometry


@njit(cache=True, inline="always")
def _axis_gap(x, low, size):
    return low - x if x < low else (x - low - size if x > low + size else 0.0)


@njit(cache=True, inline="always")
def _box_distance2(q, origin, size):
    """Squared distance from q to the cell with corner ``origin``."""
    return (_axis_gap(q[0], origin[0], size) ** 2 + _axis_gap(q[1], origin[1], size) ** 2
            + _axis_gap(q[2], origin[2], size) ** 2)


@njit(cache=True)
def _nearest(q, reach, size, lines, origin, count, points, state, table_keys, table_cell):
    """Id of the nearest usable map point within ``reach`` of q (-1: none). Planes skip
    points whose neighbourhood is known not to be a plane; lines take the nearest point.
    Cells farther than the best distance so far are not read."""
    best, best_d2 = EMPTY, reach * reach
    qx, qy, qz = q[0], q[1], q[2]
    ix, iy, iz = np.int64(np.floor(q[0] / size)), np.int64(np.floor(q[1] / size)), np.int64(np.floor(q[2] / size))
    steps = np.int64(np.ceil(reach / size))
    for ring in range(steps + 1):  # the query's own cell first, then outwards
        for dx in range(-ring, ring + 1):
            for dy in range(-ring, ring + 1):
                for dz in range(-ring, ring + 1):
                    if max(abs(dx), abs(dy), abs(dz)) != ring:
                        continue
                    gap2 = (_axis_gap(qx, (ix + dx) * size, size) ** 2 + _axis_gap(qy, (iy + dy) * size, size) ** 2
                            + _axis_gap(qz, (iz + dz) * size, size) ** 2)
                    if gap2 >= best_d2:  # before the hash lookup
                        continue
                    c = _lookup(table_keys, table_cell, ix + dx, iy + dy, iz + dz)
                    if c == EMPTY:
                        continue
                    for j in range(count[c]):
                        if not lines and state[c, j] == INVALID:
                            continue
                        d2 = (points[c, j, 0] - qx) ** 2 + (points[c, j, 1] - qy) ** 2 + (points[c, j, 2] - qz) ** 2
                        if d2 < best_d2:
                            best, best_d2 = c * PER_CELL + j, d2
    return best


@njit(cache=True)
def _fit(c0, j0, size, neighbours, lines, ground, dominance, origin, count, points, table_keys, table_cell, scratch,
         out):
    """Fit map point (c0, j0)'s neighbourhood, its ``neighbours`` nearest map points within
    one cell size: writes the line direction (the covariance's largest eigenvector) or the
    plane normal (its smallest) to ``out`` and returns VALID when the neighbourhood is a line
    (largest eigenvalue over ``dominance`` times the middle) or a plane (middle eigenvalue at
    least 5 % of the largest: a plane, not a line of ring points), else INVALID."""
    best_d2, best, cov, values, vectors = scratch
    q = points[c0, j0]
    qx, qy, qz = q[0], q[1], q[2]
    r2 = size * size
    found = 0
    ix, iy, iz = np.int64(np.floor(qx / size)), np.int64(np.floor(qy / size)), np.int64(np.floor(qz / size))
    for n in range(27):  # the point's own cell first: its nearest bound the other cells
        c = _lookup(table_keys, table_cell, ix + _AROUND[n, 0], iy + _AROUND[n, 1], iz + _AROUND[n, 2])
        bound = r2 if found < neighbours else min(r2, best_d2[neighbours - 1])
        if c == EMPTY or _box_distance2(q, origin[c], size) > bound:
            continue
        for j in range(count[c]):
            d2 = (points[c, j, 0] - qx) ** 2 + (points[c, j, 1] - qy) ** 2 + (points[c, j, 2] - qz) ** 2
            if d2 > r2 or (found == neighbours and d2 >= best_d2[neighbours - 1]):
                continue
            k = min(found, neighbours - 1)  # insertion into the sorted nearest
            while k > 0 and best_d2[k - 1] > d2:
                best_d2[k] = best_d2[k - 1]
                best[k, 0], best[k, 1], best[k, 2] = best[k - 1, 0], best[k - 1, 1], best[k - 1, 2]
                k -= 1
            best_d2[k] = d2
            best[k, 0], best[k, 1], best[k, 2] = points[c, j, 0], points[c, j, 1], points[c, j, 2]
            found = min(found + 1, neighbours)
    if found < 5:
        return INVALID
    mx, my, mz = 0.0, 0.0, 0.0
    for k in range(found):
        mx += best[k, 0]
        my += best[k, 1]
        mz += best[k, 2]
    mx, my, mz = mx / found, my / found, mz / found
    cov[:] = 0.0
    for k in range(found):
        dx, dy, dz = best[k, 0] - mx, best[k, 1] - my, best[k, 2] - mz
        cov[0, 0] += dx * dx
        cov[0, 1] += dx * dy
        cov[0, 2] += dx * dz
        cov[1, 1] += dy * dy
        cov[1, 2] += dy * dz
        cov[2, 2] += dz * dz
    cov[1, 0], cov[2, 0], cov[2, 1] = cov[0, 1], cov[0, 2], cov[1, 2]
    _jacobi3(cov, values, vectors)
    low = 0 if values[0] <= values[1] and values[0] <= values[2] else (1 if values[1] <= values[2] else 2)
    high = 0 if values[0] > values[1] and values[0] > values[2] else (1 if values[1] > values[2] else 2)
    if low == high:  # all equal
        high = (low + 1) % 3
    middle = 3 - low - high
    pick = high if lines else low
    out[0], out[1], out[2] = vectors[0, pick], vectors[1, pick], vectors[2, pick]
    if lines:
        return VALID if values[high] > dominance * values[middle] else INVALID
    if values[middle] > dominance * values[high]:
        return VALID
    if not ground:
        return INVALID
    # Ground seen as a line (a ring's arc, a band of them): its normal is the vertical
    # made perpendicular to the line, as the ground layer holds near-level surfaces only.
    dx, dy, dz = vectors[0, high], vectors[1, high], vectors[2, high]
    if abs(dz) > 0.2:  # a line rising more than ~11 degrees is no ground
        return INVALID
    nx, ny, nz = -dz * dx, -dz * dy, 1.0 - dz * dz
    length = np.sqrt(nx * nx + ny * ny + nz * nz)
    out[0], out[1], out[2] = nx / length, ny / length, nz / length
    return VALID


@njit(cache=True, parallel=True)
def _pair(query, reach, sweep, size, neighbours, lines, ground, dominance, max_age, origin, count, points, axis,
          state, stamp, table_keys, table_cell, out):
    """Pair each query in three phases, each of which reads only what the phases before
    it wrote, so that the result does not depend on the number of threads: the nearest
    candidates; the fits of the candidates that need one (each fitted once); the verdict.
    A plane query whose candidate turned out not to be a plane looks again (at most 4 times)."""
    todo = np.arange(len(query))
    candidate = np.full(len(query), EMPTY, dtype=np.int64)
    for _ in range(4):
        for t in prange(len(todo)):
            k = todo[t]
            candidate[k] = _nearest(query[k], reach, size, lines, origin, count, points, state, table_keys, table_cell)
        need = np.zeros(len(todo), dtype=np.int64)
        n = 0
        for t in range(len(todo)):
            m = candidate[todo[t]]
            if m != EMPTY and (state.flat[m] == UNKNOWN or sweep - stamp.flat[m] >= max_age):
                need[n] = m
                n += 1
        fits = np.unique(need[:n])
        for u in prange(len(fits)):
            c, j = fits[u] // PER_CELL, fits[u] % PER_CELL
            scratch = (np.empty(neighbours), np.empty((neighbours, 3)), np.empty((3, 3)), np.empty(3), np.empty((3, 3)))
            state[c, j] = _fit(c, j, size, neighbours, lines, ground, dominance, origin, count, points, table_keys,
                               table_cell, scratch, axis[c, j])
            stamp[c, j] = sweep
        again = np.zeros(len(todo), dtype=np.int64)
        n = 0
        for t in range(len(todo)):
            k = todo[t]
            m = candidate[k]
            if m == EMPTY:
                continue
            if state.flat[m] == VALID:
                out[k] = m
            elif not lines:
                again[n] = k
                n += 1
        if n == 0:
            break
        todo = again[:n]


@njit(cache=True)
def _jacobi3(a, values, vectors):
    """Eigenvalues and eigenvectors (columns, in the order of ``values``, unsorted) of a
    symmetric 3x3 matrix by cyclic Jacobi rotations, in place (``a`` is destroyed): a
    fraction of a microsecond, no LAPACK call and no allocation per point."""
    for i in range(3):
        for j in range(3):
            vectors[i, j] = 1.0 if i == j else 0.0
    for _ in range(20):
        off = a[0, 1] ** 2 + a[0, 2] ** 2 + a[1, 2] ** 2
        if off <= 1e-24 * (a[0, 0] ** 2 + a[1, 1] ** 2 + a[2, 2] ** 2):
            break
        for r in range(3):  # the pairs (0, 1), (0, 2), (1, 2)
            p = 0 if r < 2 else 1
            q = 1 if r == 0 else 2
            if a[p, q] == 0.0:
                continue
            theta = (a[q, q] - a[p, p]) / (2.0 * a[p, q])
            t = 1.0 / (abs(theta) + np.sqrt(theta * theta + 1.0))
            if theta < 0.0:
                t = -t
            c = 1.0 / np.sqrt(t * t + 1.0)
            s = t * c
            for k in range(3):  # a <- J^T a J: columns p, q, then rows p, q; vectors <- vectors J
                akp, akq = a[k, p], a[k, q]
                a[k, p], a[k, q] = c * akp - s * akq, s * akp + c * akq
            for k in range(3):
                apk, aqk = a[p, k], a[q, k]
                a[p, k], a[q, k] = c * apk - s * aqk, s * apk + c * aqk
            for k in range(3):
                vkp, vkq = vectors[k, p], vectors[k, q]
                vectors[k, p], vectors[k, q] = c * vkp - s * vkq, s * vkp + c * vkq
    values[0], values[1], values[2] = a[0, 0], a[1, 1], a[2, 2]


def eigh3(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ascending eigenvalues and their eigenvectors (columns) of a symmetric 3x3 matrix."""
    values, vectors = np.empty(3), np.empty((3, 3))
    _jacobi3(np.array(matrix, dtype=np.float64), values, vectors)
    order = np.argsort(values)
    return values[order], vectors[:, order]

"""A dependency-free reader of isubd's stencil files (docs/stencil-format.md): one file,
numpy only, for pipelines that load exported tables without isubd itself.

    import isubd_stencils
    table = isubd_stencils.read("table.isst")   # every version; every check the C++ reader makes
    refined = table.apply(points)               # (numControlVertices, d) -> (refined, d)
    uv = table.apply_uv(uv_values)              # the "uv" channel, when the file has one
    table.faces, table.channels["uv"].face_values, table.metadata

Any malformed file raises StencilFileError (a ValueError) with a one-line reason; nothing
else is raised for any input. The checksums are computed in pure Python (FNV-1a is
sequential): about 10 MB/s, fine for tables of a few million weights; read(path,
verify_checksums=False) skips them for larger ones.
"""

import json

import numpy as np

__all__ = ["StencilFileError", "Table", "Channel", "StencilFile", "read", "parse"]

MAGIC = b"ISUBDST\0"
HEADER_SIZE = 64
DOUBLE_WEIGHTS, HAS_FACES, FACTORIZED, CONTROL_STENCILS = 1, 2, 4, 8
KNOWN_FLAGS = DOUBLE_WEIGHTS | HAS_FACES | FACTORIZED | CONTROL_STENCILS


class StencilFileError(ValueError):
    """A file that is not a valid isubd stencil file; the message says why, in one line."""


def fnv1a64(data):
    h = 14695981039346656037
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def fnv1a32(data):
    h = 2166136261
    for b in data:
        h = ((h ^ b) * 16777619) & 0xFFFFFFFF
    return h


class _Cursor:
    """Reads little-endian fields from the payload, refusing any read past its end."""

    def __init__(self, data, start):
        self.data, self.at = data, start

    def left(self):
        return len(self.data) - self.at

    def need(self, size, what):
        if size > self.left():
            raise StencilFileError(f"truncated {what}")

    def u32(self, what):
        self.need(4, what)
        v = int.from_bytes(self.data[self.at:self.at + 4], "little")
        self.at += 4
        return v

    def u64(self, what):
        self.need(8, what)
        v = int.from_bytes(self.data[self.at:self.at + 8], "little")
        self.at += 8
        return v

    def array(self, dtype, count, what):
        dtype = np.dtype(dtype).newbyteorder("<")
        self.need(count * dtype.itemsize, what)
        a = np.frombuffer(self.data, dtype=dtype, count=count, offset=self.at)
        self.at += count * dtype.itemsize
        return a.astype(dtype.newbyteorder("="), copy=True)

    def bytes(self, count, what):
        self.need(count, what)
        b = bytes(self.data[self.at:self.at + count])
        self.at += count
        return b


class Table:
    """A stencil table: refined values as weighted sums of control values (factorized) or
    of control values and earlier stencils (cascading, evaluated in stencil order)."""

    def __init__(self, flags, num_control, levels, sizes, offsets, indices, weights):
        self.flags = flags
        self.num_control = num_control
        self.levels = levels              # [(level, begin, end)], consecutive
        self.sizes, self.offsets = sizes, offsets
        self.indices, self.weights = indices, weights

    @property
    def num_stencils(self):
        return len(self.sizes)

    @property
    def factorized(self):
        return bool(self.flags & FACTORIZED)

    @property
    def last_level(self):
        """(begin, end) of the last level range: the refined values faces index."""
        return (self.levels[-1][1], self.levels[-1][2]) if self.levels else (0, 0)

    def evaluate(self, control):
        """Every stencil applied to control (numControl, d) float: (numStencils, d)."""
        control = np.asarray(control, dtype=np.float64)
        if control.ndim == 1:
            control = control[:, None]
        if control.ndim != 2 or control.shape[0] != self.num_control:
            raise ValueError(f"control values must be ({self.num_control}, d), not "
                             f"{control.shape}")
        d, n = control.shape[1], self.num_stencils
        rows = np.repeat(np.arange(n), self.sizes)
        w = self.weights.astype(np.float64)
        if self.factorized:
            src = control[self.indices]
            return np.stack([np.bincount(rows, weights=w * src[:, k], minlength=n)
                             for k in range(d)], axis=1)
        # Cascading: level by level over [control | stencils so far]; a level whose stencils
        # read stencils of the same level is evaluated one stencil at a time.
        values = np.zeros((self.num_control + n, d))
        values[:self.num_control] = control
        for _, begin, end in self.levels:
            if end == begin:
                continue
            lo, hi = self.offsets[begin], self.offsets[end - 1] + self.sizes[end - 1]
            idx = self.indices[lo:hi]
            if idx.size and idx.max() >= self.num_control + begin:
                for s in range(begin, end):
                    a, b = self.offsets[s], self.offsets[s] + self.sizes[s]
                    values[self.num_control + s] = w[a:b] @ values[self.indices[a:b]]
                continue
            r = rows[lo:hi] - begin
            src = values[idx]
            for k in range(d):
                values[self.num_control + begin:self.num_control + end, k] = np.bincount(
                    r, weights=w[lo:hi] * src[:, k], minlength=end - begin)
        return values[self.num_control:]

    def apply(self, control):
        """The refined values: the last level's, (last level size, d)."""
        begin, end = self.last_level
        return self.evaluate(control)[begin:end]


class Channel(Table):
    """A face-varying channel: its table over the channel's control values, and the value of
    each corner of each refined face."""

    def __init__(self, name, face_values, *table):
        super().__init__(*table)
        self.name, self.face_values = name, face_values


class StencilFile(Table):
    """The vertex table, its metadata, the refined faces and the channels."""

    def __init__(self, version, metadata, faces, channels, *table):
        super().__init__(*table)
        self.version, self.metadata, self.faces, self.channels = version, metadata, faces, \
            channels

    def apply_uv(self, values, name="uv"):
        """The channel's table applied to its control values (e.g. (u, 2) texture
        coordinates): the last level's values, which face_values index."""
        if name not in self.channels:
            raise ValueError(f"the file has no channel {name!r}")
        return self.channels[name].apply(values)


def _table(cursor, flags, num_control, num_stencils, num_weights, num_levels, what):
    """Sections 2 to 6 with their checks, each count checked against the bytes left before
    anything is allocated."""
    weight_size = 8 if flags & DOUBLE_WEIGHTS else 4
    need = 12 * num_levels + 8 * num_stencils + (4 + weight_size) * num_weights
    if need > cursor.left():
        raise StencilFileError(f"{what}counts exceed the file ({need} bytes needed, "
                               f"{cursor.left()} left)")
    levels = cursor.array(np.uint32, 3 * num_levels, what + "level ranges").reshape(-1, 3)
    at = 0
    for k, (_, begin, end) in enumerate(levels):
        if begin != at or end < begin:
            raise StencilFileError(f"{what}level range {k} is not consecutive")
        at = int(end)
    if at != num_stencils:
        raise StencilFileError(f"{what}level ranges cover {at} of {num_stencils} stencils")
    sizes = cursor.array(np.uint32, num_stencils, what + "sizes").astype(np.int64)
    offsets = cursor.array(np.uint32, num_stencils, what + "offsets").astype(np.int64)
    running = np.concatenate(([0], np.cumsum(sizes)[:-1])) if num_stencils else sizes
    bad = np.nonzero(offsets != running)[0]
    if bad.size:
        raise StencilFileError(f"{what}stencil {int(bad[0])} has a bad offset")
    if int(sizes.sum()) != num_weights:
        raise StencilFileError(f"{what}sizes add up to {int(sizes.sum())}, not {num_weights}")
    indices = cursor.array(np.uint32, num_weights, what + "indices").astype(np.int64)
    stencil = np.repeat(np.arange(num_stencils), sizes)
    limit = num_control if flags & FACTORIZED else num_control + stencil
    bad = np.nonzero(indices >= limit)[0]
    if bad.size:
        raise StencilFileError(f"{what}stencil {int(stencil[bad[0]])} has index "
                               f"{int(indices[bad[0]])} out of range")
    weights = cursor.array(np.float64 if weight_size == 8 else np.float32, num_weights,
                           what + "weights")
    if not np.isfinite(weights).all():
        raise StencilFileError(f"{what}a weight is not finite")
    levels = [tuple(int(x) for x in r) for r in levels]
    return (flags, num_control, levels, sizes, offsets, indices, weights)


def parse(data, verify_checksums=True):
    """A StencilFile from the bytes of a file."""
    data = memoryview(bytes(data))
    if len(data) < HEADER_SIZE:
        raise StencilFileError(f"{len(data)} bytes: shorter than the 64-byte header")
    if bytes(data[:8]) != MAGIC:
        raise StencilFileError("bad magic: not an isubd stencil file")
    h = _Cursor(data, 8)
    version = h.u32("header")
    if h.u32("header") != 0x01020304:
        raise StencilFileError("bad byte-order mark")
    flags = h.u32("header")
    header_size = h.u32("header")
    payload_size = h.u64("header")
    payload_checksum = h.u64("header")
    num_control, num_stencils = h.u32("header"), h.u32("header")
    num_weights, num_levels = h.u64("header"), h.u32("header")
    header_checksum = h.u32("header")
    if verify_checksums and fnv1a32(data[:60]) != header_checksum:
        raise StencilFileError("header checksum mismatch")
    if version not in (1, 2):
        raise StencilFileError(f"version {version} is not supported (1 and 2 are)")
    if header_size != HEADER_SIZE:
        raise StencilFileError(f"header size {header_size}, not 64")
    if flags & ~KNOWN_FLAGS:
        raise StencilFileError(f"unknown flags {flags:#x}")
    if len(data) != HEADER_SIZE + payload_size:
        raise StencilFileError(f"{len(data)} bytes, but the header says "
                               f"{HEADER_SIZE + payload_size}")
    if verify_checksums and fnv1a64(data[HEADER_SIZE:]) != payload_checksum:
        raise StencilFileError("payload checksum mismatch")
    c = _Cursor(data, HEADER_SIZE)
    length = c.u32("metadata")
    try:
        metadata = json.loads(c.bytes(length, "metadata").decode("utf-8")) if length else {}
    except (UnicodeDecodeError, json.JSONDecodeError):
        raise StencilFileError("metadata is not UTF-8 JSON") from None
    table = _table(c, flags, num_control, num_stencils, num_weights, num_levels, "")
    begin, end = table[2][-1][1:] if table[2] else (0, 0)
    faces = np.zeros((0, 4), np.int64)
    if flags & HAS_FACES:
        num_faces = c.u32("faces")
        faces = c.array(np.uint32, 4 * num_faces, "faces").astype(np.int64).reshape(-1, 4)
        if faces.size and faces.max() >= end - begin:
            raise StencilFileError("a face vertex lies outside the last level")
    channels = {}
    if version >= 2:
        count = c.u32("channels")
        if 24 * count > c.left():
            raise StencilFileError(f"{count} channels exceed the file")
        for k in range(count):
            name_length = c.u32(f"channel {k}")
            name = c.bytes(name_length, f"channel {k} name").decode("utf-8", "replace")
            what = f"channel {k} ('{name}'): "
            if not name or name in channels:
                raise StencilFileError(f"{what}an empty or repeated name")
            values = c.u32(what + "counts")
            ns, nw, nl = c.u32(what + "counts"), c.u64(what + "counts"), c.u32(what + "counts")
            t = _table(c, flags, values, ns, nw, nl, what)
            vb, ve = t[2][-1][1:] if t[2] else (0, 0)
            face_values = np.zeros((0, 4), np.int64)
            if flags & HAS_FACES:
                face_values = c.array(np.uint32, faces.size, what + "face values").astype(
                    np.int64).reshape(-1, 4)
                if face_values.size and face_values.max() >= ve - vb:
                    raise StencilFileError(f"{what}a face value lies outside the last level")
            channels[name] = Channel(name, face_values, *t)
    if c.left():
        raise StencilFileError(f"{c.left()} bytes left over")
    return StencilFile(version, metadata, faces, channels, *table)


def read(path, verify_checksums=True):
    """The stencil file at path; StencilFileError (naming the path) if it is not one."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise StencilFileError(f"{path}: cannot open file ({e.strerror})") from None
    try:
        return parse(data, verify_checksums)
    except StencilFileError as e:
        raise StencilFileError(f"{path}: {e}") from None

"""isubd: interpolatory subdivision as OpenSubdiv stencil tables, from Python.

Meshes are numpy arrays as the Python geometry libraries take them: ``V`` an (n, 3) float
array, ``F`` an (m, k) integer array, a list of lists (mixed polygons) or ``(counts,
indices)`` as in ``Far::TopologyDescriptor``. Refined meshes are quads.

    >>> import isubd, numpy as np
    >>> V, F = isubd.refine(V, F, isubd.Kobbelt(), levels=2)
    >>> table = isubd.stencils(F, isubd.Kobbelt(), levels=2)
    >>> table.matrix @ V          # scipy.sparse: refined x control
    >>> table.apply(frames)       # (frames, n, 3) float32: every core, the GIL released

docs/python.md has the whole API and a worked example.
"""

import fractions
import json
import numbers
import os

import numpy as np

from . import _isubd

__all__ = ["Kobbelt", "Lagrange", "refine", "stencils", "load", "StencilTable", "LimitTable",
           "Refined", "mask", "analyze"]


def _rational(value, name):
    """A tension as the library parses it: int, Fraction, or a string "p/q" / decimal."""
    if isinstance(value, bool):
        raise ValueError(f"{name}: {value!r} is not a number")
    if isinstance(value, fractions.Fraction):
        return f"{value.numerator}/{value.denominator}"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        if not np.isfinite(value):
            raise ValueError(f"{name}: {value!r} is not finite")
        # The exact binary value, as a fraction: floats are not rounded to decimals.
        f = fractions.Fraction(float(value))
        return f"{f.numerator}/{f.denominator}"
    if isinstance(value, str):
        return value
    raise ValueError(f"{name}: {value!r} is not a number")


def _count(value, name):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer, not {value!r}")
    return int(value)


def _name(value, name):
    """A name the library parses (tools/names.h: it refuses one it does not know)."""
    if not isinstance(value, str):
        raise ValueError(f"{name} must be a string, not {value!r}")
    return value


def _pair(value, name):
    if isinstance(value, (tuple, list)):
        if len(value) != 2:
            raise ValueError(f"{name} must be one integer or two, not {value!r}")
        return f"{_count(value[0], name)}x{_count(value[1], name)}"
    return str(_count(value, name))


class _Scheme:
    """A surface scheme as a value; its parameters are checked by the library when it is
    made (ValueError with the library's one-line reason)."""

    def _check(self):
        _call(_isubd.check_scheme, self._options())

    def _options(self):
        raise NotImplementedError

    def __eq__(self, other):
        return type(self) is type(other) and self._options() == other._options()

    def __hash__(self):
        return hash(repr(self))


class Kobbelt(_Scheme):
    """Kobbelt's interpolatory scheme for quad meshes of any topology (omega: the 4-point
    tension, 1 by default; weights (-omega, 8 + omega, 8 + omega, -omega) / 16)."""

    def __init__(self, omega=1):
        self.omega = omega
        self._omega = _rational(omega, "omega")
        self._check()

    def _options(self):
        return {"scheme": "kobbelt", "arity": "2", "points": "4", "tensions": [],
                "tensions_v": [], "ends": "paper", "omega": self._omega}

    def __repr__(self):
        return f"isubd.Kobbelt(omega={self.omega!r})"


class Lagrange(_Scheme):
    """The (2N+4)-point n-ary interpolatory schemes and their tensor products.

    arity: n, or (n, m) for the two directions; points: 2N+4, or a pair; tensions: A_s for
    s = 1 .. n-1 (ints, Fractions, floats taken exactly, or "p/q" strings; "A:B" gives
    node N+2 as well), None for the Lagrange tensions; tensions_v: the second direction's;
    ends: 'paper' or 'polynomial' (the rules at open ends)."""

    def __init__(self, arity=2, points=4, tensions=None, tensions_v=None, ends="paper"):
        self.arity, self.points = arity, points
        self.tensions, self.tensions_v, self.ends = tensions, tensions_v, ends
        self._arity = _pair(arity, "arity")
        self._points = _pair(points, "points")
        self._tensions = [_rational(t, "tensions") for t in (tensions or [])]
        self._tensions_v = [_rational(t, "tensions_v") for t in (tensions_v or [])]
        _name(ends, "ends")
        self._check()

    def _options(self):
        return {"scheme": "lagrange", "arity": self._arity, "points": self._points,
                "tensions": self._tensions, "tensions_v": self._tensions_v,
                "ends": self.ends, "omega": "1"}

    def __repr__(self):
        return (f"isubd.Lagrange(arity={self.arity!r}, points={self.points!r}, "
                f"tensions={self.tensions!r}, tensions_v={self.tensions_v!r}, "
                f"ends={self.ends!r})")


def _library_message(e):
    """The library's messages name the CLI's options; Python names its arguments."""
    text = str(e)
    for flag, name in (("--levels", "levels"), ("--tension-v", "tensions_v"),
                       ("--tension", "tensions"), ("--omega", "omega"), ("--arity", "arity"),
                       ("--points", "points"), ("--ends", "ends"), ("--split", "split"),
                       ("--fvar-linear", "fvar_linear"), ("--memory-limit", "memory_limit_gib"),
                       ("--scheme", "scheme"), ("--max-steps", "max_steps"),
                       ("--valence", "valences"), ("--order", "order"),
                       ("--vertex-parameter", "vertex_parameter"),
                       ("--scan-tension", "scan_tension")):
        text = text.replace(flag, name)
    return text


def _call(function, *args):
    try:
        return function(*args)
    except ValueError as e:
        raise ValueError(_library_message(e)) from None
    except MemoryError as e:
        raise MemoryError(_library_message(e)) from None


def _int_array(value, name, ndim=None, columns=None):
    a = np.asarray(value)
    if a.size == 0:
        a = a.astype(np.int32).reshape((0,) if ndim != 2 else (0, columns or 0))
    if a.dtype.kind not in "iu":
        raise ValueError(f"{name} must hold integers, not {a.dtype}")
    if ndim is not None and a.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, not of shape {a.shape}")
    if columns is not None and a.shape[1] != columns:
        raise ValueError(f"{name} must have {columns} columns, not shape {a.shape}")
    if a.size and (a.min() < np.iinfo(np.int32).min or a.max() > np.iinfo(np.int32).max):
        raise ValueError(f"{name} holds an index beyond 32 bits")
    return np.ascontiguousarray(a, dtype=np.int32)


def _float_array(value, name, columns):
    a = np.asarray(value)
    if a.dtype.kind not in "fiu" or a.dtype == np.bool_:
        raise ValueError(f"{name} must hold numbers, not {a.dtype}")
    if a.ndim != 2 or a.shape[1] != columns:
        raise ValueError(f"{name} must be an (n, {columns}) array, not of shape {a.shape}")
    a = np.ascontiguousarray(a, dtype=np.float64)
    if not np.isfinite(a).all():
        row = int(np.argwhere(~np.isfinite(a))[0][0])
        raise ValueError(f"{name} row {row} is not finite")
    return a


def _faces(F):
    """(counts, indices) int32 from an (m, k) array, a list of lists or (counts, indices)."""
    if isinstance(F, tuple) and len(F) == 2:
        counts = _int_array(F[0], "F counts", ndim=1)
        indices = _int_array(F[1], "F indices", ndim=1)
        return counts, indices
    if isinstance(F, np.ndarray):
        a = _int_array(F, "F", ndim=2)
        return np.full(a.shape[0], a.shape[1], dtype=np.int32), a.reshape(-1)
    if isinstance(F, (list, tuple)):
        faces = [list(f) if isinstance(f, (list, tuple, np.ndarray)) else None for f in F]
        for i, f in enumerate(faces):
            if f is None:
                raise ValueError(f"F[{i}] is not a list of vertex indices")
        counts = np.array([len(f) for f in faces], dtype=np.int64)
        flat = [v for f in faces for v in f]
        indices = _int_array(np.array(flat, dtype=object).astype(np.int64) if flat else [],
                             "F", ndim=1)
        return _int_array(counts, "F counts", ndim=1), indices
    raise ValueError("F must be an (m, k) integer array, a list of faces or (counts, indices)")


def _mesh(V, F, creases, corners, holes, uv):
    counts, indices = _faces(F)
    points = _float_array(V, "V", 3)
    if creases is None:
        pairs, sharp = np.zeros((0, 2), np.int32), np.zeros(0)
    else:
        if not (isinstance(creases, tuple) and len(creases) == 2):
            raise ValueError("creases must be (pairs, sharpness): an (k, 2) array of vertex "
                             "pairs and k sharpness values (or one for all)")
        pairs = _int_array(creases[0], "crease pairs", ndim=2, columns=2)
        sharp = np.broadcast_to(np.asarray(creases[1], dtype=np.float64), (len(pairs),)).copy()
    if corners is None:
        cv, cs = np.zeros(0, np.int32), np.zeros(0)
    else:
        if not (isinstance(corners, tuple) and len(corners) == 2):
            raise ValueError("corners must be (vertices, sharpness)")
        cv = _int_array(corners[0], "corner vertices", ndim=1)
        cs = np.broadcast_to(np.asarray(corners[1], dtype=np.float64), (len(cv),)).copy()
    for name, s in (("crease sharpness", sharp), ("corner sharpness", cs)):
        if s.size and np.isnan(s).any():
            raise ValueError(f"{name} holds NaN")
    h = np.zeros(0, np.int32) if holes is None else _int_array(holes, "holes", ndim=1)
    if uv is None:
        uvv, uvi = np.zeros((0, 2)), np.zeros(0, np.int32)
    else:
        if not (isinstance(uv, tuple) and len(uv) == 2):
            raise ValueError("uv must be (values, indices): (u, 2) values and one index per "
                             "face corner, laid out as F")
        uvv = _float_array(uv[0], "uv values", 2)
        # Laid out as F (an (m, k) array, lists, (counts, indices)), or flat: one per corner.
        flat = isinstance(uv[1], np.ndarray) and uv[1].ndim == 1
        uvi = _int_array(uv[1], "uv indices", ndim=1) if flat else _faces(uv[1])[1]
    return _isubd._Mesh(points, counts, indices, pairs, sharp, cv, cs, h, uvv, uvi)


def _scheme(scheme):
    if not isinstance(scheme, _Scheme):
        raise ValueError(f"scheme must be isubd.Kobbelt(...) or isubd.Lagrange(...), not "
                         f"{scheme!r}")
    return scheme._options()


def _job(levels, fvar_linear, split, memory_limit_gib):
    levels = _count(levels, "levels")
    _name(fvar_linear, "fvar_linear")
    _name(split, "split")
    limit = 0.0 if memory_limit_gib is None else float(memory_limit_gib)
    if memory_limit_gib is not None and not (limit > 0 and np.isfinite(limit)):
        raise ValueError(f"memory_limit_gib must be a number > 0, not {memory_limit_gib!r}")
    return levels, limit


class Refined(tuple):
    """isubd.refine's result: unpacks as (V, F); .uv, .uv_indices, .normals, .warnings."""

    def __new__(cls, result):
        self = super().__new__(cls, (result["V"], result["F"]))
        self.V, self.F = result["V"], result["F"]
        self.uv = result.get("uv")
        self.uv_indices = result.get("uv_indices")
        self.normals = result.get("normals")
        self.warnings = list(result["warnings"])
        return self


def refine(V, F, scheme, levels, creases=None, corners=None, holes=None, uv=None,
           fvar_linear="none", normals=False, split="smooth", memory_limit_gib=None):
    """Refines a mesh directly (level by level, double precision), as `isubd refine`.

    Returns a Refined: V (N, 3) float64 and F (M, 4) int32 quads; with uv=(values, indices)
    also .uv (K, 2) and .uv_indices (M, 4); with normals=True .normals (N, 3), the limit
    surface's. creases=(pairs, sharpness), corners=(vertices, sharpness), holes: face
    indices. levels counts the split of non-quad faces as level 1, as OpenSubdiv does."""
    levels, limit = _job(levels, fvar_linear, split, memory_limit_gib)
    mesh = _mesh(V, F, creases, corners, holes, uv)
    return Refined(_call(_isubd.refine, mesh, _scheme(scheme), levels, fvar_linear, split,
                         bool(normals), limit))


def _apply(table, P):
    """A compiled table's apply in P's precision (float32 or float64)."""
    a = np.asarray(P)
    if a.dtype == np.float32:
        return _call(table.apply_float, np.ascontiguousarray(a))
    if a.dtype == np.float64:
        return _call(table.apply_double, np.ascontiguousarray(a))
    raise ValueError(f"values must be float32 or float64, not {a.dtype}")


class StencilTable:
    """A stencil table: refined values as weighted sums of control values.

    .matrix      scipy.sparse.csr_matrix, refined x control (float64 weights)
    .apply(P)    (n, d) or (frames, n, d) float32/float64 -> (.., refined, d)
    .faces       (M, 4) int32 quads over the refined vertices
    .uv          the face-varying (texture coordinate) table, or None
    .limit       the limit table (positions, du, dv), with stencils(..., limit=True)
    .save(path)  the binary stencil format (docs/stencil-format.md), read by isubd apply"""

    def __init__(self, table, owner, name="vertices"):
        self._table, self._owner, self._name = table, owner, name
        self._matrix = None

    @property
    def num_control(self):
        return self._table.num_control

    @property
    def num_stencils(self):
        return self._table.num_stencils

    @property
    def faces(self):
        return self._table.faces()

    @property
    def metadata(self):
        return json.loads(self._owner.metadata) if self._owner.metadata else {}

    @property
    def uv(self):
        if self._name != "vertices" or self._owner.uv is None:
            return None
        return StencilTable(self._owner.uv, self._owner, "uv")

    @property
    def limit(self):
        """The limit table (positions, du, dv) of the same vertices, when built with
        limit=True; else None."""
        if self._name != "vertices" or self._owner.limit is None:
            return None
        return LimitTable(self._owner.limit, self._owner)

    @property
    def warnings(self):
        return list(self._owner.warnings)

    @property
    def matrix(self):
        if self._matrix is None:
            self._matrix = _csr(_call(self._table.csr), (self.num_stencils, self.num_control))
        return self._matrix

    def apply(self, P):
        """The table applied to P: (n, d) or (frames, n, d), float32 or float64 (the result
        keeps it); taken without a copy when C-contiguous."""
        return _apply(self._table, P)

    def save(self, path, precision="float"):
        """Writes the table (and its uv channel) atomically; precision 'float' or 'double'."""
        _call(self._owner.save, os.fspath(path), precision)

    def __repr__(self):
        return (f"<isubd.StencilTable {self.num_stencils} stencils over {self.num_control} "
                f"control values, {len(self.faces)} faces>")


def _csr(arrays, shape):
    import scipy.sparse
    indptr, indices, data = arrays
    return scipy.sparse.csr_matrix((data, indices, indptr), shape=shape)


class LimitTable:
    """The limit surface at the refined vertices: positions (for an interpolatory scheme the
    refined points themselves) and the tangents du, dv, in the control mesh's parameter
    (docs/limit.md). Rows are the vertex table's.

    .apply(P)     -> (positions, du, dv), each shaped as StencilTable.apply's result
    .normals(P)   -> unit normals du x dv
    .matrices     -> (positions, du, dv) as scipy.sparse.csr_matrix"""

    def __init__(self, table, owner):
        self._table, self._owner, self._matrices = table, owner, None

    @property
    def num_stencils(self):
        return self._table.num_stencils

    @property
    def matrices(self):
        if self._matrices is None:
            shape = (self.num_stencils, self._owner.vertices.num_control)
            self._matrices = tuple(_csr(a, shape) for a in _call(self._table.csr))
        return self._matrices

    def apply(self, P):
        """(positions, du, dv) of P: (n, d) or (frames, n, d), float32 or float64."""
        return _apply(self._table, P)

    def normals(self, P):
        _, du, dv = self.apply(P)
        n = np.cross(du, dv)
        length = np.linalg.norm(n, axis=-1, keepdims=True)
        return np.divide(n, length, out=np.zeros_like(n), where=length > 0)


def stencils(F, scheme, levels, V=None, creases=None, corners=None, holes=None, uv=None,
             fvar_linear="none", split="smooth", limit=False, memory_limit_gib=None):
    """The last level's stencil table of a mesh's topology (factorized, over the control
    points), as `isubd stencils` builds it. V is optional: the table depends on the
    topology only (its metadata's topology hash ties it to it); without V the vertex count
    is the largest index in F plus one, so give V when some vertices are in no face. uv=(values, indices) adds
    the uv channel's table (.uv); limit=True the limit table (.limit: positions, du, dv)."""
    levels, limit_gib = _job(levels, fvar_linear, split, memory_limit_gib)
    if V is None:
        # The vertex count the faces name: give V when the mesh has vertices no face uses.
        indices = _faces(F)[1]
        V = np.zeros((int(indices.max()) + 1 if indices.size else 0, 3))
    mesh = _mesh(V, F, creases, corners, holes, uv)
    owner = _call(_isubd.stencils, mesh, _scheme(scheme), levels, fvar_linear, split,
                  bool(limit), limit_gib)
    return StencilTable(owner.vertices, owner)


def load(path):
    """A stencil table written by StencilTable.save or `isubd stencils`."""
    owner = _call(_isubd.load, os.fspath(path))
    return StencilTable(owner.vertices, owner)


def _fraction(text):
    return fractions.Fraction(text)


def mask(arity, points, tensions=None, vertex_parameter=0):
    """The exact rules of the (2N+4)-point n-ary scheme, as `isubd mask --format json`
    gives them, with weights, tensions and the vertex parameter as fractions.Fraction:
    arity, points, name, tensions, default_tension, vertex_parameter, rules (shift, nodes,
    weights), support, sum_rule, reproduction_degree."""
    arity, points = _count(arity, "arity"), _count(points, "points")
    t = [_rational(x, "tensions") for x in (tensions or [])]
    j = json.loads(_call(_isubd.mask_json, arity, points, t,
                         _rational(vertex_parameter, "vertex_parameter")))
    j["tensions"] = [_fraction(x) for x in j["tensions"]]
    j["vertex_parameter"] = _fraction(j["vertex_parameter"])
    for rule in j["rules"]:
        rule["weights"] = [_fraction(w) for w in rule["weights"]]
    j["support"] = tuple(j["support"])
    return j


def _fractions_in(report):
    """The analysis report's exact values (rational strings) as Fractions."""
    if "tensions" in report:
        report["tensions"] = [_fraction(x) for x in report["tensions"]]
    if "vertex_parameter" in report:
        report["vertex_parameter"] = _fraction(report["vertex_parameter"])
    continuity = report.get("continuity")
    if isinstance(continuity, dict) and "norm" in continuity:
        continuity["norm"] = _fraction(continuity["norm"])
    holder = report.get("holder")
    if isinstance(holder, dict) and "lambda_star_exact" in holder:
        holder["lambda_star_exact"] = _fraction(holder["lambda_star_exact"])
    for d in report.get("directions", []):
        _fractions_in(d)
    return report


def analyze(scheme=None, arity=None, points=None, tensions=None, vertex_parameter=None,
            scan_tension=False, order=None, max_steps=None, valences=None):
    """What `isubd analyze --format json` gives, as Python objects (exact values as
    Fractions, floating-point ones as floats; None for no bound):

      analyze(arity=3, points=4)                the curve scheme: sum rules, symbol, Dyn's
                                                test (exact), Hoelder bounds, eigenvalues
      analyze(isubd.Lagrange(arity=(2, 3)))     a tensor product, both directions
      analyze(isubd.Kobbelt(omega=1))           the spectra at valences 3..12 (valences=)
      analyze(arity=2, scan_tension=True)       the tension interval where C^order is proved

    arity (2), points (4) and tensions describe the curve scheme when no scheme is given.
    An argument the chosen analysis does not read (order= without scan_tension=, say) is
    refused with a ValueError naming it, as the CLI refuses its option.
    """
    if scheme is not None and (arity, points, tensions) != (None, None, None):
        raise ValueError("analyze: arity=, points= and tensions= describe the curve scheme "
                         "when no scheme is given; give them to the scheme instead "
                         "(isubd.Lagrange(arity=..., points=..., tensions=...))")
    read = [key for key, value in (("vertex-parameter", vertex_parameter),
                                   ("scan-tension", scan_tension or None), ("order", order),
                                   ("max-steps", max_steps), ("valence", valences),
                                   ("tension", tensions)) if value is not None]
    arity = 2 if arity is None else arity
    points = 4 if points is None else points
    vertex_parameter = 0 if vertex_parameter is None else vertex_parameter
    order = 1 if order is None else order
    max_steps = 24 if max_steps is None else max_steps
    if scheme is None:
        options = Lagrange(arity=arity, points=points, tensions=tensions)._options()
        given = False
    else:
        options, given = _scheme(scheme), True
        if isinstance(scheme, Lagrange) and not isinstance(scheme.arity, (tuple, list)) \
                and not isinstance(scheme.points, (tuple, list)) and not valences:
            given = False  # one arity and points: the curve scheme, as the CLI without --scheme
    v = [_count(k, "valences") for k in (valences or [])]
    text = _call(_isubd.analyze_json, options, given, _rational(vertex_parameter,
                                                                 "vertex_parameter"),
                 bool(scan_tension), _count(order, "order"), _count(max_steps, "max_steps"), v,
                 read)
    return _fractions_in(json.loads(text))

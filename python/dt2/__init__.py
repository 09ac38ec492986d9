"""dt2: discrete 2-tensor fields on triangulations (de Goes et al., SGP 2014), from Python.

numpy in, numpy out, over the C library libdt2 (ctypes).  Shapes and conventions of every
input and output: python/README.md.  In short: V (nv, 3) float64 positions, F (nf, 3) int
counter-clockwise triangles, edges numbered in lexicographic order of (v0, v1) with v0 < v1 and
oriented v0 -> v1 (Mesh.E), a 1-form an (ne,) float64 array of edge integrals, sparse matrices
scipy.sparse.csr_matrix.  Library errors raise dt2.Error (its subclasses by status) carrying the
library's message; library warnings are dt2.Dt2Warning.  Every library call releases the GIL.
"""
import ctypes as C
import threading

import numpy as np

from . import _lib
from ._lib import (Error, NoMemoryError, FileError, ParseError, MeshError, ArgumentError,
                   NumericError, NotPSDError, Dt2Warning, LIBRARY)

__all__ = ["Mesh", "one_form", "Tensor", "Covariant", "covariant_derivative", "lie_bracket",
           "mass1", "d0", "d1", "star0", "face_vectors", "cotan_laplacian", "hsigma", "hsigma_K", "hsigma_Kbar",
           "hsigma_mu", "delta_sigma", "hodge_eigs", "hodge_parts", "version", "Error",
           "NoMemoryError", "FileError", "ParseError", "MeshError", "ArgumentError",
           "NumericError", "NotPSDError", "Dt2Warning", "LIBRARY"]

_L = _lib.lib
VARIANTS = ("full", "mean", "oracle")


def version():
    """The linked library's version string, e.g. '0.1.0' (dt2_version())."""
    return _L.dt2_version().decode()


__version__ = version()


def _copy(ptr, shape, dtype):
    n = int(np.prod(shape))
    if n == 0:
        return np.zeros(shape, dtype)
    return np.ctypeslib.as_array(ptr, (n,)).astype(dtype, copy=True).reshape(shape)


class Mesh:
    """A triangle mesh with its connectivity and edge-length geometry (dt2_mesh).

    Mesh(V, F, name="mesh"): V (nv, 3) float64 positions (z = 0 for a planar mesh), F (nf, 3)
    integer vertex indices (0-based), counter-clockwise (planar) or consistently oriented.
    Mesh.read(path): an OFF, OBJ, gmsh MSH or PLY file.  A mesh the library refuses raises
    MeshError (or ParseError / FileError for files) with the library's message; unused vertices
    are a Dt2Warning.
    """

    def __init__(self, V, F, name="mesh"):
        V = _lib.darray(V, None, "V")
        F = np.ascontiguousarray(F)
        if V.ndim != 2 or V.shape[1] != 3:
            raise ValueError(f"V: shape {V.shape}, expected (nv, 3)")
        if F.ndim != 2 or F.shape[1] != 3:
            raise ValueError(f"F: shape {F.shape}, expected (nf, 3)")
        if not np.issubdtype(F.dtype, np.integer):
            raise ValueError(f"F: dtype {F.dtype}, expected integers")
        if F.size and (F.min() < np.iinfo(np.int32).min or F.max() > np.iinfo(np.int32).max):
            raise ValueError("F: index out of the int32 range")
        F = np.ascontiguousarray(F, dtype=np.int32)
        m = _lib._M()
        st = _L.dt2_mesh_build(str(name).encode(), V.shape[0], _lib.dptr(V), F.shape[0],
                               _lib.iptr(F), C.byref(m))
        self._adopt(m, st, "dt2_mesh_build")

    @classmethod
    def read(cls, path):
        """The mesh in file `path` (OFF, OBJ, gmsh MSH 2.2/4.1, PLY; by extension, else content)."""
        self = cls.__new__(cls)
        m = _lib._M()
        st = _L.dt2_mesh_read(str(path).encode(), C.byref(m))
        self._adopt(m, st, "dt2_mesh_read")
        return self

    def _adopt(self, m, st, what):
        if st < 0 or not m:
            self._m = None
            _lib.raise_status(st if st < 0 else -1, what)
        self._m = m
        _lib.check(st, what)
        s = m.contents
        self.nv, self.ne, self.nf, self.planar = s.nv, s.ne, s.nf, bool(s.planar)

    def __del__(self):
        if getattr(self, "_m", None):
            _L.dt2_mesh_free(C.byref(self._m))
            self._m = None

    def __repr__(self):
        return f"dt2.Mesh(nv={self.nv}, ne={self.ne}, nf={self.nf}, planar={self.planar})"

    @property
    def _s(self):
        return self._m.contents

    # connectivity and geometry, each a fresh numpy array (one copy of the library's)
    @property
    def V(self):
        """(nv, 3) float64 vertex positions."""
        return _copy(self._s.pos, (self.nv, 3), np.float64)

    @property
    def F(self):
        """(nf, 3) int32 face corners, counter-clockwise."""
        return _copy(self._s.fv, (self.nf, 3), np.int32)

    @property
    def E(self):
        """(ne, 2) int32 edge endpoints v0 < v1; edge e is oriented v0 -> v1."""
        return _copy(self._s.ev, (self.ne, 2), np.int32)

    @property
    def FE(self):
        """(nf, 3) int32: FE[f, c] is the edge opposite corner c (from corner c+1 to c+2)."""
        return _copy(self._s.fe, (self.nf, 3), np.int32)

    @property
    def FS(self):
        """(nf, 3) int8: +1 if edge FE[f, c] runs corner c+1 -> c+2 in its own orientation, else -1."""
        return _copy(self._s.fsgn, (self.nf, 3), np.int8)

    @property
    def EF(self):
        """(ne, 2) int32: EF[e, 0] the face left of v0 -> v1 (k side), EF[e, 1] the other; -1 if none."""
        return _copy(self._s.ef, (self.ne, 2), np.int32)

    @property
    def boundary_edges(self):
        """(ne,) bool: edge on the boundary."""
        return _copy(self._s.ebnd, (self.ne,), np.uint8).astype(bool)

    @property
    def boundary_vertices(self):
        """(nv,) bool: vertex on the boundary."""
        return _copy(self._s.vbnd, (self.nv,), np.uint8).astype(bool)

    @property
    def lengths(self):
        """(ne,) float64 edge lengths."""
        return _copy(self._s.len, (self.ne,), np.float64)

    @property
    def areas(self):
        """(nf,) float64 face areas."""
        return _copy(self._s.area, (self.nf,), np.float64)

    @property
    def cot(self):
        """(nf, 3) float64 cotangent of the corner angles."""
        return _copy(self._s.cot, (self.nf, 3), np.float64)


# 8-point Gauss-Legendre on [0, 1]: the harness's rule (harness/forms.c), so a 1-form sampled
# here equals the harness's to round-off
_GL_X = np.array([0.1834346424956498049394761, 0.5255324099163289858177390,
                  0.7966664774136267395915539, 0.9602898564975362316835609])
_GL_C = np.array([0.3626837833783619829651504, 0.3137066458778872873379622,
                  0.2223810344533744705443560, 0.1012285362903762591525314])
_GL_T = np.ravel(np.column_stack([0.5 * (1.0 - _GL_X), 0.5 * (1.0 + _GL_X)]))
_GL_W = np.repeat(0.5 * _GL_C, 2)


def one_form(mesh, field, arc=False):
    """The discrete 1-form of `field`: (ne,) float64, entry e = integral of field along edge e
    (oriented v0 -> v1).

    field: a callable u(X) -> U with X (n, 3) float64 points and U (n, 3) ambient vectors (the
    vector field, i.e. the sharp of the 1-form), called once for all 8 Gauss-Legendre points of
    every edge (n = 8 ne); or an (ne,) array of edge integrals, returned as float64.
    arc: integrate along the great-circle arc between the endpoints projected on the unit
    sphere (the harness's sphere cases) instead of the straight segment.
    """
    if not callable(field):
        return _lib.darray(field, (mesh.ne,), "edge integrals").copy()
    V, E = mesh.V, mesh.E
    p, q = V[E[:, 0]], V[E[:, 1]]
    t = _GL_T[None, :, None]
    if arc:
        p = p / np.linalg.norm(p, axis=1)[:, None]
        q = q / np.linalg.norm(q, axis=1)[:, None]
        cr = np.cross(p, q)
        th = np.arctan2(np.sqrt(np.sum(cr * cr, axis=1)), np.sum(p * q, axis=1))[:, None, None]
        s = np.sin(th)
        if np.any(~(s > 1e-14)):
            e = int(np.flatnonzero(~(s[:, 0, 0] > 1e-14))[0])
            raise MeshError(-4, f"edge {e} ({E[e, 0]} -> {E[e, 1]}): endpoints coincide or are antipodal on the sphere")
        a, b = np.sin((1.0 - t) * th) / s, np.sin(t * th) / s
        da, db = -th * np.cos((1.0 - t) * th) / s, th * np.cos(t * th) / s
        X = a * p[:, None, :] + b * q[:, None, :]
        dX = da * p[:, None, :] + db * q[:, None, :]
    else:
        X = p[:, None, :] + t * (q - p)[:, None, :]
        dX = np.broadcast_to((q - p)[:, None, :], X.shape)
    U = np.asarray(field(X.reshape(-1, 3)), dtype=np.float64)
    if U.shape != (X.shape[0] * X.shape[1], 3):
        raise ValueError(f"field returned shape {U.shape}, expected ({X.shape[0] * X.shape[1]}, 3)")
    U = U.reshape(X.shape)
    d = U[:, :, 0] * dX[:, :, 0] + U[:, :, 1] * dX[:, :, 1] + U[:, :, 2] * dX[:, :, 2]
    if not np.all(np.isfinite(d)):
        e, k = map(int, np.argwhere(~np.isfinite(d))[0])
        x = X[e, k]
        raise NumericError(-6, f"field is not finite at ({x[0]:.6g}, {x[1]:.6g}, {x[2]:.6g}) on edge {e}")
    out = np.zeros(mesh.ne)
    for k in range(len(_GL_W)):
        out += _GL_W[k] * d[:, k]
    return out


def _opts(variant="full", driver="householder", rcond_min=0.02, max_rings=4, growth="ring"):
    o = _lib.TensorOpts_s()
    _L.dt2_tensor_opts_default(C.byref(o))
    v = _L.dt2_variant_from_name(str(variant).encode())
    if v < 0:
        raise ValueError(f"variant {variant!r}: expected one of {VARIANTS}")
    drivers = {"householder": 0, "dgels": 1, "dgelss": 2}
    if driver not in drivers:
        raise ValueError(f"driver {driver!r}: expected one of {tuple(drivers)}")
    g = _L.dt2_grow_from_name(str(growth).encode())
    if g < 0:
        raise ValueError(f"growth {growth!r}: expected 'ring' or 'edge'")
    o.variant, o.driver, o.rcond_min, o.max_rings, o.growth = v, drivers[driver], rcond_min, max_rings, g
    _lib.check(_L.dt2_tensor_opts_check(C.byref(o)), "tensor options")
    return o


def _oracle_tensor(mesh, grad, out):
    """dt2_tensor_oracle with a vectorized grad(X) -> (n, 3, 3), G[i, a, b] = d_b alpha_a at X[i]
    (ambient).  The library asks for one point at a time (7 per face, on the calling thread), so
    a first pass only records the points, grad is called once on all of them, and a second pass
    hands each point its row (looked up by the point's exact coordinates, which the library
    computes bitwise alike in both passes).  An exception of grad is raised as itself."""
    pts, state = [], {"exc": None}
    nan9 = np.full(9, np.nan)

    def record(x, G, ctx):
        pts.append((x[0], x[1], x[2]))
        C.memset(G, 0, 72)

    def replay(x, G, ctx):
        try:
            i = index.get((x[0], x[1], x[2]))
            if i is None:   # not met in the first pass (it cannot happen; evaluated alone)
                g = np.ascontiguousarray(grad(np.array([[x[0], x[1], x[2]]])), dtype=np.float64).reshape(9)
                C.memmove(G, g.ctypes.data, 72)
            else:
                C.memmove(G, base + 72 * i, 72)
        except BaseException as e:  # noqa: B902 - re-raised after the library call
            state["exc"] = state["exc"] or e
            C.memmove(G, nan9.ctypes.data, 72)

    T = _lib._T()
    fn = _lib.GradFn(record)
    st = _L.dt2_tensor_oracle(mesh._m, C.byref(_lib.Oracle_s(fn, None)), C.byref(T))
    if st < 0:
        _lib.raise_status(st, "dt2_tensor_oracle")
    _L.dt2_tensor_free(C.byref(T))
    X = np.array(pts, dtype=np.float64).reshape(-1, 3)
    Gv = np.ascontiguousarray(grad(X), dtype=np.float64)
    if Gv.shape != (len(X), 3, 3):
        raise ValueError(f"grad returned shape {Gv.shape}, expected ({len(X)}, 3, 3)")
    index = {p: i for i, p in enumerate(pts)}
    base = Gv.ctypes.data
    fn = _lib.GradFn(replay)
    st = _L.dt2_tensor_oracle(mesh._m, C.byref(_lib.Oracle_s(fn, None)), C.byref(out))
    if state["exc"] is not None:
        if out:
            _L.dt2_tensor_free(C.byref(out))
        raise state["exc"]
    return st


class Tensor:
    """The discrete 2-tensor nabla alpha of a 1-form (dt2_tensor): the per-edge-patch and
    per-face-patch linear fits (Sec. 4.2), d1 alpha and, for the full variant, the Dirac residuals.

    Tensor(mesh, alpha, variant="full"|"mean", driver="householder"|"dgels"|"dgelss",
    rcond_min=0.02, max_rings=4, growth="ring"|"edge"); Tensor(mesh, grad=g) for the oracle
    variant (exact tensor of a callable g, see Covariant.derivative).
    Attributes: edge_fits (ne, 6) and face_fits (nf, 6) coefficients v1..v6 in the patch frames,
    edge_rcond (ne,), face_rcond (nf,), curl (nf,) = d1 alpha, ngrown, nill, seconds.
    """

    def __init__(self, mesh, alpha=None, variant="full", grad=None, **opts):
        self.mesh, self._t = mesh, _lib._T()
        if grad is not None or variant == "oracle":
            if grad is None:
                raise ValueError("variant 'oracle' needs grad (the exact nabla alpha)")
            st = _oracle_tensor(mesh, grad, self._t)
        else:
            a = _lib.darray(alpha, (mesh.ne,), "alpha")
            o = _opts(variant, **opts)
            st = _L.dt2_tensor_new(mesh._m, _lib.dptr(a), C.byref(o), C.byref(self._t))
        if st < 0:
            _lib.raise_status(st, "dt2_tensor_new")
        _lib.check(st, "dt2_tensor_new")
        s = self._t.contents
        self.variant = VARIANTS[s.variant]
        self.ngrown, self.nill, self.seconds = s.ngrown, s.nill, s.seconds

    def __del__(self):
        if getattr(self, "_t", None):
            _L.dt2_tensor_free(C.byref(self._t))
            self._t = None

    def _fits(self, ptr, n):
        if not ptr:
            return None
        raw = np.ctypeslib.as_array(C.cast(ptr, _lib._pd), (n * C.sizeof(_lib.Fit_s) // 8,))
        return raw.reshape(n, C.sizeof(_lib.Fit_s) // 8)

    @property
    def edge_fits(self):
        f = self._fits(self._t.contents.efit, self.mesh.ne)
        return None if f is None else f[:, :6].copy()

    @property
    def face_fits(self):
        f = self._fits(self._t.contents.ffit, self.mesh.nf)
        return None if f is None else f[:, :6].copy()

    @property
    def edge_rcond(self):
        f = self._fits(self._t.contents.efit, self.mesh.ne)
        return None if f is None else f[:, 6].copy()

    @property
    def face_rcond(self):
        f = self._fits(self._t.contents.ffit, self.mesh.nf)
        return None if f is None else f[:, 6].copy()

    @property
    def curl(self):
        s = self._t.contents
        return _copy(s.curl, (self.mesh.nf,), np.float64) if s.curl else None


_SOLVERS = ("direct", "pcg", "auto")


class Covariant:
    """The covariant derivative on one mesh (dt2_cov): M^Id assembled and factorized once.

    Covariant(mesh, solver="direct"|"pcg"|"auto", nsolves=1).  The mesh is kept alive by it.
    """

    def __init__(self, mesh, solver="direct", nsolves=1):
        if solver not in _SOLVERS:
            raise ValueError(f"solver {solver!r}: expected one of {_SOLVERS}")
        self.mesh, self._c = mesh, C.c_void_p()
        self._lock = threading.Lock()   # one dt2_cov is not for concurrent use
        _lib.check(_L.dt2_cov_new_solver(mesh._m, _L.dt2_solver_from_name(solver.encode()),
                                         nsolves, C.byref(self._c)), "dt2_cov_new")

    def __del__(self):
        if getattr(self, "_c", None):
            _L.dt2_cov_free(C.byref(self._c))
            self._c = None

    def derivative(self, alpha, beta, variant="full", grad=None, **opts):
        """omega = nabla_(beta#) alpha, (ne,) float64, for variant full / mean (alpha (ne,)
        required) or oracle (grad required: grad(X) -> (n, 3, 3), G[i, a, b] = d_b alpha_a at
        X[i], ambient).  beta (ne,).  opts: driver, rcond_min, max_rings, growth (Tensor)."""
        m = self.mesh
        b = _lib.darray(beta, (m.ne,), "beta")
        if variant == "oracle":
            # dt2_cov_derivative's oracle path is dt2_tensor_oracle + dt2_cov_apply
            if grad is None:
                raise ValueError("variant 'oracle' needs grad (the exact nabla alpha)")
            return self.apply(Tensor(m, grad=grad), b)
        w = np.empty(m.ne)
        o = _opts(variant, **opts)
        a = _lib.darray(alpha, (m.ne,), "alpha")
        with self._lock:
            st = _L.dt2_cov_derivative(self._c, _lib.dptr(a), _lib.dptr(b), C.byref(o), None, _lib.dptr(w))
        _lib.check(st, "dt2_cov_derivative")
        return w

    def operator(self, T):
        """R = M^K(alpha) - 1/2 M^(d1 alpha), (ne, ne) csr_matrix, of Tensor T, so that
        M^Id omega = R beta (Eq. 21)."""
        R = _lib._CSR()
        with self._lock:
            st = _L.dt2_cov_operator(self._c, T._t, C.byref(R))
        if st < 0:
            _lib.raise_status(st, "dt2_cov_operator")
        _lib.check(st, "dt2_cov_operator")
        return _lib.take_csr(R, "dt2_cov_operator")

    def operator_of(self, alpha, variant="full", **opts):
        """The same R of the 1-form alpha (ne,) in one pass (dt2_cov_operator_alpha: no tensor kept;
        bitwise operator(Tensor(mesh, alpha, variant, **opts))); variant full or mean."""
        if variant == "oracle":
            raise ValueError("operator_of: variant full or mean (the oracle: operator(Tensor(mesh, grad=...)))")
        o = _opts(variant, **opts)
        a = _lib.darray(alpha, (self.mesh.ne,), "alpha")
        R = _lib._CSR()
        with self._lock:
            st = _L.dt2_cov_operator_alpha(self._c, _lib.dptr(a), C.byref(o), C.byref(R))
        if st < 0:
            _lib.raise_status(st, "dt2_cov_operator_alpha")
        _lib.check(st, "dt2_cov_operator_alpha")
        return _lib.take_csr(R, "dt2_cov_operator_alpha")

    def apply(self, T, beta):
        """omega = (M^Id)^-1 R(T) beta, (ne,) float64."""
        b = _lib.darray(beta, (self.mesh.ne,), "beta")
        w = np.empty(self.mesh.ne)
        with self._lock:
            st = _L.dt2_cov_apply(self._c, T._t, _lib.dptr(b), _lib.dptr(w))
        _lib.check(st, "dt2_cov_apply")
        return w

    def lie_bracket(self, alpha, beta, variant="full", **opts):
        """gamma = [alpha, beta] = nabla_(beta#) alpha - nabla_(alpha#) beta, (ne,) float64
        (Sec. 6.2; minus the usual vector-field bracket).  variant full or mean; alpha, beta
        (ne,) or Tensor objects."""
        Ta = alpha if isinstance(alpha, Tensor) else Tensor(self.mesh, alpha, variant, **opts)
        Tb = beta if isinstance(beta, Tensor) else Tensor(self.mesh, beta, variant, **opts)
        g = np.empty(self.mesh.ne)
        with self._lock:
            st = _L.dt2_lie_bracket(self._c, Ta._t, Tb._t, _lib.dptr(g))
        _lib.check(st, "dt2_lie_bracket")
        return g

    @property
    def timings(self):
        """dict of accumulated seconds (t_patches, t_assembly, t_factor, t_solve) and ngrown."""
        t = _L.dt2_cov_timings(self._c).contents
        return {k: getattr(t, k) for k, _ in _lib.Timings_s._fields_}


def covariant_derivative(mesh, alpha, beta, variant="full", grad=None, **opts):
    """omega = nabla_(beta#) alpha, (ne,): Covariant(mesh).derivative(...) (one factorization)."""
    return Covariant(mesh).derivative(alpha, beta, variant, grad, **opts)


def lie_bracket(mesh, alpha, beta, variant="full", **opts):
    """gamma = [alpha, beta], (ne,): Covariant(mesh).lie_bracket(...)."""
    return Covariant(mesh).lie_bracket(alpha, beta, variant, **opts)


def mass1(mesh):
    """M^Id, the Galerkin Whitney mass matrix (Eq. 25): (ne, ne) csr_matrix, SPD."""
    return _lib.take_csr(_L.dt2_mass1(mesh._m), "dt2_mass1")


def d0(mesh):
    """d0, (ne, nv) csr_matrix: (d0 f)_e = f(v1) - f(v0)."""
    return _lib.take_csr(_L.dt2_d0(mesh._m), "dt2_d0")


def d1(mesh):
    """d1, (nf, ne) csr_matrix: (d1 a)_f = counter-clockwise circulation of a around f."""
    return _lib.take_csr(_L.dt2_d1(mesh._m), "dt2_d1")


def face_vectors(mesh, form):
    """The Whitney interpolant of a 1-form (ne,) at every face barycenter: (nf, 3) float64
    ambient vectors (the sharp of the form, for drawing)."""
    a = _lib.darray(form, (mesh.ne,), "form")
    out = np.empty((mesh.nf, 3))
    _L.dt2_form_face_vectors(mesh._m, _lib.dptr(a), _lib.dptr(out))
    return out


def star0(mesh):
    """(nv,) float64 barycentric vertex areas."""
    s = np.empty(mesh.nv)
    _L.dt2_star0(mesh._m, _lib.dptr(s))
    return s


def cotan_laplacian(mesh):
    """d0^t H^Id d0, (nv, nv) csr_matrix, positive semidefinite."""
    return _lib.take_csr(_L.dt2_cotan_laplacian(mesh._m), "dt2_cotan_laplacian")


_KINDS = {"face3": (0, 9, "nf"), "face2": (1, 4, "nf"), "edge3": (2, 9, "ne")}


def hsigma(mesh, sigma=None, kind="face3"):
    """H^sigma (Eq. 19-20), (ne,) float64, of a piecewise-constant symmetric tensor field:
    sigma None (identity: the cotan weights, Eq. 23), or kind "face3": (nf, 3, 3) ambient per
    face, "face2": (nf, 2, 2) in each face's frame, "edge3": (ne, 3, 3) ambient per edge."""
    H = np.empty(mesh.ne)
    if sigma is None:
        st = _L.dt2_aniso_weights(mesh._m, None, _lib.dptr(H))
    else:
        if kind not in _KINDS:
            raise ValueError(f"kind {kind!r}: expected one of {tuple(_KINDS)}")
        k, per, n = _KINDS[kind]
        n = getattr(mesh, n)
        S = _lib.darray(sigma, (n, 3, 3) if per == 9 else (n, 2, 2), "sigma")
        f = _lib.SymField_s(k, _lib.dptr(S))
        st = _L.dt2_aniso_weights(mesh._m, C.byref(f), _lib.dptr(H))
    _lib.check(st, "dt2_aniso_weights")
    return H


def _hs(fn, mesh, x, n, name):
    a = _lib.darray(x, (n,), name)
    H = np.empty(mesh.ne)
    _lib.check(fn(mesh._m, _lib.dptr(a), _lib.dptr(H)), fn.__name__)
    return H


def hsigma_K(mesh, omega):
    """H^sigma of the Dirac tensor K(omega) of a 1-form omega (ne,): (ne,) float64."""
    return _hs(_L.dt2_hsigma_K, mesh, omega, mesh.ne, "omega")


def hsigma_Kbar(mesh, omega):
    """H^sigma of Kbar(omega) (-T_e / l_e^2 on the diagonal): (ne,) float64."""
    return _hs(_L.dt2_hsigma_Kbar, mesh, omega, mesh.ne, "omega")


def hsigma_mu(mesh, mu):
    """H^sigma of the antisymmetric tensor of a face 2-form mu (nf,), mu_f = int_f mu (Eq. 24):
    (ne,) float64; use with delta_sigma(..., antisym=True)."""
    return _hs(_L.dt2_hsigma_mu, mesh, mu, mesh.nf, "mu")


def delta_sigma(mesh, H=None, sigma=None, kind="face3", antisym=False):
    """Delta^sigma = d0^t diag(H) d0, (nv, nv) csr_matrix (diagonal always stored), from the
    weights H (ne,) or, if H is None, from hsigma(mesh, sigma, kind).  antisym (for H of
    hsigma_mu): entry (v0, v1) = -H_e, (v1, v0) = +H_e, zero diagonal."""
    if H is None:
        H = hsigma(mesh, sigma, kind)
    H = _lib.darray(H, (mesh.ne,), "H")
    return _lib.take_csr(_L.dt2_delta_sigma(mesh._m, _lib.dptr(H), int(bool(antisym))), "dt2_delta_sigma")


def hodge_eigs(mesh, k, shift=0.0, tol=1e-12, maxit=3000, stats=False):
    """The k smallest eigenpairs of the Hodge Laplacian on 1-forms (K x = lambda M^Id x).
    Returns lam (k,) ascending and X (ne, k), column j the M^Id-orthonormal eigenform of lam[j]
    (and a dict of ARPACK statistics with stats=True).  shift: s < 0 of the shift-invert, 0 for
    the default -0.04 pi / area.  1 <= k < ne - 1."""
    k = int(k)
    if not 1 <= k < mesh.ne - 1:
        raise ValueError(f"k = {k}: expected 1 <= k < ne - 1 = {mesh.ne - 1}")
    o = _lib.HodgeOpts_s()
    _L.dt2_hodge_opts_default(C.byref(o))
    o.shift, o.tol, o.maxit = shift, tol, maxit
    lam, X, s = np.empty(k), np.empty((k, mesh.ne)), _lib.HodgeStats_s()
    _lib.check(_L.dt2_hodge1_eigs(mesh._m, k, C.byref(o), _lib.dptr(lam), _lib.dptr(X), C.byref(s)),
               "dt2_hodge1_eigs")
    if stats:
        return lam, X.T, {n: getattr(s, n) for n, _ in _lib.HodgeStats_s._fields_}
    return lam, X.T


def hodge_parts(mesh, x):
    """(d1 x (nf,), M0^-1 d0^t M^Id x (nv,)) of a 1-form x (ne,): both zero for a harmonic form."""
    a = _lib.darray(x, (mesh.ne,), "x")
    dx, dl = np.empty(mesh.nf), np.empty(mesh.nv)
    _lib.check(_L.dt2_hodge1_parts(mesh._m, _lib.dptr(a), _lib.dptr(dx), _lib.dptr(dl)), "dt2_hodge1_parts")
    return dx, dl

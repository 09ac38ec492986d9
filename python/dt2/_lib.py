"""ctypes view of libdt2.so: the C structs the package reads, the prototypes, the error path.

ctypes.CDLL releases the GIL for the duration of every foreign call, so every library call
(factorizations, fits, eigensolves) lets other Python threads run.  The library records its
errors per OS thread (dt2.h, section 1); a call and its dt2_last_error() run on one thread.
"""
import ctypes as C
import os
import warnings

import numpy as np

_int, _dbl, _p = C.c_int, C.c_double, C.POINTER
_pi, _pd = _p(C.c_int), _p(C.c_double)


def _find_library():
    """DT2_LIBRARY, else the library that `make python` / `make install` recorded, else the
    dynamic loader's search for libdt2.so.0."""
    env = os.environ.get("DT2_LIBRARY")
    if env:
        return env
    try:
        from . import _libpath  # written by make python / make install
        if os.path.exists(_libpath.LIBRARY):
            return _libpath.LIBRARY
    except ImportError:
        pass
    return "libdt2.so.0"


class Mesh_s(C.Structure):
    _fields_ = [("nv", _int), ("ne", _int), ("nf", _int), ("pos", _pd), ("planar", _int),
                ("fv", _pi), ("fe", _pi), ("fsgn", _p(C.c_byte)), ("ev", _pi), ("ef", _pi),
                ("ec", _pi), ("ebnd", _p(C.c_ubyte)), ("vbnd", _p(C.c_ubyte)), ("nbloops", _int),
                ("len", _pd), ("area", _pd), ("cot", _pd), ("angle", _pd)]


class Csr_s(C.Structure):
    _fields_ = [("nrow", _int), ("ncol", _int), ("p", _pi), ("j", _pi), ("x", _pd)]


class Fit_s(C.Structure):
    _fields_ = [("v", _dbl * 6), ("rcond", _dbl), ("grown", _int), ("rings", _int)]


class Tensor_s(C.Structure):
    _fields_ = [("ne", _int), ("nf", _int), ("variant", _int), ("efit", _p(Fit_s)),
                ("ffit", _p(Fit_s)), ("eprof", _pd), ("fprof", _pd), ("curl", _pd), ("blk", _pd),
                ("alpha", _pd), ("ngrown", _int), ("nill", _int), ("seconds", _dbl)]


class TensorOpts_s(C.Structure):
    _fields_ = [("variant", _int), ("driver", _int), ("rcond_min", _dbl), ("max_rings", _int),
                ("growth", _int), ("test_fail_edge", _int)]


GradFn = C.CFUNCTYPE(None, _pd, _pd, C.c_void_p)


class Oracle_s(C.Structure):
    _fields_ = [("grad", GradFn), ("ctx", C.c_void_p)]


class HodgeOpts_s(C.Structure):
    _fields_ = [("shift", _dbl), ("tol", _dbl), ("maxit", _int)]


class HodgeStats_s(C.Structure):
    _fields_ = [("nconv", _int), ("niter", _int), ("nops", _int), ("shift", _dbl),
                ("t_factor", _dbl), ("t_total", _dbl)]


class Timings_s(C.Structure):
    _fields_ = [("t_patches", _dbl), ("t_assembly", _dbl), ("t_factor", _dbl),
                ("t_solve", _dbl), ("ngrown", _int)]


class SymField_s(C.Structure):
    _fields_ = [("kind", _int), ("S", _pd)]


STRUCTS = {"dt2_mesh": Mesh_s, "dt2_csr": Csr_s, "dt2_fit": Fit_s, "dt2_tensor": Tensor_s,
           "dt2_tensor_opts": TensorOpts_s, "dt2_oracle": Oracle_s, "dt2_hodge_opts": HodgeOpts_s,
           "dt2_hodge_stats": HodgeStats_s, "dt2_timings": Timings_s, "dt2_sym_field": SymField_s}

_M, _T, _CSR = _p(Mesh_s), _p(Tensor_s), _p(Csr_s)
_PROTOS = {
    "dt2_version": (C.c_char_p, []),
    "dt2_last_error": (C.c_char_p, []),
    "dt2_last_status": (_int, []),
    "dt2_error_clear": (None, []),
    "dt2_mesh_build": (_int, [C.c_char_p, _int, _pd, _int, _pi, _p(_M)]),
    "dt2_mesh_read": (_int, [C.c_char_p, _p(_M)]),
    "dt2_mesh_free": (None, [_p(_M)]),
    "dt2_csr_free": (None, [_p(_CSR)]),
    "dt2_d0": (_CSR, [_M]),
    "dt2_d1": (_CSR, [_M]),
    "dt2_mass1": (_CSR, [_M]),
    "dt2_star0": (None, [_M, _pd]),
    "dt2_form_face_vectors": (None, [_M, _pd, _pd]),
    "dt2_cotan_laplacian": (_CSR, [_M]),
    "dt2_delta_sigma": (_CSR, [_M, _pd, _int]),
    "dt2_aniso_weights": (_int, [_M, _p(SymField_s), _pd]),
    "dt2_hsigma_K": (_int, [_M, _pd, _pd]),
    "dt2_hsigma_Kbar": (_int, [_M, _pd, _pd]),
    "dt2_hsigma_mu": (_int, [_M, _pd, _pd]),
    "dt2_tensor_opts_default": (None, [_p(TensorOpts_s)]),
    "dt2_tensor_opts_check": (_int, [_p(TensorOpts_s)]),
    "dt2_tensor_new": (_int, [_M, _pd, _p(TensorOpts_s), _p(_T)]),
    "dt2_tensor_oracle": (_int, [_M, _p(Oracle_s), _p(_T)]),
    "dt2_tensor_free": (None, [_p(_T)]),
    "dt2_cov_new_solver": (_int, [_M, _int, _int, _p(C.c_void_p)]),
    "dt2_cov_free": (None, [_p(C.c_void_p)]),
    "dt2_cov_operator": (_int, [C.c_void_p, _T, _p(_CSR)]),
    "dt2_cov_operator_alpha": (_int, [C.c_void_p, _pd, _p(TensorOpts_s), _p(_CSR)]),
    "dt2_cov_apply": (_int, [C.c_void_p, _T, _pd, _pd]),
    "dt2_cov_derivative": (_int, [C.c_void_p, _pd, _pd, _p(TensorOpts_s), _p(Oracle_s), _pd]),
    "dt2_lie_bracket": (_int, [C.c_void_p, _T, _T, _pd]),
    "dt2_cov_timings": (_p(Timings_s), [C.c_void_p]),
    "dt2_hodge_opts_default": (None, [_p(HodgeOpts_s)]),
    "dt2_hodge1_eigs": (_int, [_M, _int, _p(HodgeOpts_s), _pd, _pd, _p(HodgeStats_s)]),
    "dt2_hodge1_parts": (_int, [_M, _pd, _pd, _pd]),
    "dt2_variant_from_name": (_int, [C.c_char_p]),
    "dt2_grow_from_name": (_int, [C.c_char_p]),
    "dt2_solver_from_name": (_int, [C.c_char_p]),
}


def _load():
    path = _find_library()
    try:
        lib = C.CDLL(path)
    except OSError as e:
        raise ImportError(f"dt2: cannot load the library {path!r} ({e}); build it with `make python` "
                          "or set DT2_LIBRARY to libdt2.so") from None
    for name, (res, args) in _PROTOS.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = res, args
    return lib, path


lib, LIBRARY = _load()


class Error(RuntimeError):
    """A library error: .status is the dt2 status (DT2_ERR_*), str() the library's one-line message."""
    def __init__(self, status, message):
        super().__init__(message)
        self.status, self.message = status, message


class NoMemoryError(Error, MemoryError): pass
class FileError(Error, OSError): pass
class ParseError(Error, ValueError): pass
class MeshError(Error, ValueError): pass
class ArgumentError(Error, ValueError): pass
class NumericError(Error, ArithmeticError): pass
class NotPSDError(NumericError): pass
class Dt2Warning(UserWarning): pass


_ERRORS = {-1: NoMemoryError, -2: FileError, -3: ParseError, -4: MeshError, -5: ArgumentError,
           -6: NumericError, -7: NotPSDError}


def last_error():
    return (lib.dt2_last_error() or b"").decode("utf-8", "replace")


def raise_status(status, what):
    msg = last_error() or f"{what} failed (status {status})"
    raise _ERRORS.get(status, Error)(status, msg)


def check(status, what):
    """Raise on a negative status, warn (Dt2Warning, the library's message) on a positive one."""
    if status < 0:
        raise_status(status, what)
    if status > 0:
        warnings.warn(last_error() or f"{what}: warning {status}", Dt2Warning, stacklevel=3)
    return status


def dptr(a):
    return a.ctypes.data_as(_pd)


def iptr(a):
    return a.ctypes.data_as(_pi)


def darray(a, shape, name):
    """a as a C-contiguous float64 array of the given shape (None: any length) without a copy
    when it already is one; ValueError naming the argument otherwise."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    if shape is not None and a.shape != tuple(shape):
        raise ValueError(f"{name}: shape {a.shape}, expected {tuple(shape)}")
    return a


def take_csr(ptr, what):
    """A dt2_csr* as a scipy.sparse.csr_matrix (one copy of each array), the C matrix freed."""
    import scipy.sparse as sp
    if not ptr:
        raise_status(lib.dt2_last_status() or -1, what)
    try:
        A = ptr.contents
        n, nz = A.nrow, A.p[A.nrow]
        p = np.ctypeslib.as_array(A.p, (n + 1,)).copy()
        j = np.ctypeslib.as_array(A.j, (nz,)).copy() if nz else np.zeros(0, np.int32)
        x = np.ctypeslib.as_array(A.x, (nz,)).copy() if nz else np.zeros(0)
        return sp.csr_matrix((x, j, p), shape=(A.nrow, A.ncol), copy=False)
    finally:
        lib.dt2_csr_free(C.byref(ptr))

"""Tests of the Python package dt2 (run by tests/python.test.sh with Debian's /usr/bin/python3).

DT2_ROOT: the checkout; DT2_DUMPS: a directory with <name>.dump (python/tests/harness_dump.c:
the harness's 1-forms and omegas with every digit) and <name>.rows (`harness run --variant all
--operator direct` TSV) for name = disk (disk-pink on harness/tests/data/disk_h0.3.off) and
sphere (sphere-pink on sphere_regular_h0.3.off)."""
import ctypes
import os
import threading
import unittest
import warnings

import numpy as np
import scipy.sparse as sp

import dt2

ROOT = os.environ.get("DT2_ROOT", ".")
DUMPS = os.environ.get("DT2_DUMPS", "")
MESHES = {"disk": "harness/tests/data/disk_h0.3.off", "sphere": "harness/tests/data/sphere_regular_h0.3.off"}


def rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


# disk-pink: alpha = -2xy dx - x^2 dy, beta = dx, omega = -2y dx - 2x dy
def disk_alpha(X):
    x, y = X[:, 0], X[:, 1]
    return np.column_stack([-2 * x * y, -x ** 2, 0 * x])


def disk_beta(X):
    return np.tile([1.0, 0.0, 0.0], (len(X), 1))


def disk_omega(X):
    x, y = X[:, 0], X[:, 1]
    return np.column_stack([-2 * y, -2 * x, 0 * x])


def disk_grad(X):   # G[i, a, b] = d_b alpha_a
    x, y = X[:, 0], X[:, 1]
    G = np.zeros((len(X), 3, 3))
    G[:, 0, 0], G[:, 0, 1], G[:, 1, 0] = -2 * y, -2 * x, -2 * x
    return G


# sphere-pink, orthonormal frame (e_theta, e_phi) at x/|x|: alpha = sin(2t) e_phi,
# beta = cos(2t) e_theta, omega = 2 cos(2t)^2 e_phi
def frame(X):
    X = X / np.linalg.norm(X, axis=1)[:, None]
    t, p = np.arctan2(np.hypot(X[:, 0], X[:, 1]), X[:, 2]), np.arctan2(X[:, 1], X[:, 0])
    et = np.column_stack([np.cos(t) * np.cos(p), np.cos(t) * np.sin(p), -np.sin(t)])
    ep = np.column_stack([-np.sin(p), np.cos(p), 0 * p])
    return t, et, ep


def sphere_alpha(X):
    t, et, ep = frame(X)
    return np.sin(2 * t)[:, None] * ep


def sphere_beta(X):
    t, et, ep = frame(X)
    return np.cos(2 * t)[:, None] * et


def sphere_omega(X):
    t, et, ep = frame(X)
    return (2 * np.cos(2 * t) ** 2)[:, None] * ep


def sphere_grad(X):
    # Levi-Civita: nabla_{e_theta} alpha = 2 cos(2t) e_phi, nabla_{e_phi} alpha = -2 cos(t)^2 e_theta;
    # G = sum_b (nabla_{e_b} alpha) e_b^t
    t, et, ep = frame(X)
    return ((2 * np.cos(2 * t))[:, None, None] * ep[:, :, None] * et[:, None, :]
            - (2 * np.cos(t) ** 2)[:, None, None] * et[:, :, None] * ep[:, None, :])


CASES = {"disk": (disk_alpha, disk_beta, disk_omega, disk_grad, False),
         "sphere": (sphere_alpha, sphere_beta, sphere_omega, sphere_grad, True)}


class HarnessAgreement(unittest.TestCase):
    """omega from Python equals the harness's to round-off (disk and sphere, three variants)."""

    def check(self, name):
        if not DUMPS:
            self.skipTest("DT2_DUMPS not set")
        a_f, b_f, w_f, g_f, arc = CASES[name]
        ref = np.loadtxt(os.path.join(DUMPS, name + ".dump"), comments="err")
        with open(os.path.join(DUMPS, name + ".dump")) as fp:
            errs = {l.split()[1]: [float(v) for v in l.split()[2:]] for l in fp if l.startswith("err ")}
        with open(os.path.join(DUMPS, name + ".rows")) as fp:
            rows = {l.split("\t")[3]: l.split("\t") for l in fp}
        m = dt2.Mesh.read(os.path.join(ROOT, MESHES[name]))
        self.assertEqual(ref.shape, (m.ne, 6))
        alpha, beta, wex = (dt2.one_form(m, f, arc=arc) for f in (a_f, b_f, w_f))
        # the same quadrature as the harness: the edge integrals agree to round-off
        for k, x in enumerate((alpha, beta, wex)):
            self.assertLess(rel(x, ref[:, k]), 1e-13, f"{name}: 1-form {k}")
        cov = dt2.Covariant(m)
        M = dt2.mass1(m)
        for k, v in enumerate(("full", "mean", "oracle")):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", dt2.Dt2Warning)
                w = cov.derivative(alpha, beta, v, grad=g_f if v == "oracle" else None)
            d = rel(w, ref[:, 3 + k])
            self.assertLess(d, 1e-12, f"{name} {v}: omega differs from the harness's by {d:.2e}")
            # the errors both ways: to round-off against the dump, to the printed digits
            # against the harness program itself
            e = w - wex
            mine = [np.sqrt(e @ (M @ e) / (wex @ (M @ wex))), np.linalg.norm(e) / np.linalg.norm(wex),
                    np.max(np.abs(e)) / np.max(np.abs(wex))]
            np.testing.assert_allclose(mine, errs[v], rtol=1e-10, err_msg=f"{name} {v}")
            printed = [float(rows[v][c]) for c in (8, 10, 11)]
            np.testing.assert_allclose(mine, printed, rtol=1e-6, err_msg=f"{name} {v}: harness run")
            print(f"{name} {v}: max |omega_py - omega_harness| / max |omega| = {d:.1e}, err_mass {mine[0]:.6e}")

    def test_disk(self):
        self.check("disk")

    def test_sphere(self):
        self.check("sphere")


def square():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0]], float)
    F = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    return V, F


class Api(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.disk = dt2.Mesh.read(os.path.join(ROOT, MESHES["disk"]))
        cls.sphere = dt2.Mesh.read(os.path.join(ROOT, MESHES["sphere"]))

    def test_mesh_from_arrays(self):
        V, F = square()
        m = dt2.Mesh(V, F)
        self.assertEqual((m.nv, m.ne, m.nf), (5, 8, 4))
        np.testing.assert_array_equal(m.V, V)
        np.testing.assert_array_equal(m.F, F)
        E = m.E
        self.assertTrue(np.all(E[:, 0] < E[:, 1]))
        self.assertEqual([tuple(e) for e in E], sorted(tuple(e) for e in E))
        # FE/FS: local edge c of f joins corners c+1 -> c+2
        for f in range(m.nf):
            for c in range(3):
                a, b = m.F[f, (c + 1) % 3], m.F[f, (c + 2) % 3]
                e = m.FE[f, c]
                self.assertEqual(set(E[e]), {a, b})
                self.assertEqual(m.FS[f, c], 1 if (E[e, 0], E[e, 1]) == (a, b) else -1)
        self.assertEqual(m.boundary_edges.sum(), 4)
        self.assertAlmostEqual(m.areas.sum(), 1.0, places=14)
        # int64 faces, Fortran-ordered positions: accepted (converted once)
        m2 = dt2.Mesh(np.asfortranarray(V), F.astype(np.int64))
        np.testing.assert_array_equal(m2.E, E)

    def test_mesh_errors(self):
        V, F = square()
        with self.assertRaises(dt2.MeshError) as cm:
            dt2.Mesh(V, np.array([[0, 1, 1]]), name="bad")
        self.assertIn("repeated vertex index", str(cm.exception))
        self.assertIn("bad", str(cm.exception))
        self.assertEqual(cm.exception.status, -4)
        with self.assertRaises(dt2.MeshError) as cm:
            dt2.Mesh(V, F[:, ::-1])   # clockwise planar faces
        self.assertIn("clockwise", str(cm.exception))
        with self.assertRaises(dt2.MeshError):
            dt2.Mesh(V, np.array([[0, 1, 7]]))
        with self.assertRaises(ValueError):
            dt2.Mesh(V[:, :2], F)
        with self.assertRaises(ValueError):
            dt2.Mesh(V, F.astype(float))
        with self.assertRaises(dt2.FileError) as cm:
            dt2.Mesh.read("/nonexistent/mesh.off")
        self.assertIn("/nonexistent/mesh.off", str(cm.exception))
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            m = dt2.Mesh(np.vstack([V, [[5, 5, 0]]]), F)
        self.assertEqual(m.nv, 6)
        self.assertTrue(any(issubclass(x.category, dt2.Dt2Warning) and "unused" in str(x.message) for x in w))

    def test_one_form_array_and_shapes(self):
        m = self.disk
        a = dt2.one_form(m, disk_alpha)
        np.testing.assert_array_equal(dt2.one_form(m, list(a)), a)
        with self.assertRaises(ValueError):
            dt2.one_form(m, a[:-1])
        with self.assertRaises(ValueError):
            dt2.one_form(m, lambda X: X[:, :2])
        with self.assertRaises(dt2.NumericError), np.errstate(all="ignore"):
            dt2.one_form(m, lambda X: X / 0.0)
        # a gradient field: its 1-form is d0 f exactly (up to round-off)
        f = lambda X: X[:, 0] ** 2 + 3 * X[:, 1]
        g = dt2.one_form(m, lambda X: np.column_stack([2 * X[:, 0], 3 + 0 * X[:, 0], 0 * X[:, 0]]))
        self.assertLess(rel(g, dt2.d0(m) @ f(m.V)), 1e-13)

    def test_sparse(self):
        m = self.sphere
        D0, D1, M = dt2.d0(m), dt2.d1(m), dt2.mass1(m)
        for A, shape in ((D0, (m.ne, m.nv)), (D1, (m.nf, m.ne)), (M, (m.ne, m.ne))):
            self.assertIsInstance(A, sp.csr_matrix)
            self.assertEqual(A.shape, shape)
        self.assertEqual(abs(D1 @ D0).max(), 0.0)
        self.assertEqual(abs(M - M.T).max(), 0.0)
        L = dt2.cotan_laplacian(m)
        self.assertLess(abs(D0.T @ M @ D0 - L).max(), 1e-12 * abs(L).max())
        self.assertLess(abs(dt2.delta_sigma(m) - L).max(), 1e-14 * abs(L).max())
        # a constant ambient sigma per face; H^sigma of 2 I is twice the cotan weights
        S = np.tile(2 * np.eye(3), (m.nf, 1, 1))
        np.testing.assert_allclose(dt2.hsigma(m, S, "face3"), 2 * dt2.hsigma(m), rtol=1e-12, atol=1e-14)
        self.assertLess(abs(dt2.delta_sigma(m, sigma=S) - 2 * L).max(), 1e-12 * abs(L).max())
        mu = dt2.hsigma_mu(m, m.areas)
        A = dt2.delta_sigma(m, mu, antisym=True)
        self.assertEqual(abs(A + A.T).max(), 0.0)
        with self.assertRaises(ValueError):
            dt2.hsigma(m, S[:-1])
        self.assertAlmostEqual(dt2.star0(m).sum(), m.areas.sum(), places=12)

    def test_tensor_and_operator(self):
        m = self.disk
        a, b = dt2.one_form(m, disk_alpha), dt2.one_form(m, disk_beta)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", dt2.Dt2Warning)
            T = dt2.Tensor(m, a, "full")
            cov = dt2.Covariant(m)
            R = cov.operator(T)
        self.assertEqual(R.shape, (m.ne, m.ne))
        self.assertEqual(T.edge_fits.shape, (m.ne, 6))
        self.assertEqual(T.face_fits.shape, (m.nf, 6))
        self.assertTrue(np.all(T.edge_rcond > 0))
        np.testing.assert_allclose(T.curl, dt2.d1(m) @ a, rtol=1e-12, atol=1e-14)
        # M^Id omega = R beta
        w = cov.apply(T, b)
        self.assertLess(rel(dt2.mass1(m) @ w, R @ b), 1e-12)
        self.assertLess(rel(w, cov.derivative(a, b, "full")), 1e-14)
        # the one-pass operator: the same doubles, full and mean
        for v in ("full", "mean"):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", dt2.Dt2Warning)
                R1, R2 = cov.operator(dt2.Tensor(m, a, v)), cov.operator_of(a, v)
            self.assertEqual(R1.shape, R2.shape)
            self.assertTrue(np.array_equal(R1.indptr, R2.indptr) and np.array_equal(R1.indices, R2.indices))
            self.assertTrue(np.array_equal(R1.data, R2.data))
        with self.assertRaises(ValueError):
            cov.operator_of(a, "oracle")
        with self.assertRaises(ValueError):
            cov.operator_of(a[:-1])
        with self.assertRaises(ValueError):
            dt2.Tensor(m, a, "nonesuch")
        with self.assertRaises(dt2.ArgumentError) as cm:
            dt2.Tensor(m, a, rcond_min=2.0)
        self.assertIn("rcond_min", str(cm.exception))
        # oracle: the callback's exception comes back as itself
        class Boom(Exception):
            pass

        def bad(X):
            raise Boom("from the callback")
        with self.assertRaises(Boom):
            cov.derivative(None, b, "oracle", grad=bad)
        with self.assertRaises(ValueError):
            cov.derivative(a, b, "oracle")

    def test_lie_bracket(self):
        m = self.sphere
        a, b = dt2.one_form(m, sphere_alpha, arc=True), dt2.one_form(m, sphere_beta, arc=True)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", dt2.Dt2Warning)
            cov = dt2.Covariant(m)
            g = cov.lie_bracket(a, b)
            h = cov.lie_bracket(b, a)
            ref = cov.derivative(a, b) - cov.derivative(b, a)
        self.assertLess(rel(g, -h), 1e-14)
        self.assertLess(rel(g, ref), 1e-12)
        self.assertLess(rel(dt2.lie_bracket(m, a, b), g), 1e-14)

    def test_hodge(self):
        m = self.sphere
        lam, X = dt2.hodge_eigs(m, 4)
        self.assertEqual(lam.shape, (4,))
        self.assertEqual(X.shape, (m.ne, 4))
        self.assertTrue(np.all(np.diff(lam) >= 0))
        # genus 0: no harmonic form; the first eigenvalue is that of the l = 1 harmonics, ~2
        self.assertGreater(lam[0], 1.5)
        self.assertLess(lam[0], 2.5)
        M = dt2.mass1(m)
        np.testing.assert_allclose(X.T @ M @ X, np.eye(4), atol=1e-9)
        dx, dl = dt2.hodge_parts(m, X[:, 0])
        self.assertEqual((dx.shape, dl.shape), ((m.nf,), (m.nv,)))
        with self.assertRaises(ValueError):
            dt2.hodge_eigs(m, 0)

    def test_structs_and_gil(self):
        # ctypes.CDLL (not PyDLL): every library call releases the GIL
        self.assertIs(type(dt2._lib.lib), ctypes.CDLL)
        # two meshes' operators in two threads at once give the serial results
        m = self.disk
        a, b = dt2.one_form(m, disk_alpha), dt2.one_form(m, disk_beta)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", dt2.Dt2Warning)
            ref = dt2.covariant_derivative(m, a, b)
            out = [None, None]

            def run(i):
                out[i] = dt2.covariant_derivative(m, a, b)
            th = [threading.Thread(target=run, args=(i,)) for i in range(2)]
            for t in th:
                t.start()
            for t in th:
                t.join()
        for o in out:
            np.testing.assert_array_equal(o, ref)

    def test_struct_layout(self):
        # every struct the package mirrors has the C layout (sizeof and each field's offsetof)
        import subprocess
        import tempfile
        src = ['#include <stddef.h>', '#include <stdio.h>', '#include "dt2.h"', 'int main(void) {']
        want = []
        for cname, S in dt2._lib.STRUCTS.items():
            src.append(f'printf("%zu\\n", sizeof({cname}));')
            want.append(ctypes.sizeof(S))
            for f, _ in S._fields_:
                src.append(f'printf("%zu\\n", offsetof({cname}, {f}));')
                want.append(getattr(S, f).offset)
        src.append('return 0; }')
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "l.c"), "w") as fp:
                fp.write("\n".join(src))
            subprocess.run(["gcc", "-std=c11", "-I", os.path.join(ROOT, "core/include"), os.path.join(d, "l.c"),
                            "-o", os.path.join(d, "l")], check=True)
            got = [int(x) for x in subprocess.run([os.path.join(d, "l")], check=True, capture_output=True,
                                                  text=True).stdout.split()]
        self.assertEqual(got, want)

    def test_version(self):
        self.assertRegex(dt2.version(), r"^\d+\.\d+\.\d+$")
        self.assertEqual(dt2.__version__, dt2.version())


if __name__ == "__main__":
    unittest.main(verbosity=2)

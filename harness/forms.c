/* forms.c: discrete 1-forms alpha_e = int_e alpha by Gauss-Legendre, on segments or great-circle arcs. */
#include <math.h>
#include "dt2h.h"

void dt2h_gauss_legendre01(double t[DT2H_GL_POINTS], double w[DT2H_GL_POINTS])
{
    /* 8-point rule on [-1, 1], exact for degree 15 */
    static const double x[4] = {0.1834346424956498049394761, 0.5255324099163289858177390,
                                0.7966664774136267395915539, 0.9602898564975362316835609};
    static const double c[4] = {0.3626837833783619829651504, 0.3137066458778872873379622,
                                0.2223810344533744705443560, 0.1012285362903762591525314};
    for (int k = 0; k < 4; k++) {
        t[2 * k] = 0.5 * (1.0 - x[k]);
        t[2 * k + 1] = 0.5 * (1.0 + x[k]);
        w[2 * k] = w[2 * k + 1] = 0.5 * c[k];
    }
}

int dt2h_edge_integrals(const dt2_mesh *m, int sphere, dt2h_field_fn f, void *ctx,
                        double *out)
{
    dt2h_one_field F = {f, ctx};
    double *const o[1] = {out};
    if (!m || !f || !out) return DT2_ERROR(DT2_ERR_ARG, "dt2h_edge_integrals: NULL argument");
    return dt2h_edge_integrals_n(m, sphere, 1, dt2h_one_field_fn, &F, o);
}

int dt2h_edge_integrals_n(const dt2_mesh *m, int sphere, int n, dt2h_fields_fn f, void *ctx,
                          double *const *out)
{
    double t[DT2H_GL_POINTS], w[DT2H_GL_POINTS];
    if (!m || !f || !out || n < 1 || n > DT2H_MAX_FIELDS)
        return DT2_ERROR(DT2_ERR_ARG, "dt2h_edge_integrals: NULL argument or bad field count");
    for (int j = 0; j < n; j++)
        if (!out[j]) return DT2_ERROR(DT2_ERR_ARG, "dt2h_edge_integrals: NULL argument");
    dt2h_gauss_legendre01(t, w);
    for (int e = 0; e < m->ne; e++) {
        const double *p0 = m->pos + 3 * m->ev[2 * e], *q0 = m->pos + 3 * m->ev[2 * e + 1];
        double th = 0.0, s = 1.0, sum[DT2H_MAX_FIELDS] = {0.0}, p[3], q[3];
        double rp = sphere ? sqrt(p0[0] * p0[0] + p0[1] * p0[1] + p0[2] * p0[2]) : 1.0;
        double rq = sphere ? sqrt(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2]) : 1.0;
        for (int i = 0; i < 3; i++) p[i] = p0[i] / rp, q[i] = q0[i] / rq; /* onto the sphere */
        if (sphere) {
            double cr[3] = {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2],
                            p[0] * q[1] - p[1] * q[0]};
            th = atan2(sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]),
                       p[0] * q[0] + p[1] * q[1] + p[2] * q[2]);
            s = sin(th);
            if (!(s > 1e-14))
                return DT2_ERROR(DT2_ERR_MESH, "edge %d (%d -> %d): endpoints coincide or are antipodal on the sphere",
                                  e, m->ev[2 * e], m->ev[2 * e + 1]);
        }
        for (int k = 0; k < DT2H_GL_POINTS; k++) {
            double x[3], dx[3], v[DT2H_MAX_FIELDS][3];
            if (sphere) {
                /* slerp: x(t) = (sin((1-t) th) p + sin(t th) q) / sin th */
                double a = sin((1.0 - t[k]) * th) / s, b = sin(t[k] * th) / s;
                double da = -th * cos((1.0 - t[k]) * th) / s, db = th * cos(t[k] * th) / s;
                for (int i = 0; i < 3; i++) {
                    x[i] = a * p[i] + b * q[i];
                    dx[i] = da * p[i] + db * q[i];
                }
            } else {
                for (int i = 0; i < 3; i++) {
                    x[i] = p[i] + t[k] * (q[i] - p[i]);
                    dx[i] = q[i] - p[i];
                }
            }
            f(x, v, ctx);
            for (int j = 0; j < n; j++) {
                double d = v[j][0] * dx[0] + v[j][1] * dx[1] + v[j][2] * dx[2];
                if (!isfinite(d))
                    return DT2_ERROR(DT2_ERR_NUMERIC, "field is not finite at (%.6g, %.6g, %.6g) on edge %d",
                                      x[0], x[1], x[2], e);
                sum[j] += w[k] * d;
            }
        }
        for (int j = 0; j < n; j++) out[j][e] = sum[j];
    }
    return DT2_OK;
}

int dt2h_case_forms(const dt2_mesh *m, const dt2h_case *c, double *const out[3], int *failed)
{
    int sphere, status;
    *failed = -1;
    if (!m || !c || !out) return DT2_ERROR(DT2_ERR_ARG, "dt2h_case_forms: NULL argument");
    sphere = c->frame == DT2H_SPHERICAL;
    if (dt2h_cases_forms(m, &c, 1, out) == DT2_OK) return DT2_OK;
    /* the one-pass error may name another field or edge than the field-by-field passes */
    dt2_error_clear();
    for (int k = 0; k < 3; k++) {
        dt2h_field_ctx F1 = {c, k};
        if ((status = dt2h_edge_integrals(m, sphere, dt2h_field_ambient, &F1, out[k])) != DT2_OK) {
            *failed = k;
            return status;
        }
    }
    return DT2_OK;
}

int dt2h_cases_forms(const dt2_mesh *m, const dt2h_case *const *c, int nc, double *const *out)
{
    dt2h_cases_ctx F;
    if (!m || !c || !out || nc < 1 || nc > DT2H_MAX_CASES_PASS)
        return DT2_ERROR(DT2_ERR_ARG, "dt2h_cases_forms: NULL argument or bad case count");
    int st = dt2h_cases_ctx_init(&F, c, nc);
    if (st != DT2_OK) return st;
    return dt2h_edge_integrals_n(m, c[0]->frame == DT2H_SPHERICAL, 3 * nc, dt2h_cases_fields_ambient, &F, out);
}

/* field.c: analytic fields of a case, nabla_beta alpha = beta^b (d_b alpha_a + Gamma terms), exact tensor G. */
#include <math.h>
#include <matheval.h>
#include <stddef.h>
#include <string.h>
#include "dt2h.h"

static char *vars[2][2] = {{"x", "y"}, {"theta", "phi"}};
_Static_assert(offsetof(dt2h_case, dex) == offsetof(dt2h_case, expr) + 6 * sizeof(dt2h_expr),
               "expr[6 + 2a + b] is dex[a][b]");

static void expr_init(dt2h_expr *x, void *ev, int frame, int index)
{
    char **names;
    int nn, other = 0;
    memset(x, 0, sizeof *x);
    x->ev = ev;
    x->same = index;
    evaluator_get_variables(ev, &names, &nn);
    for (int j = 0; j < nn; j++)
        other |= strcmp(names[j], vars[frame][0]) && strcmp(names[j], vars[frame][1]);
    for (int k = 0; k < 2; k++) {
        int used = other;
        for (int j = 0; j < nn; j++) used |= !strcmp(names[j], vars[frame][k]);
        if (used) x->var[x->nvar] = k, x->names[x->nvar++] = vars[frame][k];
    }
    if (x->nvar == 0) x->cst = evaluator_evaluate(ev, 0, NULL, NULL);
    x->ident = x->nvar == 1 && !strcmp(evaluator_get_string(ev), x->names[0]);
}

void dt2h_case_prepare(dt2h_case *c)
{
    for (int i = 0; i < 6; i++) {
        dt2h_expr *x = &c->expr[i];
        expr_init(x, c->ev[i / 2][i % 2], c->frame, i);
        for (int j = 0; j < i && x->same == i; j++) /* the same text: the same tree */
            if (!strcmp(c->src[j / 2][j % 2], c->src[i / 2][i % 2])) x->same = c->expr[j].same;
    }
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            expr_init(&c->dex[a][b], c->dalpha[a][b], c->frame, 6 + 2 * a + b);
            if (a == 1 && !strcmp(c->src[DT2H_ALPHA][0], c->src[DT2H_ALPHA][1]))
                c->dex[1][b].same = c->dex[0][b].same;
        }
}

static inline double ev(const dt2h_expr *x, const double q[2])
{
    double val[2] = {q[x->var[0]], q[x->var[1]]};
    if (x->ident) return val[0];
    return x->nvar ? evaluator_evaluate(x->ev, x->nvar, (char **)x->names, val) : x->cst;
}

/* The expressions of a case evaluated at one point, each text once. */
typedef struct {
    const dt2h_case *c;
    const double *q;
    unsigned have;            /* bit i: val[i] is set */
    double val[DT2H_NEXPR];
} point_memo;

static inline double memo_ev(point_memo *M, int i)
{
    const dt2h_expr *x = &M->c->expr[i];
    int r = x->same;
    if (!(M->have >> r & 1)) M->val[r] = ev(x, M->q), M->have |= 1u << r;
    return M->val[r];
}

static void eval_m(point_memo *M, int which, double v[2])
{
    for (int k = 0; k < 2; k++) v[k] = memo_ev(M, 2 * which + k);
}

static void dalpha_m(point_memo *M, double D[4])
{
    for (int i = 0; i < 4; i++) D[i] = memo_ev(M, 6 + i);
}

void dt2h_eval(const dt2h_case *c, int which, const double q[2], double v[2])
{
    point_memo M = {c, q, 0, {0}};
    eval_m(&M, which, v);
}

void dt2h_eval_dalpha(const dt2h_case *c, const double q[2], double D[4])
{
    point_memo M = {c, q, 0, {0}};
    dalpha_m(&M, D);
}

/* On the unit sphere, in the orthonormal frame (e_t, e_p):
 * nabla_{e_t} e_t = nabla_{e_t} e_p = 0, nabla_{e_p} e_t = cot t e_p,
 * nabla_{e_p} e_p = -cot t e_t, and e_p acts on functions as d_p / sin t. */
static void sphere_covariant_sc(double s, double ct, const double al[2], const double D[4],
                                const double be[2], double w[2])
{
    w[0] = be[0] * D[0] + be[1] * (D[1] / s - al[1] * ct);
    w[1] = be[0] * D[2] + be[1] * (D[3] / s + al[0] * ct);
}

void dt2h_sphere_covariant(double t, const double al[2], const double D[4],
                           const double be[2], double w[2])
{
    double s = sin(t);
    sphere_covariant_sc(s, cos(t) / s, al, D, be, w);
}

void dt2h_covariant(const dt2h_case *c, const double q[2], double w[2])
{
    double al[2], be[2], D[4];
    point_memo M = {c, q, 0, {0}};
    eval_m(&M, DT2H_ALPHA, al);
    eval_m(&M, DT2H_BETA, be);
    dalpha_m(&M, D);
    dt2h_covariant_of(c, q, al, be, D, w);
}

void dt2h_covariant_of(const dt2h_case *c, const double q[2], const double al[2],
                       const double be[2], const double D[4], double w[2])
{
    if (c->frame == DT2H_SPHERICAL) {
        dt2h_sphere_covariant(q[0], al, D, be, w);
    } else {
        w[0] = be[0] * D[0] + be[1] * D[1];
        w[1] = be[0] * D[2] + be[1] * D[3];
    }
}

void dt2h_coords(int frame, const double x[3], double q[2])
{
    if (frame == DT2H_SPHERICAL) {
        q[0] = atan2(hypot(x[0], x[1]), x[2]);
        q[1] = atan2(x[1], x[0]);
    } else {
        q[0] = x[0];
        q[1] = x[1];
    }
}

/* e_theta, e_phi from cos and sin of theta and phi */
static void sphere_frame_sc(double ct, double st, double cp, double sp, double e0[3], double e1[3])
{
    e0[0] = ct * cp, e0[1] = ct * sp, e0[2] = -st;
    e1[0] = -sp, e1[1] = cp, e1[2] = 0.0;
}

void dt2h_frame_vectors(int frame, const double q[2], double e0[3], double e1[3])
{
    if (frame == DT2H_SPHERICAL) {
        sphere_frame_sc(cos(q[0]), sin(q[0]), cos(q[1]), sin(q[1]), e0, e1);
    } else {
        e0[0] = 1.0, e0[1] = 0.0, e0[2] = 0.0;
        e1[0] = 0.0, e1[1] = 1.0, e1[2] = 0.0;
    }
}

void dt2h_field_ambient(const double x[3], double v[3], void *ctx)
{
    const dt2h_field_ctx *F = ctx;
    double q[2], c2[2], e0[3], e1[3];
    dt2h_coords(F->c->frame, x, q);
    dt2h_eval(F->c, F->which, q, c2);
    dt2h_frame_vectors(F->c->frame, q, e0, e1);
    for (int i = 0; i < 3; i++) v[i] = c2[0] * e0[i] + c2[1] * e1[i];
}

/* Expression i of a case as a key: its kind (0: a field component, 1 + b: d alpha_a / d var_b)
 * and its source text (for a derivative, that of alpha_a). */
static int expr_kind(int i) { return i < 6 ? 0 : 1 + (i - 6) % 2; }
static const char *expr_text(const dt2h_case *c, int i)
{
    return i < 6 ? c->src[i / 2][i % 2] : c->src[DT2H_ALPHA][(i - 6) / 2];
}

int dt2h_cases_ctx_init(dt2h_cases_ctx *F, const dt2h_case *const *c, int nc)
{
    int repk[DT2H_MAX_SLOTS], repi[DT2H_MAX_SLOTS];
    if (!F || !c || nc < 1 || nc > DT2H_MAX_CASES_PASS)
        return DT2_ERROR(DT2_ERR_ARG, "dt2h_cases_forms: NULL argument or bad case count");
    for (int k = 1; k < nc; k++)
        if (c[k]->frame != c[0]->frame) return DT2_ERROR(DT2_ERR_ARG, "dt2h_cases_forms: cases of different frames");
    F->c = c, F->nc = nc, F->nslot = 0;
    for (int k = 0; k < nc; k++)
        for (int i = 0; i < DT2H_NEXPR; i++) {
            int s = 0;
            while (s < F->nslot && (expr_kind(repi[s]) != expr_kind(i) ||
                                    strcmp(expr_text(c[repk[s]], repi[s]), expr_text(c[k], i))))
                s++;
            if (s == F->nslot) repk[s] = k, repi[s] = i, F->rep[s] = &c[k]->expr[i], F->nslot++;
            F->slot[k][i] = (unsigned char)s;
        }
    return DT2_OK;
}

/* The slots of a dt2h_cases_ctx evaluated at one point, each once. */
typedef struct {
    const dt2h_cases_ctx *F;
    const double *q;
    unsigned char have[DT2H_MAX_SLOTS];
    double val[DT2H_MAX_SLOTS];
} slot_memo;

static inline double slot_ev(slot_memo *M, int k, int i)
{
    int s = M->F->slot[k][i];
    if (!M->have[s]) M->val[s] = ev(M->F->rep[s], M->q), M->have[s] = 1;
    return M->val[s];
}

static void slot_memo_init(slot_memo *M, const dt2h_cases_ctx *F, const double *q)
{
    M->F = F, M->q = q;
    memset(M->have, 0, (size_t)F->nslot);
}

/* The point x of the cases of F: its coordinates q (size 2), frame vectors e0, e1 and an empty memo. */
static void slot_memo_at(slot_memo *M, const dt2h_cases_ctx *F, const double x[3], double q[2],
                         double e0[3], double e1[3])
{
    dt2h_coords(F->c[0]->frame, x, q);
    dt2h_frame_vectors(F->c[0]->frame, q, e0, e1);
    slot_memo_init(M, F, q);
}

void dt2h_cases_fields_ambient(const double x[3], double v[][3], void *ctx)
{
    const dt2h_cases_ctx *F = ctx;
    double q[2], e0[3], e1[3];
    slot_memo M;
    slot_memo_at(&M, F, x, q, e0, e1);
    for (int k = 0; k < F->nc; k++)
        for (int j = 0; j < 3; j++) {
            double c2[2] = {slot_ev(&M, k, 2 * j), slot_ev(&M, k, 2 * j + 1)};
            for (int i = 0; i < 3; i++) v[3 * k + j][i] = c2[0] * e0[i] + c2[1] * e1[i];
        }
}

void dt2h_cases_omega_ambient(const double x[3], double v[][3], void *ctx)
{
    const dt2h_cases_ctx *F = ctx;
    double q[2], e0[3], e1[3];
    slot_memo M;
    slot_memo_at(&M, F, x, q, e0, e1);
    for (int k = 0; k < F->nc; k++) {
        double c2[2] = {slot_ev(&M, k, 2 * DT2H_OMEGA), slot_ev(&M, k, 2 * DT2H_OMEGA + 1)};
        for (int i = 0; i < 3; i++) v[k][i] = c2[0] * e0[i] + c2[1] * e1[i];
    }
}

/* G of the sphere at clamped q with cos and sin of q, from alpha and its partials there:
 * G = sum_b (nabla_{e_b} alpha) outer e_b. */
static void sphere_G(double ct, double st, double cp, double sp, const double al[2], const double D[4],
                     double G[9])
{
    double nt[2], np[2], n0[3], n1[3], e0[3], e1[3];
    /* nabla_{e_t} alpha and nabla_{e_p} alpha in frame components */
    const double et[2] = {1.0, 0.0}, ep[2] = {0.0, 1.0};
    sphere_covariant_sc(st, ct / st, al, D, et, nt);
    sphere_covariant_sc(st, ct / st, al, D, ep, np);
    sphere_frame_sc(ct, st, cp, sp, e0, e1);
    for (int i = 0; i < 3; i++) {
        n0[i] = nt[0] * e0[i] + nt[1] * e1[i];
        n1[i] = np[0] * e0[i] + np[1] * e1[i];
    }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) G[3 * i + j] = n0[i] * e0[j] + n1[i] * e1[j];
}

static void planar_G(const double D[4], double G[9])
{
    G[0] = D[0], G[1] = D[1], G[2] = 0.0;
    G[3] = D[2], G[4] = D[3], G[5] = 0.0;
    G[6] = 0.0, G[7] = 0.0, G[8] = 0.0;
}

/* the oracle's frame coordinates of x: polar angles closer than DT2H_POLE_EPS to a pole clamped */
static void oracle_coords(int frame, const double x[3], double q[2])
{
    const double pi = 3.14159265358979323846;
    dt2h_coords(frame, x, q);
    if (frame == DT2H_SPHERICAL) q[0] = fmin(fmax(q[0], DT2H_POLE_EPS), pi - DT2H_POLE_EPS);
}

void dt2h_oracle_grad(const double x[3], double G[9], void *ctx)
{
    const dt2h_case *c = ctx;
    double q[2], D[4];
    oracle_coords(c->frame, x, q);
    point_memo M = {c, q, 0, {0}};
    dalpha_m(&M, D);
    if (c->frame == DT2H_SPHERICAL) {
        double al[2];
        eval_m(&M, DT2H_ALPHA, al);
        sphere_G(cos(q[0]), sin(q[0]), cos(q[1]), sin(q[1]), al, D, G);
    } else {
        planar_G(D, G);
    }
}

void dt2h_cases_oracle_grad(const double x[3], int n, double (*G)[9], void *ctx)
{
    const dt2h_cases_ctx *F = ctx;
    int sphere = F->c[0]->frame == DT2H_SPHERICAL;
    double q[2], ct = 0.0, st = 0.0, cp = 0.0, sp = 0.0;
    slot_memo M;
    oracle_coords(F->c[0]->frame, x, q);
    if (sphere) ct = cos(q[0]), st = sin(q[0]), cp = cos(q[1]), sp = sin(q[1]);
    slot_memo_init(&M, F, q);
    for (int k = 0; k < n && k < F->nc; k++) {
        double D[4], al[2];
        for (int i = 0; i < 4; i++) D[i] = slot_ev(&M, k, 6 + i);
        if (sphere) {
            for (int a = 0; a < 2; a++) al[a] = slot_ev(&M, k, a);
            sphere_G(ct, st, cp, sp, al, D, G[k]);
        } else {
            planar_G(D, G[k]);
        }
    }
}

int dt2h_cases_oracle(const dt2_mesh *m, const dt2h_case *const *c, int nc, dt2_tensor **T)
{
    dt2h_cases_ctx F;
    int st = dt2h_cases_ctx_init(&F, c, nc);
    if (st != DT2_OK) return st;
    dt2_oracle_n orc = {dt2h_cases_oracle_grad, &F};
    return dt2_tensor_oracle_n(m, &orc, nc, T);
}

void dt2h_one_field_fn(const double x[3], double v[][3], void *ctx)
{
    const dt2h_one_field *F = ctx;
    F->f(x, v[0], F->ctx);
}

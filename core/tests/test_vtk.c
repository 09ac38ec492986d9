/* test_vtk.c: dt2_vtk_write: layout and values of a written file (re-read here), Whitney samples of
 * a constant 1-form, refusal of bad names / non-finite values without leaving a file. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include "util_mesh.h"

/* Edge integrals of the constant 1-form c.x over straight edges. */
static void const_form(const dt2_mesh *m, const double c[3], double *a)
{
    for (int e = 0; e < m->ne; e++) {
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        a[e] = c[0] * (q[0] - p[0]) + c[1] * (q[1] - p[1]) + c[2] * (q[2] - p[2]);
    }
}

/* Find "KEY NAME" in the file and read the next n*k doubles after the header line(s). */
static int read_block(const char *path, const char *head, int skip_lookup, int n, double *x)
{
    FILE *fp = fopen(path, "r");
    char line[512];
    int found = 0, i;
    if (!fp) return -1;
    while (fgets(line, sizeof line, fp))
        if (!strncmp(line, head, strlen(head))) { found = 1; break; }
    if (found && skip_lookup && !fgets(line, sizeof line, fp)) found = 0;
    for (i = 0; found && i < n; i++)
        if (fscanf(fp, "%lf", x + i) != 1) found = 0;
    fclose(fp);
    return found ? 0 : -1;
}

static void test_write_read(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_disk(6, 0.2, 0, 7);
    double c[3] = {0.3, -1.2, 0.0}, *a = malloc(m->ne * sizeof(double));
    double *s = malloc(m->nv * sizeof(double)), *fv = malloc(3 * m->nf * sizeof(double));
    double *back = malloc((4 * m->nf + m->nv) * sizeof(double)), *fs = malloc(m->nf * sizeof(double));
    char path[] = "/tmp/dt2_test_vtk_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    const_form(m, c, a);
    for (int v = 0; v < m->nv; v++) s[v] = m->pos[3 * v];
    for (int f = 0; f < m->nf; f++) fs[f] = f;
    dt2_vtk_array arr[3] = {{"x", DT2_VTK_POINT_SCALAR, s}, {"alpha", DT2_VTK_FORM, a},
                            {"id", DT2_VTK_CELL_SCALAR, fs}};
    assert_int_equal(dt2_vtk_write(path, m, "test", 3, arr), DT2_OK);
    /* the constant form is reproduced exactly by the Whitney interpolant at every barycenter */
    assert_int_equal(read_block(path, "VECTORS alpha", 0, 3 * m->nf, back), 0);
    for (int f = 0; f < m->nf; f++)
        for (int k = 0; k < 3; k++) assert_true(fabs(back[3 * f + k] - c[k]) < 1e-7);
    double nrm = sqrt(c[0] * c[0] + c[1] * c[1]);
    assert_int_equal(read_block(path, "SCALARS alpha_norm", 1, m->nv, back), 0);
    for (int v = 0; v < m->nv; v++) assert_true(fabs(back[v] - nrm) < 1e-7);
    assert_int_equal(read_block(path, "SCALARS x", 1, m->nv, back), 0);
    for (int v = 0; v < m->nv; v++) assert_true(fabs(back[v] - s[v]) < 1e-8);
    assert_int_equal(read_block(path, "SCALARS id", 1, m->nf, back), 0);
    for (int f = 0; f < m->nf; f++) assert_true(back[f] == f);
    assert_int_equal(read_block(path, "CELLS", 0, 4 * m->nf, back), 0);
    for (int f = 0; f < m->nf; f++) {
        assert_true(back[4 * f] == 3);
        for (int k = 0; k < 3; k++) assert_true(back[4 * f + 1 + k] == m->fv[3 * f + k]);
    }
    remove(path);
    free(a); free(s); free(fv); free(back); free(fs);
    dt2_mesh_free(&m);
}

static void test_refusals(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_square(4, 0.0, 0, 1);
    double *s = calloc(m->nv, sizeof(double));
    const char *path = "/tmp/dt2_test_vtk_refused.vtk";
    remove(path);
    dt2_vtk_array bad_name = {"two words", DT2_VTK_POINT_SCALAR, s};
    assert_int_equal(dt2_vtk_write(path, m, "t", 1, &bad_name), DT2_ERR_ARG);
    dt2_vtk_array bad_kind = {"k", 99, s};
    assert_int_equal(dt2_vtk_write(path, m, "t", 1, &bad_kind), DT2_ERR_ARG);
    s[3] = NAN;
    dt2_vtk_array nan_arr = {"s", DT2_VTK_POINT_SCALAR, s};
    assert_int_equal(dt2_vtk_write(path, m, "t", 1, &nan_arr), DT2_ERR_NUMERIC);
    assert_true(strstr(dt2_last_error(), "non-finite") != NULL);
    assert_true(access(path, F_OK) != 0);
    char tmp[256];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    assert_true(access(tmp, F_OK) != 0);
    assert_int_equal(dt2_vtk_write("/nonexistent-dir/x.vtk", m, "t", 0, NULL), DT2_ERR_IO);
    free(s);
    dt2_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_write_read),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_harness_cases.c: case files: the Fig. 7 set loads, bad files are refused with file:line and the problem. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "dt2h.h"
#include "dt2h_test.h"

#define DATA "harness/tests/data/"

static void assert_contains(const char *hay, const char *needle)
{
    if (!strstr(hay, needle)) {
        print_error("message '%s' does not contain '%s'\n", hay, needle);
        fail();
    }
}

/* Write text to a fresh temporary file; returns its path (static buffer). */
static const char *tmpfile_with(const char *text)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/dt2h_test_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
    return path;
}

static void test_fig7_set(void **state)
{
    (void)state;
    static const struct {
        const char *file, *domain, *color;
        int frame, fig7;
    } T[] = {
        {"disk-blue", "disk", "blue", DT2H_CARTESIAN, 1},
        {"disk-pink", "disk", "pink", DT2H_CARTESIAN, 1},
        {"disk-yellow", "disk", "yellow", DT2H_CARTESIAN, 1},
        {"disk-green", "disk", "green", DT2H_CARTESIAN, 1},
        {"concave-blue", "concave", "blue", DT2H_CARTESIAN, 1},
        {"concave-pink", "concave", "pink", DT2H_CARTESIAN, 1},
        {"concave-yellow", "concave", "yellow", DT2H_CARTESIAN, 1},
        {"concave-green", "concave", "green", DT2H_CARTESIAN, 1},
        {"sphere-blue", "sphere", "blue", DT2H_SPHERICAL, 1},
        {"sphere-pink", "sphere", "pink", DT2H_SPHERICAL, 1},
        {"sphere-yellow", "sphere", "yellow", DT2H_SPHERICAL, 1},
        {"fig1-pink", "concave", "pink", DT2H_CARTESIAN, 0},
    };
    for (size_t i = 0; i < sizeof T / sizeof T[0]; i++) {
        char path[128];
        dt2h_case *c = NULL;
        snprintf(path, sizeof path, "cases/%s.ini", T[i].file);
        int st = dt2h_case_load(path, &c);
        if (st != DT2_OK) print_error("%s: %s\n", path, dt2_last_error());
        assert_int_equal(st, DT2_OK);
        assert_non_null(c);
        assert_string_equal(c->name, T[i].file);
        assert_string_equal(c->domain, T[i].domain);
        assert_string_equal(c->color, T[i].color);
        assert_int_equal(c->frame, T[i].frame);
        assert_int_equal(c->fig7, T[i].fig7);
        assert_true(strlen(c->label) > 0);
        /* a stricter tolerance still passes: the answers are exact */
        assert_int_equal(dt2h_case_check(c, 1e-12), DT2_OK);
        dt2h_case_free(&c);
        assert_null(c);
    }
}

static void test_bad_files(void **state)
{
    (void)state;
    static const struct {
        const char *file, *msg;
    } T[] = {
        {"bad_malformed.ini", "bad_malformed.ini:10: malformed line"},
        {"bad_unknown_key.ini", "bad_unknown_key.ini:11: unknown key 'z' in [alpha]"},
        {"bad_unknown_section.ini", "bad_unknown_section.ini:12: unknown section [gamma]"},
        {"bad_expression.ini", "bad_expression.ini:9: [alpha] x: cannot parse expression 'sin(2x)'"},
        {"bad_unknown_variable.ini", "bad_unknown_variable.ini:9: [alpha] x: unknown variable 'z'"},
        {"bad_missing_field.ini", "bad_missing_field.ini:12: [beta] is missing key 'y'"},
        {"bad_missing_label.ini", "bad_missing_label.ini:1: [case] is missing key 'label'"},
        {"bad_missing_section.ini", "bad_missing_section.ini: missing section [omega]"},
        {"bad_frame_key.ini", "bad_frame_key.ini:10: key 'theta' in [alpha] does not belong to frame cartesian"},
        {"bad_domain.ini", "bad_domain.ini:3: unknown domain 'torus'"},
        {"bad_duplicate_key.ini", "bad_duplicate_key.ini:11: duplicate key 'x' in [alpha]"},
        {"bad_sphere_cartesian.ini", "bad_sphere_cartesian.ini:4: domain 'sphere' needs frame = spherical"},
        {"bad_nan.ini", "bad_nan.ini: alpha is not finite at (x,y) = "},
        {"bad_omega_transposed.ini", "bad_omega_transposed.ini: omega disagrees with nabla_beta alpha at (x,y) = "},
        {"bad_sphere_coordinate_dphi.ini",
         "bad_sphere_coordinate_dphi.ini: omega disagrees with nabla_beta alpha at (theta,phi) = "},
        /* issue 10: wrong omegas that vanish on the old 33 sample points */
        {"bad_omega_radial.ini", "bad_omega_radial.ini: omega disagrees with nabla_beta alpha at (x,y) = "},
        {"bad_omega_ring.ini", "bad_omega_ring.ini: omega disagrees with nabla_beta alpha at (x,y) = "},
        {"bad_omega_cap.ini", "bad_omega_cap.ini: omega disagrees with nabla_beta alpha at (theta,phi) = "},
        {"no_such_file.ini", "no_such_file.ini: cannot open"},
    };
    for (size_t i = 0; i < sizeof T / sizeof T[0]; i++) {
        char path[128];
        dt2h_case *c = (dt2h_case *)&path; /* must be reset to NULL */
        snprintf(path, sizeof path, DATA "%s", T[i].file);
        int st = dt2h_case_load(path, &c);
        if (st >= 0) print_error("%s was accepted\n", path);
        assert_true(st < 0);
        assert_null(c);
        assert_contains(dt2_last_error(), T[i].msg);
        assert_null(strchr(dt2_last_error(), '\n')); /* one line */
    }
}

static void test_wrong_omega_message(void **state)
{
    (void)state;
    dt2h_case *c = NULL;
    assert_true(dt2h_case_load(DATA "bad_omega_transposed.ini", &c) < 0);
    const char *m = dt2_last_error();
    assert_contains(m, "case " DATA "bad_omega_transposed.ini: omega disagrees");
    assert_contains(m, "|diff| = 2.000e+00");   /* the worst point: omega_y = 0 against -2 */
    assert_contains(m, ", tolerance 2.000e-09");
    /* the worst point with both values (issue 10) */
    assert_contains(m, "(the worst of 4225 points): omega = (");
    assert_contains(m, "), nabla_beta alpha = (");
    /* the same file parses: only its answer is wrong */
    assert_int_equal(dt2h_case_parse(DATA "bad_omega_transposed.ini", &c), DT2_OK);
    assert_true(dt2h_case_check(c, 1e-9) < 0);
    dt2h_case_free(&c);
}

static void test_small_perturbation_refused(void **state)
{
    (void)state;
    const char *good =
        "[case]\nname = p\ndomain = disk\nframe = cartesian\nlabel = l\ncolor = pink\n"
        "[alpha]\nx = -2*x*y\ny = -x^2\n[beta]\nx = 1\ny = 0\n[omega]\nx = -2*y\ny = -2*x\n";
    const char *bad =
        "[case]\nname = p\ndomain = disk\nframe = cartesian\nlabel = l\ncolor = pink\n"
        "[alpha]\nx = -2*x*y\ny = -x^2\n[beta]\nx = 1\ny = 0\n[omega]\nx = -2*y\ny = -2*x + 1e-6\n";
    dt2h_case *c = NULL;
    const char *p = tmpfile_with(good);
    assert_int_equal(dt2h_case_load(p, &c), DT2_OK);
    dt2h_case_free(&c);
    remove(p);
    p = tmpfile_with(bad);
    assert_true(dt2h_case_load(p, &c) < 0);
    assert_contains(dt2_last_error(), "|diff| = 1.000e-06");
    remove(p);
}

static void test_comments_and_user_case(void **state)
{
    (void)state;
    dt2h_case *c = NULL;
    assert_int_equal(dt2h_case_load(DATA "good_comments.ini", &c), DT2_OK);
    assert_string_equal(c->name, "user-grad");
    assert_string_equal(c->color, "#1f77b4");
    assert_string_equal(c->domain, "concave");
    assert_int_equal(c->fig7, 1); /* default */
    assert_int_equal(c->line[DT2H_OMEGA][1], 21);
    double q[2] = {0.3, -0.7}, v[2];
    dt2h_eval(c, DT2H_ALPHA, q, v);
    assert_near(v[0], 2 * 0.3 * -0.7, 1e-15);
    assert_near(v[1], 0.09, 1e-15);
    dt2h_case_free(&c);
    dt2h_case_free(&c); /* NULL-safe */
    dt2h_case_free(NULL);
}

static void test_generated_errors(void **state)
{
    (void)state;
    static const struct {
        const char *text, *msg;
    } T[] = {
        {"x = 1\n", ":1: key 'x' outside any section"},
        {"[case]\nname = a b\ndomain = disk\nframe = cartesian\nlabel = l\ncolor = c\n"
         "[alpha]\nx=1\ny=1\n[beta]\nx=1\ny=1\n[omega]\nx=0\ny=0\n",
         ":2: name 'a b' is not a token"},
        {"[case]\nname = a\ndomain = disk\nframe = polar\nlabel = l\ncolor = c\n", ":4: unknown frame 'polar'"},
        {"[case]\nname = a\ndomain = disk\nframe = cartesian\nlabel = l\ncolor = c\nfig7 = maybe\n"
         "[alpha]\nx=1\ny=1\n[beta]\nx=1\ny=1\n[omega]\nx=0\ny=0\n",
         ":7: fig7 must be yes or no"},
        {"[case]\nname = a\ndomain = disk\nframe = cartesian\nlabel = l\ncolor = c\n"
         "[alpha]\nx=\ny=1\n", ":8: empty value for key 'x' in [alpha]"},
        {"[case]\nname = a\n[case]\n", ":3: duplicate section [case]"},
        {"[case]\nunknownkey = 3\n", ":2: unknown key 'unknownkey' in [case]"},
        {"[case\nname = a\n", ":1: malformed line"},
        {"[case]\nname = a\ndomain = sphere\nframe = spherical\nlabel = l\ncolor = c\n"
         "[alpha]\ntheta = sin(theta)\nphi = x\n[beta]\ntheta=1\nphi=0\n[omega]\ntheta=0\nphi=0\n",
         ":9: [alpha] phi: unknown variable 'x' (frame spherical has theta, phi)"},
        {"[case]\nname = a\ndomain = sphere\nframe = spherical\nlabel = l\ncolor = c\n"
         "[alpha]\nx = 1\n", ":8: key 'x' in [alpha] does not belong to frame spherical"},
        {"[case]\nname = a\ndomain = disk\nframe = cartesian\nlabel = l\ncolor = c\n"
         "[alpha]\nx = 1 +\ny = 1\n[beta]\nx=1\ny=1\n[omega]\nx=0\ny=0\n",
         ":8: [alpha] x: cannot parse expression '1 +'"},
    };
    for (size_t i = 0; i < sizeof T / sizeof T[0]; i++) {
        dt2h_case *c = NULL;
        const char *p = tmpfile_with(T[i].text);
        int st = dt2h_case_load(p, &c);
        if (st >= 0) print_error("case %zu accepted\n", i);
        assert_true(st < 0);
        assert_null(c);
        assert_contains(dt2_last_error(), p);
        assert_contains(dt2_last_error(), T[i].msg);
        remove(p);
    }
}

static void test_long_line(void **state)
{
    (void)state;
    char text[1024];
    int n = snprintf(text, sizeof text, "[case]\nname = a\n[alpha]\nx = 0");
    for (int k = 0; k < 120; k++) n += snprintf(text + n, sizeof text - (size_t)n, "+x");
    snprintf(text + n, sizeof text - (size_t)n, "\n");
    dt2h_case *c = NULL;
    const char *p = tmpfile_with(text);
    assert_true(dt2h_case_load(p, &c) < 0);
    assert_contains(dt2_last_error(), ":4: line too long");
    remove(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fig7_set),
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_wrong_omega_message),
        cmocka_unit_test(test_small_perturbation_refused),
        cmocka_unit_test(test_comments_and_user_case),
        cmocka_unit_test(test_generated_errors),
        cmocka_unit_test(test_long_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* main.c: harness run|check: one case on one mesh, omega_h = nabla_beta alpha per variant, as TSV or JSON. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dt2h.h"

static const char usage_text[] =
    "usage: harness run --case FILE --mesh FILE.off --variant full|mean|oracle|all\n"
    "                   [--family NAME] [--level N] [--format tsv|json] [--header]\n"
    "       harness check --case FILE\n"
    "       harness --help\n"
    "\n"
    "run    reads the case (refused unless its omega equals nabla_beta alpha), reads\n"
    "       the mesh, integrates alpha, beta and the exact omega along every edge,\n"
    "       computes omega_h = nabla_beta alpha with each variant (all: full, mean,\n"
    "       oracle, with M^Id factorized once) and prints one row per variant:\n"
    "       case family level variant nv ne nf h_mean err_mass err_l2 err_edge_l2\n"
    "       err_edge_max t_load t_patches t_assembly t_factor t_solve ngrown\n"
    "       (--header: a header line first; level -1 and family = the case's domain\n"
    "       unless given; errors are relative; times in seconds).\n"
    "check  reads the case and checks its omega only.\n"
    "\n"
    "exit status: 0 ok, 1 bad case, mesh or failed run (one line on stderr), 2 bad usage.\n"
    "Case files: see cases/README.md.\n";

static int usage(const char *msg, const char *arg)
{
    if (msg) fprintf(stderr, "harness: %s%s%s\n", msg, arg ? ": " : "", arg ? arg : "");
    fputs(usage_text, stderr);
    return 2;
}

/* Fetch the value of option argv[*i] (either "--opt=value" or "--opt value"). */
static const char *value_of(int argc, char **argv, int *i, const char *opt)
{
    size_t n = strlen(opt);
    const char *a = argv[*i];
    if (strncmp(a, opt, n) != 0) return NULL;
    if (a[n] == '=') return a + n + 1;
    if (a[n] != '\0') return NULL;
    if (*i + 1 >= argc) return "";
    return argv[++*i];
}

static int is_opt(const char *a, const char *opt)
{
    size_t n = strlen(opt);
    return strncmp(a, opt, n) == 0 && (a[n] == '\0' || a[n] == '=');
}

static int cmd_check(int argc, char **argv)
{
    const char *casep = NULL;
    for (int i = 2; i < argc; i++) {
        if (is_opt(argv[i], "--case")) casep = value_of(argc, argv, &i, "--case");
        else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            fputs(usage_text, stdout);
            return 0;
        } else return usage("unknown argument", argv[i]);
    }
    if (!casep || !*casep) return usage("check needs --case FILE", NULL);
    dt2h_case *c = NULL;
    if (dt2h_case_load(casep, &c) != DT2_OK) return 1;
    printf("case %s: ok (%s, domain %s, frame %s)\n", casep, c->name, c->domain,
           c->frame == DT2H_SPHERICAL ? "spherical" : "cartesian");
    dt2h_case_free(&c);
    return 0;
}

static int cmd_run(int argc, char **argv)
{
    const char *casep = NULL, *meshp = NULL, *var = NULL, *family = NULL, *lev = NULL,
               *fmt = "tsv";
    int header = 0, level = -1, mask = 0, format = DT2H_TSV;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (is_opt(a, "--case")) casep = value_of(argc, argv, &i, "--case");
        else if (is_opt(a, "--mesh")) meshp = value_of(argc, argv, &i, "--mesh");
        else if (is_opt(a, "--variant")) var = value_of(argc, argv, &i, "--variant");
        else if (is_opt(a, "--family")) family = value_of(argc, argv, &i, "--family");
        else if (is_opt(a, "--level")) lev = value_of(argc, argv, &i, "--level");
        else if (is_opt(a, "--format")) fmt = value_of(argc, argv, &i, "--format");
        else if (!strcmp(a, "--header")) header = 1;
        else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(usage_text, stdout);
            return 0;
        } else return usage("unknown argument", a);
    }
    if (!casep || !*casep) return usage("run needs --case FILE", NULL);
    if (!meshp || !*meshp) return usage("run needs --mesh FILE.off", NULL);
    if (!var || !*var) return usage("run needs --variant full|mean|oracle|all", NULL);
    if (!strcmp(var, "all")) mask = 7;
    else {
        int v = dt2_variant_from_name(var);
        if (v < 0 || v > 2) return usage("unknown variant (expected full, mean, oracle, all)", var);
        mask = 1 << v;
    }
    if (!strcmp(fmt, "tsv")) format = DT2H_TSV;
    else if (!strcmp(fmt, "json")) format = DT2H_JSON;
    else return usage("unknown format (expected tsv, json)", fmt);
    if (lev) {
        char *end;
        errno = 0;
        long l = strtol(lev, &end, 10);
        if (!*lev || *end || errno || l < -1 || l > INT_MAX)
            return usage("--level needs an integer >= -1", lev);
        level = (int)l;
    }
    if (family) {
        int ok = *family && strlen(family) < 64;
        for (const char *p = family; ok && *p; p++)
            ok = (*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                 (*p >= '0' && *p <= '9') || strchr("_.-", *p);
        if (!ok) return usage("--family needs a token of [A-Za-z0-9_.-]", family);
    }

    dt2h_case *c = NULL;
    dt2_mesh *m = NULL;
    dt2h_row rows[3];
    int nrows = 0, rc = 1;
    dt2_error_set_quiet(1); /* library messages are re-issued with context */
    if (dt2h_case_load(casep, &c) == DT2_OK) {
        double t0 = dt2h_now();
        int st = dt2_mesh_read(meshp, &m);
        double t_load = dt2h_now() - t0;
        if (st < 0 || !m) {
            const char *msg = dt2_last_error();
            if (strstr(msg, meshp)) /* the reader's line already names the file */
                dt2h_error(st < 0 ? st : DT2_ERR_IO, "mesh %s", msg);
            else
                dt2h_error(st < 0 ? st : DT2_ERR_IO, "mesh %s: %s", meshp, msg);
        } else {
            if (st > 0) {
                const char *msg = dt2_last_error();
                fprintf(stderr, "harness: warning: mesh %s%s%s\n", strstr(msg, meshp) ? "" : meshp,
                        strstr(msg, meshp) ? "" : ": ", msg);
            }
            if (dt2h_run(c, m, meshp, family, level, t_load, mask, rows, &nrows) == DT2_OK &&
                dt2h_rows_print(stdout, format, header, rows, nrows) == DT2_OK &&
                fflush(stdout) == 0)
                rc = 0;
        }
    }
    dt2_mesh_free(&m);
    dt2h_case_free(&c);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 2) return usage("missing command", NULL);
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        fputs(usage_text, stdout);
        return 0;
    }
    if (!strcmp(argv[1], "run")) return cmd_run(argc, argv);
    if (!strcmp(argv[1], "check")) return cmd_check(argc, argv);
    return usage("unknown command", argv[1]);
}

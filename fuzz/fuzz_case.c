/* fuzz_case.c: libFuzzer target for the case (INI + libmatheval) reader: dt2h_case_parse, then
 * the fields and nabla_beta alpha evaluated at the small sample set (the full omega check,
 * 5k points, is too slow per input; the check's code path is the same evaluations). */
#include "dt2h.h"
#include "fuzz_util.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc; (void)argv;
    dt2fz_init("case", ".ini");
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = dt2fz_write(data, size);
    dt2h_case *c = NULL;
    int st = dt2h_case_parse(path, &c);
    if (st != DT2_OK && c) abort();
    if (st == DT2_OK) {
        double pts[2 * DT2H_MAX_SAMPLES], v[2], w[2], D[4];
        int n = dt2h_case_samples(c, pts);
        if (!c->name || !c->domain || n < 1) abort();
        for (int i = 0; i < n; i++) {
            for (int f = 0; f < 3; f++) dt2h_eval(c, f, pts + 2 * i, v);
            dt2h_eval_dalpha(c, pts + 2 * i, D);
            dt2h_covariant(c, pts + 2 * i, w);
        }
    }
    dt2h_case_free(&c);
    unlink(path);
    return 0;
}

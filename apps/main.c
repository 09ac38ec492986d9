/* main.c: dt2-apps, the single-case driver of the applications: heat geodesics, -div(sigma grad u) = f, ellipticity, Lie bracket. */
#include "dt2apps.h"

int main(int argc, char **argv)
{
    opts o;
    da_parse(argc, argv, &o);
    if (!strcmp(o.cmd, "heat")) return da_cmd_heat(&o);
    if (!strcmp(o.cmd, "poisson")) return da_cmd_poisson(&o);
    if (!strcmp(o.cmd, "ellipticity")) return da_cmd_ellipticity(&o);
    if (!strcmp(o.cmd, "bracket")) return da_cmd_bracket(&o);
    fprintf(stderr, "dt2-apps: unknown command '%s'\n", o.cmd);
    da_usage();
    return 2;
}

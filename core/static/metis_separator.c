/* metis_separator.c: METIS_ComputeVertexSeparator (METIS 5.1 API) over Scotch's public graph
 * ordering, for fully static programs only (libdt2metis.a; docs/install.md, "Static links").
 *
 * Why: Debian ships METIS as a shared library only, and CHOLMOD's archive references
 * METIS_NodeND and METIS_ComputeVertexSeparator.  Scotch's METIS v5 emulation
 * (libscotchmetisv5.a, in libscotch-dev) provides METIS_NodeND but not the separator; this file
 * is that one missing function, computed by Scotch's vertex separator (one level of Scotch's
 * nested dissection: multilevel separation with vertex FM refinement), so CHOLMOD's
 * nested-dissection ordering (cholmod_nested_dissection, cholmod_bisect) works in a static
 * program.  Not part of libdt2 (its symbols are METIS's, not dt2_).
 *
 * Contract (METIS 5.1): part[i] = 0 or 1 (the two sides) or 2 (the separator); no edge joins a
 * vertex of side 0 to one of side 1 (checked before returning; METIS_ERROR if violated);
 * *sepsize = the separator's weight (vertex count when vwgt is NULL).  options may be NULL;
 * of METIS's options only METIS_OPTION_NUMBERING (0 or 1) is honoured (Scotch's own strategy
 * stands for the others).  Deterministic: one graph gives one separator, call after call and
 * process after process (Scotch runs in a context of its own with its deterministic option and a
 * fixed seed; without it, 1 call in ~100 gave the same graph another separator).  Returns
 * METIS_OK, METIS_ERROR_INPUT, METIS_ERROR_MEMORY or METIS_ERROR. */
#include <stdio.h>    /* scotch.h uses FILE */
#include <stdlib.h>
#include <metis.h>
#include <scotch.h>

_Static_assert(sizeof(idx_t) == sizeof(SCOTCH_Num), "METIS idx_t and SCOTCH_Num must be the same size");

/* One level of nested dissection for every graph size (Scotch's default strategy does not
 * split graphs of 120 vertices or fewer), the separator and the two sides each one column
 * block (simple orderings): so the column-block tree names the sides and the separator. */
#define SEP_STRAT "n{sep=/(levl<1)?m{rat=0.7,vert=100,low=h{pass=10}," \
                  "asc=b{width=3,bnd=f{bal=0.2},org=(|h{pass=10})f{bal=0.2}}};,ole=s,ose=s}"

/* The column block at the top of block b's subtree (tree: parent, -1 for a root). */
static SCOTCH_Num top_block(const SCOTCH_Num *tree, SCOTCH_Num b, SCOTCH_Num stop)
{
    while (tree[b] != -1 && tree[b] != stop) b = tree[b];
    return b;
}

/* Side 0/1/2 of every vertex from the ordering's column blocks.  One root with children: the
 * root is the separator and each child's subtree goes, heaviest first, to the lighter side.
 * Several roots (the separator came out empty, e.g. a disconnected graph) or a single leaf:
 * no separator, the roots' subtrees go to the sides the same way.  wblk: block weights. */
static void blocks_to_parts(SCOTCH_Num nb, const SCOTCH_Num *peri, const SCOTCH_Num *rang,
                            const SCOTCH_Num *tree, const idx_t *vwgt, SCOTCH_Num *bpart, idx_t *wblk,
                            idx_t *part)
{
    SCOTCH_Num nroot = 0, root = -1, nchild = 0;
    for (SCOTCH_Num b = 0; b < nb; b++) {
        if (tree[b] == -1) { nroot++; root = b; }
        wblk[b] = 0;
        for (SCOTCH_Num k = rang[b]; k < rang[b + 1]; k++) wblk[b] += vwgt ? vwgt[peri[k]] : 1;
    }
    for (SCOTCH_Num b = 0; b < nb; b++) nchild += nroot == 1 && tree[b] == root;
    SCOTCH_Num sep = nroot == 1 && nchild > 0 ? root : -1;
    /* weight of each group (kept at its top block), then groups to sides heaviest first */
    for (SCOTCH_Num b = 0; b < nb; b++) {
        bpart[b] = -1;
        SCOTCH_Num t = top_block(tree, b, sep);
        if (b != sep && t != b) wblk[t] += wblk[b];
    }
    idx_t side[2] = {0, 0};
    for (;;) {
        SCOTCH_Num best = -1;
        for (SCOTCH_Num b = 0; b < nb; b++)
            if (b != sep && bpart[b] == -1 && top_block(tree, b, sep) == b && (best < 0 || wblk[b] > wblk[best])) best = b;
        if (best < 0) break;
        bpart[best] = side[1] < side[0];
        side[bpart[best]] += wblk[best];
    }
    for (SCOTCH_Num b = 0; b < nb; b++) {
        idx_t p = b == sep ? 2 : bpart[top_block(tree, b, sep)];
        for (SCOTCH_Num k = rang[b]; k < rang[b + 1]; k++) part[peri[k]] = p;
    }
}

/* 1 when no edge joins side 0 to side 1 and every part is 0, 1 or 2 (0-based arrays). */
static int separates(idx_t n, const idx_t *xadj, const idx_t *adjncy, const idx_t *part)
{
    for (idx_t i = 0; i < n; i++) {
        if (part[i] < 0 || part[i] > 2) return 0;
        if (part[i] == 2) continue;
        for (idx_t k = xadj[i]; k < xadj[i + 1]; k++)
            if (part[adjncy[k]] == 1 - part[i]) return 0;
    }
    return 1;
}

int METIS_ComputeVertexSeparator(idx_t *nvtxs, idx_t *xadj, idx_t *adjncy, idx_t *vwgt,
                                 idx_t *options, idx_t *r_sepsize, idx_t *part)
{
    if (!nvtxs || !xadj || !adjncy || !r_sepsize || !part || *nvtxs < 0) return METIS_ERROR_INPUT;
    idx_t n = *nvtxs, base = options && options[METIS_OPTION_NUMBERING] == 1;
    if (options && options[METIS_OPTION_NUMBERING] != -1 && options[METIS_OPTION_NUMBERING] != 0 && !base)
        return METIS_ERROR_INPUT;
    *r_sepsize = 0;
    if (n == 0) return METIS_OK;
    idx_t m = xadj[n] - base;
    if (xadj[0] != base || m < 0) return METIS_ERROR_INPUT;
    size_t nz = (size_t)n;
    SCOTCH_Num *perm = malloc(sizeof *perm * nz), *peri = malloc(sizeof *peri * nz);
    SCOTCH_Num *rang = malloc(sizeof *rang * (nz + 1)), *tree = malloc(sizeof *tree * nz);
    SCOTCH_Num *bpart = malloc(sizeof *bpart * nz);
    idx_t *wblk = malloc(sizeof *wblk * nz);
    /* 0-based copies when the caller numbers from 1 (Scotch reads the arrays as given) */
    idx_t *x0 = base ? malloc(sizeof *x0 * (nz + 1)) : xadj, *a0 = base ? malloc(sizeof *a0 * ((size_t)m + 1)) : adjncy;
    SCOTCH_Graph *g = SCOTCH_graphAlloc(), *gc = SCOTCH_graphAlloc();
    SCOTCH_Strat *s = SCOTCH_stratAlloc();
    SCOTCH_Context *ctx = SCOTCH_contextAlloc();
    int rc = METIS_ERROR_MEMORY, ginit = 0, sinit = 0, cinit = 0, gcinit = 0;
    if (!perm || !peri || !rang || !tree || !bpart || !wblk || !x0 || !a0 || !g || !gc || !s || !ctx) goto out;
    if (base) {
        for (idx_t i = 0; i <= n; i++) x0[i] = xadj[i] - 1;
        for (idx_t k = 0; k < m; k++) a0[k] = adjncy[k] - 1;
    }
    for (idx_t k = 0; k < m; k++)
        if (a0[k] < 0 || a0[k] >= n) { rc = METIS_ERROR_INPUT; goto out; }
    rc = METIS_ERROR_INPUT;
    if (SCOTCH_graphInit(g) != 0) goto out;
    ginit = 1;
    if (SCOTCH_graphBuild(g, 0, n, x0, x0 + 1, vwgt, NULL, m, a0, NULL) != 0) goto out;
    rc = METIS_ERROR;
    if (SCOTCH_stratInit(s) != 0) goto out;
    sinit = 1;
    /* a context of its own, deterministic with a fixed seed: Scotch 7's threads and its random
     * generator otherwise give one graph different separators from call to call */
    if (SCOTCH_contextInit(ctx) != 0) goto out;
    cinit = 1;
    if (SCOTCH_contextOptionSetNum(ctx, SCOTCH_OPTIONNUMDETERMINISTIC, 1) != 0 ||
        SCOTCH_contextOptionSetNum(ctx, SCOTCH_OPTIONNUMRANDOMFIXEDSEED, 1) != 0) goto out;
    SCOTCH_contextRandomSeed(ctx, 1);
    if (SCOTCH_contextBindGraph(ctx, g, gc) != 0) goto out;
    gcinit = 1;
    SCOTCH_Num nb = 0;
    if (SCOTCH_stratGraphOrder(s, SEP_STRAT) != 0 || SCOTCH_graphOrder(gc, s, perm, peri, &nb, rang, tree) != 0)
        goto out;
    blocks_to_parts(nb, peri, rang, tree, vwgt, bpart, wblk, part);
    if (!separates(n, x0, a0, part)) goto out;
    for (idx_t i = 0; i < n; i++) *r_sepsize += part[i] == 2 ? (vwgt ? vwgt[i] : 1) : 0;
    rc = METIS_OK;
out:
    if (gcinit) SCOTCH_graphExit(gc);   /* the bound graph before its context and its graph */
    if (cinit) SCOTCH_contextExit(ctx);
    if (sinit) SCOTCH_stratExit(s);
    if (ginit) SCOTCH_graphExit(g);
    if (s) SCOTCH_memFree(s);   /* SCOTCH_*Alloc memory goes back through Scotch */
    if (g) SCOTCH_memFree(g);
    if (gc) SCOTCH_memFree(gc);
    if (ctx) SCOTCH_memFree(ctx);
    if (base) { free(x0); free(a0); }
    free(perm); free(peri); free(rang); free(tree); free(bpart); free(wblk);
    return rc;
}

// dt2-refine: CGAL mesh refinement and coarsening for the self-convergence study and Fig. 3.
//
//   dt2-refine loop --levels L IN.off OUTPREFIX     writes OUTPREFIX1.off .. OUTPREFIXL.off, each one
//                                                   Loop subdivision step (CGAL Subdivision_method_3)
//                                                   of the previous; the vertices of a level keep
//                                                   their indices in the next (new edge vertices are
//                                                   appended), which scripts/selfconv.py relies on
//                                                   and checks.
//   dt2-refine simplify --faces N IN.off OUT.off    edge-collapse simplification (CGAL
//                                                   Surface_mesh_simplification, Lindstrom-Turk) to
//                                                   about N faces (3N/2 edges).
// Input: a closed or open triangle mesh (OFF).  Output written to FILE.tmp and renamed.
// Bad usage: exit 2; unreadable / non-triangle / invalid mesh or a failed write: one line, exit 1.
// One translation unit on purpose: CGAL compiles slowly.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <string>

typedef CGAL::Simple_cartesian<double> K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

static int usage()
{
    std::fprintf(stderr, "usage: dt2-refine loop --levels L IN.off OUTPREFIX\n"
                         "       dt2-refine simplify --faces N IN.off OUT.off\n");
    return 2;
}

static bool read_mesh(const char *path, Mesh &m)
{
    std::ifstream in(path);
    if (!in) { std::fprintf(stderr, "dt2-refine: %s: cannot open\n", path); return false; }
    if (!(in >> m) || m.number_of_faces() == 0) {
        std::fprintf(stderr, "dt2-refine: %s: not a readable OFF surface mesh\n", path);
        return false;
    }
    for (Mesh::Face_index f : m.faces())
        if (m.degree(f) != 3) { std::fprintf(stderr, "dt2-refine: %s: non-triangular face %u\n", path, (unsigned)f); return false; }
    if (!CGAL::is_valid_polygon_mesh(m)) { std::fprintf(stderr, "dt2-refine: %s: invalid polygon mesh\n", path); return false; }
    return true;
}

// Vertices in index order, faces as index triples (the mesh has no removed elements, or it
// has been collected first).
static bool write_mesh(const std::string &path, Mesh &m)
{
    if (m.has_garbage()) m.collect_garbage();
    std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp);
        if (!out) { std::fprintf(stderr, "dt2-refine: %s: cannot open for writing\n", tmp.c_str()); return false; }
        out << "OFF\n" << m.number_of_vertices() << " " << m.number_of_faces() << " 0\n" << std::setprecision(17);
        for (Mesh::Vertex_index v : m.vertices()) out << m.point(v).x() << " " << m.point(v).y() << " " << m.point(v).z() << "\n";
        for (Mesh::Face_index f : m.faces()) {
            out << "3";
            for (Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) out << " " << (unsigned)v;
            out << "\n";
        }
        if (!out.good()) { std::fprintf(stderr, "dt2-refine: %s: write failed\n", tmp.c_str()); std::remove(tmp.c_str()); return false; }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) { std::fprintf(stderr, "dt2-refine: %s: rename failed\n", path.c_str()); return false; }
    return true;
}

static long num(const char *s, long lo, long hi)
{
    char *end;
    long v = std::strtol(s, &end, 10);
    return (end == s || *end || v < lo || v > hi) ? -1 : v;
}

int main(int argc, char **argv)
{
    if (argc != 6) return usage();
    Mesh m;
    if (!std::strcmp(argv[1], "loop") && !std::strcmp(argv[2], "--levels")) {
        long L = num(argv[3], 1, 8);
        if (L < 0) return usage();
        if (!read_mesh(argv[4], m)) return 1;
        for (long l = 1; l <= L; l++) {
            CGAL::Subdivision_method_3::Loop_subdivision(m, CGAL::parameters::number_of_iterations(1));
            if (!write_mesh(std::string(argv[5]) + std::to_string(l) + ".off", m)) return 1;
        }
        return 0;
    }
    if (!std::strcmp(argv[1], "simplify") && !std::strcmp(argv[2], "--faces")) {
        long N = num(argv[3], 4, 100000000);
        if (N < 0) return usage();
        if (!read_mesh(argv[4], m)) return 1;
        // stop below 3N/2 edges, i.e. N faces on a closed mesh (E = 3F/2)
        CGAL::Surface_mesh_simplification::Count_stop_predicate<Mesh> stop((std::size_t)(3 * N / 2));
        CGAL::Surface_mesh_simplification::edge_collapse(m, stop);
        return write_mesh(argv[5], m) ? 0 : 1;
    }
    return usage();
}

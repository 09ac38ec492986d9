// cgal-heat.cpp: CGAL Heat_method_3 geodesic distances from one source vertex (the isotropic peer of dt2's heat method).
//
//   cgal-heat FILE.off SOURCE [--idt]
// prints "# t_setup S", "# t_solve S" (seconds) and one distance per vertex, in
// the OFF's vertex order (Surface_mesh keeps it).  --idt uses CGAL's intrinsic
// Delaunay variant.  CGAL's heat method: t = (mean edge length)^2, Neumann
// boundary conditions, lumped mass, step 2 with a 1e-8 diagonal shift.
// Bad usage: exit 2; unreadable mesh or bad source: one line, exit 1.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

typedef CGAL::Simple_cartesian<double> Kernel;
typedef Kernel::Point_3 Point;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef Mesh::Vertex_index Vertex;

template <class Solver>
static int run(Mesh &m, Vertex src)
{
    auto dist = m.add_property_map<Vertex, double>("v:distance", 0).first;
    auto t0 = std::chrono::steady_clock::now();
    Solver hm(m);
    hm.add_source(src);
    auto t1 = std::chrono::steady_clock::now();
    hm.estimate_geodesic_distances(dist);
    auto t2 = std::chrono::steady_clock::now();
    // The constructor assembles and factors both systems (setup); a solve for a
    // changed source set reuses them: time the second one.
    hm.remove_source(src);
    hm.add_source(src);
    auto t3 = std::chrono::steady_clock::now();
    hm.estimate_geodesic_distances(dist);
    auto t4 = std::chrono::steady_clock::now();
    (void)t2;
    std::printf("# cgal-heat Heat_method_3, source %d\n", (int)src);
    std::printf("# t_setup %.6e\n# t_solve %.6e\n", std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t4 - t3).count());
    for (Vertex v : m.vertices()) std::printf("%.9e\n", dist[v]);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 3 || argc > 4 || (argc == 4 && std::strcmp(argv[3], "--idt"))) {
        std::fprintf(stderr, "usage: cgal-heat FILE.off SOURCE [--idt]\n");
        return 2;
    }
    char *end = nullptr;
    long s = std::strtol(argv[2], &end, 10);
    if (!end || *end) { std::fprintf(stderr, "usage: cgal-heat FILE.off SOURCE [--idt]\n"); return 2; }
    Mesh m;
    std::ifstream in(argv[1]);
    if (!in || !CGAL::IO::read_OFF(in, m) || m.number_of_faces() == 0) {
        std::fprintf(stderr, "cgal-heat: %s: cannot read a triangle mesh\n", argv[1]);
        return 1;
    }
    if (s < 0 || s >= (long)m.number_of_vertices()) {
        std::fprintf(stderr, "cgal-heat: %s: source %ld out of range [0,%d)\n", argv[1], s, (int)m.number_of_vertices());
        return 1;
    }
    Vertex src((Mesh::size_type)s);
    if (argc == 4)
        return run<CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Mesh, CGAL::Heat_method_3::Intrinsic_Delaunay>>(m, src);
    return run<CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Mesh>>(m, src);
}

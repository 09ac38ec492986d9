// meshgen.hpp: types shared by meshgen's translation units.
//
// Layout (CGAL is compiled in as few translation units as possible):
//   main.cpp          CGAL-free: command line, shapes, families, output, errors
//   mesh_util.cpp     CGAL-free: Hilbert renumbering, quality stats, icosphere,
//                     polygon files, OFF writing
//   planar_cgal.cpp   CGAL Mesh_2: constrained Delaunay refinement, Lloyd,
//                     exact polygon validation
//   surface_cgal.cpp  CGAL Surface_mesher: implicit surfaces
#ifndef MESHGEN_HPP
#define MESHGEN_HPP

#include <array>
#include <cstdint>
#include <cstdio>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mg {

// A failure that is reported as "meshgen: <what>" with exit status 1.
struct Error : std::runtime_error {
    explicit Error(const std::string &m) : std::runtime_error(m) {}
};

// A triangle mesh: xyz holds 3 coordinates per vertex (z = 0 for planar
// meshes), tri holds 3 vertex indices per face, counter-clockwise seen from
// +z (planar) or from outside (closed surfaces).
struct Mesh {
    std::vector<double> xyz;
    std::vector<int> tri;
    bool planar = true;
    int passes = 1;            // meshing passes (curved planar boundaries)
    std::size_t nv() const { return xyz.size() / 3; }
    std::size_t nf() const { return tri.size() / 3; }
};

struct Pt2 {
    double x, y;
};

// One closed boundary loop of a planar domain.  If circle is set, the loop
// samples the circle (cx, cy, r) and every boundary vertex the mesher adds on
// it is projected back onto the circle (see planar_cgal.cpp).
struct Loop {
    std::vector<Pt2> pts;
    bool circle = false;
    double cx = 0, cy = 0, r = 0;
};

// A planar domain: loops[0] is the outer boundary, loops[1..] are holes.
struct Domain {
    std::vector<Loop> loops;
};

struct PlanarOptions {
    double h = 0;              // size bound: upper bound on every edge length
    double shape_b = 0.125;    // Mesh_2 shape bound B = sin^2(min angle)
    bool lloyd = false;        // Lloyd smoothing, then re-refinement
    int lloyd_iterations = 20;
    int max_passes = 30;       // curved-boundary projection passes
    double max_vertices = 4e6; // refinement stops with an Error past this many vertices
};

// An implicit closed surface f = 0 with f < 0 inside.  grad is used to orient
// faces outwards; project maps a point near the surface onto it (exactly for
// the sphere), or is null.
struct Implicit {
    double (*f)(double, double, double);
    void (*grad)(double, double, double, double *g);
    void (*project)(double *p);
    double bound_radius;       // a sphere centred at the origin enclosing it
    std::array<double, 3> inside_point;  // for documentation; CGAL needs f < 0 at 0
};

struct SurfaceOptions {
    double h = 0;              // target edge length; radius bound = h / sqrt(3)
    double angle_deg = 30.0;   // facet min-angle bound
    // Implicit_surface_3 error bound, relative to bound_radius.  CGAL's
    // default 1e-3 is coarser than the facet geometry at small h.  Measured
    // at h = 0.025 (42k vertices): 1e-8 2.3 s, 1e-10 3.0 s, 1e-12 9.0 s.
    double error_bound = 1e-8;
    unsigned seed = 1;         // CGAL's default random generator
};

struct Stats {
    std::size_t nv = 0, ne = 0, nf = 0;
    long euler = 0;
    double h_mean = 0, h_min = 0, h_max = 0;
    double angle_min = 0, angle_max = 0, obtuse_fraction = 0;
    std::size_t boundary_edges = 0;
};

// Perturbed-lattice style (planar shapes): the equilateral triangular lattice of spacing h,
// every point moved by a seeded pseudo-random offset of length <= jitter*h, points closer
// than margin*h to the boundary dropped; boundary sampled at spacing h.
struct LatticeOptions {
    double h = 0;
    double jitter = 0.2;
    double margin = 0.6;
    unsigned seed = 1;
};

// planar_cgal.cpp
void validate_domain(const Domain &d, const std::string &name);
Mesh mesh_planar(const Domain &d, const PlanarOptions &o);
// Constrained Delaunay triangulation of the boundary loops of d and the interior points
// (no refinement): the faces inside the domain.
Mesh mesh_points_planar(const Domain &d, const std::vector<Pt2> &interior);

// surface_cgal.cpp
Mesh mesh_implicit(const Implicit &s, const SurfaceOptions &o);
// CGAL convex_hull_3 of points on the unit sphere (3 per point): every point a vertex,
// faces oriented outwards.
Mesh convex_hull_sphere(const std::vector<double> &xyz);

// mesh_util.cpp
Mesh icosphere(int frequency);
// Interior lattice points of the lattice style (see LatticeOptions), in a fixed order.
std::vector<Pt2> lattice_points(const Domain &d, const LatticeOptions &o);
// n points of the Fibonacci (golden-angle) spiral on the unit sphere, 3 per point.
std::vector<double> fibonacci_points(long n);
void hilbert_renumber(Mesh &m);
void orient_outward(Mesh &m, const Implicit &s);
Stats mesh_stats(const Mesh &m);
Domain read_polygon_file(const std::string &path);
// The polygon file format from a stream (path names it in messages); for tests and fuzzing.
Domain parse_polygon(std::istream &in, const std::string &path);
double domain_area(const Domain &d);
double domain_perimeter(const Domain &d);
// Writes m as OFF to an already open stream; throws Error on I/O failure.
void write_off(const Mesh &m, std::FILE *fp, const std::string &path);

} // namespace mg

#endif

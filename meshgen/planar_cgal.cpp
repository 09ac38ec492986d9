// planar_cgal.cpp: planar meshing with CGAL Mesh_2 (the only translation unit
// that includes the 2D triangulation headers).
//
// Pipeline for one mesh: insert the (pre-sampled) boundary loops as
// constraints of a constrained Delaunay triangulation, find one seed point
// inside every hole, run Delaunay refinement with Delaunay_mesh_size_criteria_2
// (shape bound B = sin^2(min angle), size bound = max edge length), optionally
// Lloyd smoothing followed by a second refinement.  Mesh_2 splits encroached
// constrained edges at their midpoints; on a curved (circle) loop such a
// midpoint lies on a chord, not on the circle, so it is projected onto the
// circle, added to the loop's samples, and the whole mesh is built again from
// scratch.  The loop ends when a pass adds no boundary vertex, so the final
// mesh is a plain Mesh_2 result whose boundary vertices are all on the curve.
#include "meshgen.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/lloyd_optimize_mesh_2.h>

#include <algorithm>
#include <cmath>
#include <list>
#include <map>
#include <queue>
#include <sstream>

namespace mg {
namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point;
typedef K::Segment_2 Segment;
// Handles ordered by creation, not by address.  CGAL compares handles (std::set<Vertex_handle> in
// Mesh_global_optimizer_2, the bad-face queue of Refine_faces) by the element's time stamp when
// its type has one, else by its address.  By address, the Lloyd optimizer visits the vertices in
// heap order, so its centroid sums round differently from one process to the next: the same
// command gave another disk-lloyd level 2 when only the length of the -o path changed (all
// vertices moved at 1e-16, one by 3e-4), and the full sweep's lloyd levels 4-5 differed between
// two clones.  With time stamps (Compact_container assigns them) the order is the order of
// insertion, the same in every run.
template <class Base>
class Stamped : public Base {
public:
    typedef CGAL::Tag_true Has_timestamp;
    template <class TDS2> struct Rebind_TDS {
        typedef Stamped<typename Base::template Rebind_TDS<TDS2>::Other> Other;
    };
    using Base::Base;
    std::size_t time_stamp() const { return ts_; }
    void set_time_stamp(const std::size_t &ts) { ts_ = ts; }

private:
    std::size_t ts_ = std::size_t(-1);
};
typedef Stamped<CGAL::Delaunay_mesh_vertex_base_2<K>> Vb;
typedef Stamped<CGAL::Delaunay_mesh_face_base_2<K>> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds> CDT_base;
typedef CDT_base::Vertex_handle Vertex_handle;
typedef CDT_base::Face_handle Face_handle;

// Location hints for CGAL 5.5's Lloyd optimizer, whose point locations walk O(sqrt n) faces
// each from a far start (most of the Lloyd time, superlinear in n):
// - Mesh_global_optimizer_2::update_mesh moves a vertex by cdt.remove(v); cdt.insert(p); with
//   no start face, so the walk starts at a fixed face;
// - Lloyd_move_2 evaluates the sizing field at points of v's Voronoi cell, and the field's
//   locate starts at the face of its previous query: next to the previous vertex, which is
//   anywhere (vertices are visited in address order).
// Both call through the triangulation type they are given, so this type hides the calls:
// remove remembers a finite face next to v that survives the removal, and the insert right
// after it walks from there; Lloyd_move_2 first asks are_there_incident_constraints(v), and
// the locate after that walks from a face of v.  A hint is used only when it finds a face that
// holds p strictly inside, which is the same face from any start.  On an edge or a vertex
// (cell centroids do land exactly on edges) the face found depends on the start, so then the
// call walks from CGAL's own start as before.  Every call runs in the same order with the same
// result, so the mesh and its OFF file are unchanged.
class CDT : public CDT_base {
public:
    using CDT_base::are_there_incident_constraints;
    using CDT_base::insert;
    using CDT_base::locate;

    CDT() = default;
    CDT(const CDT &) = delete;  // the hints are handles into this triangulation
    CDT &operator=(const CDT &) = delete;

    void remove(Vertex_handle v)
    {
        hint_ = Face_handle();
        asked_ = Vertex_handle();
        if (dimension() == 2) {
            // a finite face not incident to v: v's removal keeps dimension 2 and this face
            const Face_circulator first = incident_faces(v);
            Face_circulator f = first;
            do {
                const Face_handle n = f->neighbor(f->index(v));
                if (!is_infinite(f) && !is_infinite(n) && !n->has_vertex(v)) {
                    hint_ = n;
                    break;
                }
            } while (++f != first);
        }
        CDT_base::remove(v);
        hint_vertices_ = number_of_vertices();
    }

    // Without a start face: from the face remembered by remove, if no vertex came or went since.
    Vertex_handle insert(const Point &p, Face_handle start = Face_handle())
    {
        const bool hinted = start == Face_handle() && hint_ != Face_handle() &&
                            number_of_vertices() == hint_vertices_;
        const Face_handle hint = hint_;
        hint_ = Face_handle();
        if (hinted) {
            Locate_type lt;
            int li;
            const Face_handle f = CDT_base::locate(p, lt, li, hint);
            if (lt == FACE) return CDT_base::insert(p, lt, f, li);  // = insert(p, start)
        }
        return CDT_base::insert(p, start);
    }

    bool are_there_incident_constraints(Vertex_handle v) const
    {
        asked_ = v;
        return CDT_base::are_there_incident_constraints(v);
    }

    // The first locate after are_there_incident_constraints(v) walks from a face of v.
    Face_handle locate(const Point &p, Face_handle start = Face_handle()) const
    {
        const Vertex_handle v = asked_;
        asked_ = Vertex_handle();
        if (v != Vertex_handle()) {
            Locate_type lt;
            int li;
            const Face_handle f = CDT_base::locate(p, lt, li, v->face());
            if (lt == FACE) return f;
        }
        return CDT_base::locate(p, start);
    }

private:
    Face_handle hint_;
    size_type hint_vertices_ = 0;
    mutable Vertex_handle asked_;  // alive: remove() clears it, and nothing else removes vertices
};

typedef CGAL::Delaunay_mesh_size_criteria_2<CDT> Criteria;
typedef CGAL::Delaunay_mesher_2<CDT, Criteria> Mesher;

std::string fmt_pt(const Pt2 &p)
{
    std::ostringstream s;
    s.precision(17);
    s << "(" << p.x << ", " << p.y << ")";
    return s.str();
}

std::string fmt_g(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

std::string loop_name(std::size_t i)
{
    return i == 0 ? std::string("outer boundary") : "hole " + std::to_string(i);
}

// One past the largest time stamp of the elements [b, e) (every element of a Stamped type
// has one once it is in its triangulation).
template <class It> std::size_t max_stamp(It b, It e)
{
    std::size_t n = 0;
    for (; b != e; ++b) {
        if (b->time_stamp() == std::size_t(-1))
            throw Error("a triangulation element without a time stamp (internal error)");
        n = std::max(n, b->time_stamp() + 1);
    }
    return n;
}

// Output indices of the vertices, numbered in the order the faces first reach them, kept in a
// table by the vertex's time stamp (Stamped above: unique, dense from 0 in the order of creation)
// instead of a std::map by handle, which took 20 % of meshgen's time at the 360k-vertex disk.
// Same numbering, so the same OFF file.
class Vertex_ids {
public:
    explicit Vertex_ids(const CDT &cdt)
        : id_(max_stamp(cdt.finite_vertices_begin(), cdt.finite_vertices_end()), -1) {}
    // v's index; a vertex seen for the first time gets the next one and its point goes to xyz
    int operator()(Vertex_handle v, std::vector<double> &xyz)
    {
        int &slot = id_.at(v->time_stamp());
        if (slot < 0) {
            slot = next_++;
            xyz.insert(xyz.end(), {v->point().x(), v->point().y(), 0.0});
        }
        return slot;
    }

private:
    std::vector<int> id_;
    int next_ = 0;
};

// One point strictly inside each hole: flood the constrained triangulation
// of the boundary from the infinite face, counting constraint crossings
// (nesting depth 0 outside, 1 in the domain, 2 in a hole); the centroid of
// the first face of every depth-2 component is its seed.
std::vector<Point> hole_seeds(const CDT &cdt)
{
    std::vector<Point> seeds;
    std::map<Face_handle, int> depth;
    std::queue<std::pair<Face_handle, int>> border;
    border.push({cdt.infinite_face(), 0});
    while (!border.empty()) {
        const Face_handle start = border.front().first;
        const int level = border.front().second;
        border.pop();
        if (depth.count(start)) continue;
        if (level % 2 == 0 && level > 0 && !cdt.is_infinite(start))
            seeds.push_back(CGAL::centroid(start->vertex(0)->point(), start->vertex(1)->point(),
                                           start->vertex(2)->point()));
        std::queue<Face_handle> q;
        depth[start] = level;
        q.push(start);
        while (!q.empty()) {
            const Face_handle f = q.front();
            q.pop();
            for (int i = 0; i < 3; i++) {
                const Face_handle n = f->neighbor(i);
                if (depth.count(n)) continue;
                if (f->is_constrained(i)) {
                    border.push({n, level + 1});
                } else {
                    depth[n] = level;
                    q.push(n);
                }
            }
        }
    }
    return seeds;
}

// Delaunay refinement one step at a time (the same steps, in the same order,
// as Mesher::refine_mesh, so the mesh is unchanged), stopping with an Error
// once the triangulation holds more than cap vertices: no a-priori estimate
// bounds the vertex count of an arbitrary polygon (tiny angles and features
// make Mesh_2 refine without a useful bound), so the cap is checked here.
void refine_capped(CDT &cdt, const Criteria &criteria, const std::vector<Point> &seeds, double cap, double h)
{
    Mesher mesher(cdt, criteria);
    mesher.set_seeds(seeds.begin(), seeds.end(), false);
    mesher.init();
    while (mesher.try_one_step_refine_mesh())
        if (double(cdt.number_of_vertices()) > cap)
            throw Error("meshing at h = " + fmt_g(h) + " was stopped at " +
                        std::to_string(long(cap)) + " vertices, far above the estimate: the domain has a "
                        "tiny angle or feature (see --max-vertices)");
}

} // namespace

// Rejects loops with fewer than 3 vertices, repeated vertices, edges that
// cross, touch or fold back (within a loop or between loops), holes outside
// the outer boundary and holes inside other holes.  Exact predicates.
void validate_domain(const Domain &d, const std::string &name)
{
    if (d.loops.empty()) throw Error(name + ": no boundary");
    struct Seg {
        Point a, b;
        std::size_t loop, i, n;
        double xmin, xmax, ymin, ymax;
    };
    std::vector<Seg> segs;
    for (std::size_t L = 0; L < d.loops.size(); L++) {
        const auto &p = d.loops[L].pts;
        const std::size_t n = p.size();
        if (n < 3) throw Error(name + ": " + loop_name(L) + " has fewer than 3 vertices");
        std::vector<std::pair<double, double>> sorted;
        for (const Pt2 &q : p) {
            if (!std::isfinite(q.x) || !std::isfinite(q.y))
                throw Error(name + ": " + loop_name(L) + " has a non-finite coordinate");
            sorted.push_back({q.x, q.y});
        }
        std::sort(sorted.begin(), sorted.end());
        for (std::size_t i = 1; i < n; i++)
            if (sorted[i] == sorted[i - 1])
                throw Error(name + ": " + loop_name(L) + " repeats vertex " +
                            fmt_pt({sorted[i].first, sorted[i].second}));
        for (std::size_t i = 0; i < n; i++) {
            const Pt2 &a = p[i], &b = p[(i + 1) % n];
            segs.push_back({Point(a.x, a.y), Point(b.x, b.y), L, i, n, std::min(a.x, b.x),
                            std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y)});
        }
    }
    std::sort(segs.begin(), segs.end(), [](const Seg &s, const Seg &t) {
        if (s.xmin != t.xmin) return s.xmin < t.xmin;
        if (s.loop != t.loop) return s.loop < t.loop;
        return s.i < t.i;
    });
    auto describe = [&](const Seg &s) {
        return loop_name(s.loop) + " edge " + std::to_string(s.i + 1) + " " +
               fmt_pt({s.a.x(), s.a.y()}) + "-" + fmt_pt({s.b.x(), s.b.y()});
    };
    for (std::size_t i = 0; i < segs.size(); i++) {
        const Seg &s = segs[i];
        for (std::size_t j = i + 1; j < segs.size() && segs[j].xmin <= s.xmax; j++) {
            const Seg &t = segs[j];
            if (t.ymin > s.ymax || t.ymax < s.ymin) continue;
            if (s.loop == t.loop && ((s.i + 1) % s.n == t.i || (t.i + 1) % t.n == s.i)) {
                // adjacent edges share one endpoint; they may only meet there
                const Seg &first = (s.i + 1) % s.n == t.i ? s : t;
                const Seg &second = (s.i + 1) % s.n == t.i ? t : s;
                if (CGAL::collinear(first.a, first.b, second.b) &&
                    !CGAL::collinear_are_ordered_along_line(first.a, first.b, second.b))
                    throw Error(name + ": self-intersecting boundary: " + describe(first) +
                                " folds back onto " + describe(second));
                continue;
            }
            if (CGAL::do_intersect(Segment(s.a, s.b), Segment(t.a, t.b)))
                throw Error(name + ": self-intersecting boundary: " + describe(s) + " meets " +
                            describe(t));
        }
    }
    std::vector<std::vector<Point>> poly(d.loops.size());
    for (std::size_t L = 0; L < d.loops.size(); L++)
        for (const Pt2 &q : d.loops[L].pts) poly[L].push_back(Point(q.x, q.y));
    for (std::size_t L = 1; L < d.loops.size(); L++) {
        if (CGAL::bounded_side_2(poly[0].begin(), poly[0].end(), poly[L][0], K()) !=
            CGAL::ON_BOUNDED_SIDE)
            throw Error(name + ": " + loop_name(L) + " is not inside the outer boundary");
        for (std::size_t M = 1; M < d.loops.size(); M++)
            if (M != L && CGAL::bounded_side_2(poly[M].begin(), poly[M].end(), poly[L][0], K()) ==
                              CGAL::ON_BOUNDED_SIDE)
                throw Error(name + ": " + loop_name(L) + " lies inside " + loop_name(M) +
                            " (nested holes are not supported)");
    }
}

Mesh mesh_planar(const Domain &d0, const PlanarOptions &o)
{
    Domain d = d0;
    const Criteria criteria(o.shape_b, o.h);
    for (int pass = 0; pass < o.max_passes; pass++) {
        CDT cdt;
        for (const Loop &l : d.loops) {
            std::vector<Vertex_handle> vh;
            vh.reserve(l.pts.size());
            for (const Pt2 &p : l.pts) vh.push_back(cdt.insert(Point(p.x, p.y)));
            for (std::size_t i = 0; i < vh.size(); i++)
                cdt.insert_constraint(vh[i], vh[(i + 1) % vh.size()]);
        }
        const std::vector<Point> seeds = hole_seeds(cdt);
        refine_capped(cdt, criteria, seeds, o.max_vertices, o.h);
        if (o.lloyd) {
            CGAL::lloyd_optimize_mesh_2(cdt, CGAL::parameters::max_iteration_number = o.lloyd_iterations,
                                        CGAL::parameters::seeds_begin = seeds.begin(),
                                        CGAL::parameters::seeds_end = seeds.end(),
                                        CGAL::parameters::mark = false);
            refine_capped(cdt, criteria, seeds, o.max_vertices, o.h);
        }

        // Boundary vertices that the mesher put on chords of circle loops.
        std::vector<std::vector<Pt2>> extra(d.loops.size());
        bool changed = false;
        for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
            if (!cdt.are_there_incident_constraints(v)) continue;
            const double x = v->point().x(), y = v->point().y();
            std::size_t best = d.loops.size();
            double best_dev = HUGE_VAL;
            for (std::size_t L = 0; L < d.loops.size(); L++) {
                const Loop &l = d.loops[L];
                if (!l.circle) continue;
                const double dev = std::fabs(std::hypot(x - l.cx, y - l.cy) - l.r);
                if (dev < best_dev) { best_dev = dev; best = L; }
            }
            if (best == d.loops.size()) continue;
            const Loop &l = d.loops[best];
            if (best_dev <= 1e-13 * l.r) continue;
            const double spacing = 2 * M_PI * l.r / double(l.pts.size());
            if (best_dev > 0.25 * spacing) continue;  // a vertex of some straight loop
            const double rr = std::hypot(x - l.cx, y - l.cy);
            extra[best].push_back({l.cx + l.r * (x - l.cx) / rr, l.cy + l.r * (y - l.cy) / rr});
            changed = true;
        }
        if (changed) {
            for (std::size_t L = 0; L < d.loops.size(); L++) {
                if (extra[L].empty()) continue;
                Loop &l = d.loops[L];
                l.pts.insert(l.pts.end(), extra[L].begin(), extra[L].end());
                std::sort(l.pts.begin(), l.pts.end(), [&](const Pt2 &a, const Pt2 &b) {
                    const double ta = std::atan2(a.y - l.cy, a.x - l.cx);
                    const double tb = std::atan2(b.y - l.cy, b.x - l.cx);
                    if (ta != tb) return ta < tb;
                    return a.x != b.x ? a.x < b.x : a.y < b.y;
                });
            }
            continue;
        }

        Mesh m;
        m.planar = true;
        m.passes = pass + 1;
        Vertex_ids id(cdt);
        for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
            if (!f->is_in_domain()) continue;
            for (int k = 0; k < 3; k++) m.tri.push_back(id(f->vertex(k), m.xyz));
        }
        if (m.tri.empty()) throw Error("meshing produced no triangles");
        return m;
    }
    throw Error("curved boundary did not settle after " + std::to_string(o.max_passes) +
                " meshing passes");
}

Mesh mesh_points_planar(const Domain &d, const std::vector<Pt2> &interior)
{
    CDT cdt;
    for (const Loop &l : d.loops) {
        std::vector<Vertex_handle> vh;
        vh.reserve(l.pts.size());
        for (const Pt2 &p : l.pts) vh.push_back(cdt.insert(Point(p.x, p.y)));
        for (std::size_t i = 0; i < vh.size(); i++) cdt.insert_constraint(vh[i], vh[(i + 1) % vh.size()]);
    }
    std::vector<Point> pts;
    pts.reserve(interior.size());
    for (const Pt2 &p : interior) pts.push_back(Point(p.x, p.y));
    cdt.insert(pts.begin(), pts.end());
    // faces at odd nesting depth (constraint crossings from the infinite face) are inside; the
    // depths in a table by the face's time stamp (-1: not reached yet), as Vertex_ids
    std::vector<int> depth(max_stamp(cdt.all_faces_begin(), cdt.all_faces_end()), -1);
    auto depth_of = [&](Face_handle f) -> int & { return depth.at(f->time_stamp()); };
    std::queue<std::pair<Face_handle, int>> border;
    border.push({cdt.infinite_face(), 0});
    while (!border.empty()) {
        const Face_handle start = border.front().first;
        const int level = border.front().second;
        border.pop();
        if (depth_of(start) >= 0) continue;
        std::queue<Face_handle> q;
        depth_of(start) = level;
        q.push(start);
        while (!q.empty()) {
            const Face_handle f = q.front();
            q.pop();
            for (int i = 0; i < 3; i++) {
                const Face_handle n = f->neighbor(i);
                if (depth_of(n) >= 0) continue;
                if (f->is_constrained(i)) border.push({n, level + 1});
                else { depth_of(n) = level; q.push(n); }
            }
        }
    }
    Mesh m;
    m.planar = true;
    Vertex_ids id(cdt);
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (depth_of(f) % 2 == 0) continue;
        for (int k = 0; k < 3; k++) m.tri.push_back(id(f->vertex(k), m.xyz));
    }
    if (m.tri.empty()) throw Error("triangulating the lattice produced no triangles");
    return m;
}

} // namespace mg

// mesh_util.cpp: CGAL-free helpers: Hilbert renumbering, quality statistics,
// the subdivided icosahedron, polygon files, OFF output.
#include "meshgen.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ext/stdio_filebuf.h>
#include <fstream>
#include <numeric>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace mg {

// ---------------------------------------------------------------- Hilbert --

// The bits of x's low 32 (spread2) or 21 (spread3) bits moved to every 2nd / 3rd bit of the result,
// lowest first: the interleave of the Hilbert key below in 5 masked shifts instead of a loop per bit.
static std::uint64_t spread2(std::uint64_t x)
{
    x = (x | x << 16) & 0x0000ffff0000ffffull;
    x = (x | x << 8) & 0x00ff00ff00ff00ffull;
    x = (x | x << 4) & 0x0f0f0f0f0f0f0f0full;
    x = (x | x << 2) & 0x3333333333333333ull;
    return (x | x << 1) & 0x5555555555555555ull;
}
static std::uint64_t spread3(std::uint64_t x)
{
    x &= 0x1fffff;
    x = (x | x << 32) & 0x001f00000000ffffull;
    x = (x | x << 16) & 0x001f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    return (x | x << 2) & 0x1249249249249249ull;
}

// Hilbert index of an n-dimensional point with b-bit coordinates (n = 2, b = 32 or n = 3, b = 21),
// by J. Skilling's transpose method ("Programming the Hilbert curve", 2004): transform the
// coordinates in place into the "transposed" index, then interleave the bits, most significant
// first (X[0]'s bit above X[1]'s).  The transform's bit tests as masks, not branches, and n, b
// constants: 4x faster than the branching loop (which mispredicted half its tests; 10 % of
// meshgen's time at the 360k-vertex disk), the same keys (checked on 4 x 10^7 points).
template <int n, int b> static std::uint64_t hilbert_key(std::uint32_t *X)
{
    static_assert((n == 2 && b == 32) || (n == 3 && b == 21), "hilbert_key: 2 x 32 or 3 x 21 bits");
    const std::uint32_t M = std::uint32_t(1) << (b - 1);
    for (std::uint32_t Q = M; Q > 1; Q >>= 1) {
        const std::uint32_t P = Q - 1;
        for (int i = 0; i < n; i++) {
            const std::uint32_t set = 0u - std::uint32_t((X[i] & Q) != 0);   // all ones if bit Q of X[i]
            const std::uint32_t t = (X[0] ^ X[i]) & P & ~set;              // bit clear: exchange low bits
            X[0] ^= (P & set) | t;                                          // bit set: invert X[0]'s low bits
            X[i] ^= t;
        }
    }
    for (int i = 1; i < n; i++) X[i] ^= X[i - 1];
    std::uint32_t t = 0;
    for (std::uint32_t Q = M; Q > 1; Q >>= 1) t ^= (Q - 1) & (0u - std::uint32_t((X[n - 1] & Q) != 0));
    for (int i = 0; i < n; i++) X[i] ^= t;
    if (n == 2) return spread2(X[0]) << 1 | spread2(X[1]);
    return spread3(X[0]) << 2 | spread3(X[1]) << 1 | spread3(X[2]);
}

namespace {
struct Quantizer {
    int dim, bits;
    double lo[3], scale;
    Quantizer(const std::vector<double> &xyz, bool planar)
    {
        dim = planar ? 2 : 3;
        bits = planar ? 32 : 21;
        double hi[3];
        for (int k = 0; k < 3; k++) { lo[k] = HUGE_VAL; hi[k] = -HUGE_VAL; }
        for (std::size_t i = 0; i < xyz.size(); i += 3)
            for (int k = 0; k < 3; k++) {
                lo[k] = std::min(lo[k], xyz[i + k]);
                hi[k] = std::max(hi[k], xyz[i + k]);
            }
        double ext = 0;
        for (int k = 0; k < dim; k++) ext = std::max(ext, hi[k] - lo[k]);
        const double top = std::ldexp(1.0, bits) - 1.0;
        scale = ext > 0 ? top / ext : 0;
    }
    std::uint64_t key(const double *p) const
    {
        std::uint32_t X[3];
        const double top = std::ldexp(1.0, bits) - 1.0;
        for (int k = 0; k < dim; k++) {
            double q = std::floor((p[k] - lo[k]) * scale);
            q = std::min(std::max(q, 0.0), top);
            X[k] = std::uint32_t(q);
        }
        return dim == 2 ? hilbert_key<2, 32>(X) : hilbert_key<3, 21>(X);
    }
};
} // namespace

// Renumber vertices along the Hilbert curve through their coordinates and
// faces along the curve through their centroids; rotate each face so that
// its smallest vertex index comes first (orientation is kept).  Ties are
// broken by coordinates, so the result does not depend on the input order.
void hilbert_renumber(Mesh &m)
{
    const std::size_t nv = m.nv(), nf = m.nf();
    Quantizer qz(m.xyz, m.planar);
    std::vector<std::uint64_t> vkey(nv);
    for (std::size_t i = 0; i < nv; i++) vkey[i] = qz.key(&m.xyz[3 * i]);
    std::vector<std::size_t> order(nv);
    std::iota(order.begin(), order.end(), std::size_t(0));
    const std::vector<double> &X = m.xyz;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        if (vkey[a] != vkey[b]) return vkey[a] < vkey[b];
        for (int k = 0; k < 3; k++)
            if (X[3 * a + k] != X[3 * b + k]) return X[3 * a + k] < X[3 * b + k];
        return a < b;
    });
    std::vector<int> newid(nv);
    std::vector<double> xyz(3 * nv);
    for (std::size_t r = 0; r < nv; r++) {
        newid[order[r]] = int(r);
        for (int k = 0; k < 3; k++) xyz[3 * r + k] = X[3 * order[r] + k];
    }
    m.xyz.swap(xyz);

    std::vector<std::array<int, 3>> faces(nf);
    std::vector<std::uint64_t> fkey(nf);
    for (std::size_t f = 0; f < nf; f++) {
        std::array<int, 3> t = {newid[m.tri[3 * f]], newid[m.tri[3 * f + 1]],
                                newid[m.tri[3 * f + 2]]};
        while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
        faces[f] = t;
        double c[3];
        for (int k = 0; k < 3; k++)
            c[k] = (m.xyz[3 * t[0] + k] + m.xyz[3 * t[1] + k] + m.xyz[3 * t[2] + k]) / 3.0;
        fkey[f] = qz.key(c);
    }
    std::vector<std::size_t> forder(nf);
    std::iota(forder.begin(), forder.end(), std::size_t(0));
    std::sort(forder.begin(), forder.end(), [&](std::size_t a, std::size_t b) {
        if (fkey[a] != fkey[b]) return fkey[a] < fkey[b];
        return faces[a] < faces[b];
    });
    for (std::size_t r = 0; r < nf; r++)
        for (int k = 0; k < 3; k++) m.tri[3 * r + k] = faces[forder[r]][k];
}

// ------------------------------------------------------------------ stats --

static double corner_angle(const double *a, const double *b, const double *c)
{
    // angle at a between ab and ac, robustly via atan2(|u x v|, u . v)
    double u[3], v[3];
    for (int k = 0; k < 3; k++) { u[k] = b[k] - a[k]; v[k] = c[k] - a[k]; }
    const double cx = u[1] * v[2] - u[2] * v[1];
    const double cy = u[2] * v[0] - u[0] * v[2];
    const double cz = u[0] * v[1] - u[1] * v[0];
    const double d = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), d);
}

Stats mesh_stats(const Mesh &m)
{
    Stats s;
    s.nv = m.nv();
    s.nf = m.nf();
    std::vector<std::uint64_t> e;
    e.reserve(3 * s.nf);
    for (std::size_t f = 0; f < s.nf; f++)
        for (int k = 0; k < 3; k++) {
            std::uint64_t a = std::uint32_t(m.tri[3 * f + k]);
            std::uint64_t b = std::uint32_t(m.tri[3 * f + (k + 1) % 3]);
            if (a > b) std::swap(a, b);
            e.push_back((a << 32) | b);
        }
    std::sort(e.begin(), e.end());
    double sum = 0;
    s.h_min = HUGE_VAL;
    for (std::size_t i = 0; i < e.size();) {
        std::size_t j = i;
        while (j < e.size() && e[j] == e[i]) j++;
        if (j - i == 1) s.boundary_edges++;
        const double *p = &m.xyz[3 * (e[i] >> 32)];
        const double *q = &m.xyz[3 * (e[i] & 0xffffffffu)];
        const double L = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                   (p[2] - q[2]) * (p[2] - q[2]));
        sum += L;
        s.h_min = std::min(s.h_min, L);
        s.h_max = std::max(s.h_max, L);
        s.ne++;
        i = j;
    }
    s.h_mean = s.ne ? sum / double(s.ne) : 0;
    if (!s.ne) s.h_min = 0;
    s.euler = long(s.nv) - long(s.ne) + long(s.nf);
    const double deg = 180.0 / M_PI;
    s.angle_min = 180;
    std::size_t obtuse = 0;
    for (std::size_t f = 0; f < s.nf; f++) {
        const double *a = &m.xyz[3 * m.tri[3 * f]];
        const double *b = &m.xyz[3 * m.tri[3 * f + 1]];
        const double *c = &m.xyz[3 * m.tri[3 * f + 2]];
        const double A[3] = {corner_angle(a, b, c) * deg, corner_angle(b, c, a) * deg,
                             corner_angle(c, a, b) * deg};
        double mx = 0;
        for (double x : A) {
            s.angle_min = std::min(s.angle_min, x);
            s.angle_max = std::max(s.angle_max, x);
            mx = std::max(mx, x);
        }
        if (mx > 90.0) obtuse++;
    }
    s.obtuse_fraction = s.nf ? double(obtuse) / double(s.nf) : 0;
    return s;
}

// -------------------------------------------------------------- icosphere --

// The icosahedron with every face split into frequency^2 triangles (points
// of the barycentric grid of step 1/frequency), all vertices projected onto
// the unit sphere.  |V| = 10 f^2 + 2.  A point on an icosahedron edge is
// computed from that edge's canonical direction only, so faces sharing the
// edge share the vertex bit for bit.
Mesh icosphere(int n)
{
    if (n < 1) throw Error("icosphere frequency must be >= 1");
    const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<std::array<double, 3>> V;
    for (int s1 = -1; s1 <= 1; s1 += 2)
        for (int s2 = -1; s2 <= 1; s2 += 2) {
            V.push_back({0.0, double(s1), s2 * phi});
            V.push_back({double(s1), s2 * phi, 0.0});
            V.push_back({s2 * phi, 0.0, double(s1)});
        }
    // faces: the triples at mutual distance 2 (the edge length), outward
    std::vector<std::array<int, 3>> F;
    auto d2 = [&](int a, int b) {
        double s = 0;
        for (int k = 0; k < 3; k++) s += (V[a][k] - V[b][k]) * (V[a][k] - V[b][k]);
        return s;
    };
    for (int a = 0; a < 12; a++)
        for (int b = a + 1; b < 12; b++)
            for (int c = b + 1; c < 12; c++) {
                if (std::fabs(d2(a, b) - 4) > 1e-9 || std::fabs(d2(b, c) - 4) > 1e-9 ||
                    std::fabs(d2(a, c) - 4) > 1e-9)
                    continue;
                const double *A = V[a].data(), *B = V[b].data(), *C = V[c].data();
                double u[3], v[3];
                for (int k = 0; k < 3; k++) { u[k] = B[k] - A[k]; v[k] = C[k] - A[k]; }
                const double nx = u[1] * v[2] - u[2] * v[1], ny = u[2] * v[0] - u[0] * v[2],
                             nz = u[0] * v[1] - u[1] * v[0];
                if (nx * (A[0] + B[0] + C[0]) + ny * (A[1] + B[1] + C[1]) + nz * (A[2] + B[2] + C[2]) > 0)
                    F.push_back({a, b, c});
                else
                    F.push_back({a, c, b});
            }
    if (F.size() != 20) throw Error("internal: icosahedron construction failed");
    for (auto &p : V) {
        const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (int k = 0; k < 3; k++) p[k] /= r;
    }
    int edge_id[12][12];
    int ne = 0;
    for (auto &row : edge_id)
        for (int &x : row) x = -1;
    for (auto &f : F)
        for (int k = 0; k < 3; k++) {
            int a = f[k], b = f[(k + 1) % 3];
            if (a > b) std::swap(a, b);
            if (edge_id[a][b] < 0) edge_id[a][b] = edge_id[b][a] = ne++;
        }
    const long nl = n;
    const long per_edge = nl - 1, per_face = (nl - 1) * (nl - 2) / 2;
    const long nverts = 12 + ne * per_edge + 20 * per_face;
    Mesh m;
    m.planar = false;
    m.xyz.assign(3 * nverts, 0.0);
    auto put = [&](long id, double x, double y, double z) {
        const double r = std::sqrt(x * x + y * y + z * z);
        m.xyz[3 * id] = x / r;
        m.xyz[3 * id + 1] = y / r;
        m.xyz[3 * id + 2] = z / r;
    };
    for (int i = 0; i < 12; i++) {
        m.xyz[3 * i] = V[i][0];
        m.xyz[3 * i + 1] = V[i][1];
        m.xyz[3 * i + 2] = V[i][2];
    }
    for (int a = 0; a < 12; a++)
        for (int b = a + 1; b < 12; b++) {
            if (edge_id[a][b] < 0) continue;
            for (long t = 1; t < nl; t++) {
                const double wa = double(nl - t), wb = double(t);
                put(12 + edge_id[a][b] * per_edge + (t - 1), wa * V[a][0] + wb * V[b][0],
                    wa * V[a][1] + wb * V[b][1], wa * V[a][2] + wb * V[b][2]);
            }
        }
    // vertex id of grid point (u, v) of face f = (A, B, C): A + u/n (B - A) + v/n (C - A)
    auto edge_point = [&](int a, int b, long t_from_a) -> long {
        const long t = a < b ? t_from_a : nl - t_from_a;
        const int lo = std::min(a, b), hi = std::max(a, b);
        return 12 + edge_id[lo][hi] * per_edge + (t - 1);
    };
    std::vector<long> local((nl + 1) * (nl + 1));
    m.tri.reserve(3 * 20 * nl * nl);
    for (int fi = 0; fi < 20; fi++) {
        const int A = F[fi][0], B = F[fi][1], C = F[fi][2];
        long next = 12 + ne * per_edge + fi * per_face;
        for (long u = 0; u <= nl; u++)
            for (long v = 0; u + v <= nl; v++) {
                const long w = nl - u - v;
                long id;
                if (u == 0 && v == 0) id = A;
                else if (u == nl) id = B;
                else if (v == nl) id = C;
                else if (v == 0) id = edge_point(A, B, u);
                else if (u == 0) id = edge_point(A, C, v);
                else if (w == 0) id = edge_point(B, C, v);
                else {
                    id = next++;
                    put(id, w * V[A][0] + u * V[B][0] + v * V[C][0],
                        w * V[A][1] + u * V[B][1] + v * V[C][1],
                        w * V[A][2] + u * V[B][2] + v * V[C][2]);
                }
                local[u * (nl + 1) + v] = id;
            }
        auto L = [&](long u, long v) { return int(local[u * (nl + 1) + v]); };
        for (long u = 0; u < nl; u++)
            for (long v = 0; u + v < nl; v++) {
                m.tri.insert(m.tri.end(), {L(u, v), L(u + 1, v), L(u, v + 1)});
                if (u + v + 2 <= nl) m.tri.insert(m.tri.end(), {L(u + 1, v), L(u + 1, v + 1), L(u, v + 1)});
            }
    }
    return m;
}

void orient_outward(Mesh &m, const Implicit &s)
{
    for (std::size_t f = 0; f < m.nf(); f++) {
        int *t = &m.tri[3 * f];
        const double *a = &m.xyz[3 * t[0]], *b = &m.xyz[3 * t[1]], *c = &m.xyz[3 * t[2]];
        double u[3], v[3], g[3];
        for (int k = 0; k < 3; k++) { u[k] = b[k] - a[k]; v[k] = c[k] - a[k]; }
        const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        s.grad((a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3, g);
        if (n[0] * g[0] + n[1] * g[1] + n[2] * g[2] < 0) std::swap(t[1], t[2]);
    }
}

// ---------------------------------------------------------- polygon files --

// Format (documented in meshgen/README.md): '#' starts a comment; blank lines
// are ignored; a line "outer" or "hole" starts a loop; every other line is
// "x y".  The first loop is the outer boundary ("outer" may be omitted
// before it); each later loop must start with "hole".  Loops are closed
// implicitly (a last vertex equal to the first is dropped); either
// orientation is accepted.
// Memory is bounded by the input, not by what it declares: a line is at most kMaxPolyLine
// bytes (read into a fixed buffer), a NUL byte stops the read at once (a binary or sparse
// file is not read to its end), and at most kMaxPolyVertices vertices are kept.
static const std::size_t kMaxPolyLine = 4096;
static const std::size_t kMaxPolyVertices = 4000000;

Domain parse_polygon(std::istream &in, const std::string &path)
{
    Domain d;
    std::string line;
    long lineno = 0;
    std::size_t nvert = 0;
    bool open_loop = false;
    auto where = [&]() { return path + ":" + std::to_string(lineno) + ": "; };
    std::vector<char> buf(kMaxPolyLine + 1);
    for (;;) {
        in.getline(buf.data(), std::streamsize(buf.size()));
        const std::size_t got = std::size_t(in.gcount());
        if (got == 0 && !in.good()) break;                 // end of file (or a read error)
        lineno++;
        const bool longline = in.fail() && !in.eof();
        const std::size_t len = in.eof() || longline ? got : got - 1;  // a newline is counted, not stored
        if (std::memchr(buf.data(), '\0', len))
            throw Error(where() + "binary data (NUL byte) in a polygon file");
        if (longline)
            throw Error(where() + "line longer than " + std::to_string(kMaxPolyLine) + " bytes (not a polygon file?)");
        line.assign(buf.data(), len);
        if (in.eof()) in.clear(std::ios::eofbit);
        const std::size_t hash = line.find('#');
        if (hash != std::string::npos) line.erase(hash);
        std::istringstream ls(line);
        std::string tok;
        if (!(ls >> tok)) continue;
        if (tok == "outer" || tok == "hole") {
            std::string extra;
            if (ls >> extra) throw Error(where() + "unexpected '" + extra + "' after '" + tok + "'");
            if (tok == "outer" && !d.loops.empty())
                throw Error(where() + "'outer' must be the first loop (later loops are 'hole')");
            if (tok == "hole" && d.loops.empty())
                throw Error(where() + "'hole' before the outer boundary");
            d.loops.emplace_back();
            open_loop = true;
            continue;
        }
        std::string ytok;
        std::string extra;
        if (!(ls >> ytok)) throw Error(where() + "expected 'x y', 'outer' or 'hole', got '" + tok + "'");
        if (ls >> extra) throw Error(where() + "expected two numbers, got extra '" + extra + "'");
        double xy[2];
        const std::string *toks[2] = {&tok, &ytok};
        for (int k = 0; k < 2; k++) {
            const char *s = toks[k]->c_str();
            char *end = nullptr;
            errno = 0;
            xy[k] = std::strtod(s, &end);
            if (end == s || *end != '\0') throw Error(where() + "not a number: '" + *toks[k] + "'");
            if (!std::isfinite(xy[k]) || errno == ERANGE)
                throw Error(where() + "coordinate out of range: '" + *toks[k] + "'");
        }
        if (!open_loop) {
            d.loops.emplace_back();
            open_loop = true;
        }
        if (++nvert > kMaxPolyVertices)
            throw Error(where() + "more than " + std::to_string(kMaxPolyVertices) + " polygon vertices");
        d.loops.back().pts.push_back({xy[0], xy[1]});
    }
    if (in.bad()) throw Error("cannot read polygon file " + path + ": read error");
    if (d.loops.empty()) throw Error(path + ": no vertices");
    for (std::size_t i = 0; i < d.loops.size(); i++) {
        auto &p = d.loops[i].pts;
        if (p.size() >= 2 && p.front().x == p.back().x && p.front().y == p.back().y) p.pop_back();
        if (p.size() < 3)
            throw Error(path + ": " + (i ? "hole " + std::to_string(i) : std::string("outer boundary")) +
                        " has " + std::to_string(p.size()) + " distinct vertices, need at least 3");
    }
    return d;
}

// Only a regular file is read: a FIFO would block, a device never end.
// O_NONBLOCK makes the open of a FIFO return at once; fstat then refuses it.
Domain read_polygon_file(const std::string &path)
{
    const int fd = open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) throw Error("cannot read polygon file " + path + ": " + std::strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        const int err = errno;
        close(fd);
        throw Error("cannot read polygon file " + path + ": " + std::strerror(err));
    }
    if (!S_ISREG(st.st_mode)) {
        const mode_t m = st.st_mode;
        close(fd);
        throw Error("cannot read polygon file " + path + ": " +
                    (S_ISDIR(m) ? "is a directory" : S_ISFIFO(m) ? "is a FIFO (named pipe)"
                     : S_ISCHR(m) ? "is a character device" : S_ISBLK(m) ? "is a block device" : "is a socket") +
                    ", not a regular file");
    }
    // streamed from the descriptor (the filebuf owns and closes it), not loaded whole
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    __gnu_cxx::stdio_filebuf<char> fb(fd, std::ios::in);
    std::istream in(&fb);
    return parse_polygon(in, path);
}

static double loop_signed_area(const Loop &l)
{
    double a = 0;
    const std::size_t n = l.pts.size();
    for (std::size_t i = 0; i < n; i++) {
        const Pt2 &p = l.pts[i], &q = l.pts[(i + 1) % n];
        a += p.x * q.y - q.x * p.y;
    }
    return a / 2;
}

double domain_area(const Domain &d)
{
    double a = 0;
    for (std::size_t i = 0; i < d.loops.size(); i++) {
        const double s = std::fabs(loop_signed_area(d.loops[i]));
        a += i ? -s : s;
    }
    return a;
}

double domain_perimeter(const Domain &d)
{
    double p = 0;
    for (const Loop &l : d.loops)
        for (std::size_t i = 0; i < l.pts.size(); i++) {
            const Pt2 &a = l.pts[i], &b = l.pts[(i + 1) % l.pts.size()];
            p += std::hypot(b.x - a.x, b.y - a.y);
        }
    return p;
}

// ---------------------------------------------------- lattice, Fibonacci --

namespace {
// splitmix64: a counter-based generator, so the offset of lattice point (i, j)
// depends on (i, j, seed) only, not on the order points are visited.
std::uint64_t mix64(std::uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
double unit(std::uint64_t z) { return double(z >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)

// One boundary edge's test of lattice point (x, y): toggles *in when the ray to +x crosses
// it; true when the point is closer than dmin to it.
bool edge_test(const Pt2 &a, const Pt2 &b, double x, double y, double dmin, bool *in)
{
    if ((a.y > y) != (b.y > y) && x < a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)) *in = !*in;
    const double ex = b.x - a.x, ey = b.y - a.y, ee = ex * ex + ey * ey;
    double t = ee > 0 ? ((x - a.x) * ex + (y - a.y) * ey) / ee : 0.0;
    t = std::min(1.0, std::max(0.0, t));
    return std::hypot(x - a.x - t * ex, y - a.y - t * ey) < dmin;
}

// The boundary edges by horizontal band: band k lists (in loop and edge order) the edges whose
// y-range, widened by pad > dmin, meets [y0 + k hb, y0 + (k + 1) hb).  An edge not listed for
// a point's band neither straddles its y nor comes within dmin of it, so testing only the
// listed edges decides exactly what testing all of them did (a parity and an "any"), in time
// independent of the boundary's length.
struct EdgeBands {
    double y0 = 0, hb = 0;
    std::vector<std::vector<std::pair<const Pt2 *, const Pt2 *>>> band;
    long of(double y) const { return long(std::floor((y - y0) / hb)); }
};

EdgeBands edge_bands(const Domain &d, double lo, double hi, double hb, double pad)
{
    EdgeBands eb;
    eb.y0 = lo - pad;
    eb.hb = hb;
    const long nb = eb.of(hi + pad) + 1;
    if (!(hb > 0) || !(nb > 0) || nb > (1L << 22)) return EdgeBands();   // no bands: test every edge
    eb.band.resize(std::size_t(nb));
    for (const Loop &l : d.loops)
        for (std::size_t i = 0, n = l.pts.size(); i < n; i++) {
            const Pt2 &a = l.pts[i], &b = l.pts[(i + 1) % n];
            const long k0 = std::max(0L, eb.of(std::min(a.y, b.y) - pad));
            const long k1 = std::min(nb - 1, eb.of(std::max(a.y, b.y) + pad));
            for (long k = k0; k <= k1; k++) eb.band[std::size_t(k)].push_back({&a, &b});
        }
    return eb;
}

// Inside the domain (crossing number over all loops: odd = inside the outer loop and
// outside every hole) and at distance >= dmin from every boundary edge.
bool inside_with_margin(const Domain &d, const EdgeBands &eb, double x, double y, double dmin)
{
    bool in = false;
    if (eb.band.empty()) {
        for (const Loop &l : d.loops)
            for (std::size_t i = 0, n = l.pts.size(); i < n; i++)
                if (edge_test(l.pts[i], l.pts[(i + 1) % n], x, y, dmin, &in)) return false;
        return in;
    }
    const long k = eb.of(y);
    if (!(k >= 0 && k < long(eb.band.size()))) return false;   // beyond every edge's band (or NaN)
    for (const auto &e : eb.band[std::size_t(k)])
        if (edge_test(*e.first, *e.second, x, y, dmin, &in)) return false;
    return in;
}
} // namespace

std::vector<Pt2> lattice_points(const Domain &d, const LatticeOptions &o)
{
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (const Loop &l : d.loops)
        for (const Pt2 &p : l.pts) {
            lo[0] = std::min(lo[0], p.x); hi[0] = std::max(hi[0], p.x);
            lo[1] = std::min(lo[1], p.y); hi[1] = std::max(hi[1], p.y);
        }
    const double dy = o.h * std::sqrt(3.0) / 2.0, dmin = o.margin * o.h;
    // pad: dmin with room for the round-off of the distance (coordinates of order |lo|, |hi|)
    const double ext = std::max(std::max(std::fabs(lo[0]), std::fabs(hi[0])), std::max(std::fabs(lo[1]), std::fabs(hi[1])));
    const EdgeBands eb = edge_bands(d, lo[1], hi[1], o.h, 1.5 * std::fabs(dmin) + 1e-9 * (1 + ext));
    const long j0 = long(std::floor(lo[1] / dy)) - 1, j1 = long(std::ceil(hi[1] / dy)) + 1;
    const long i0 = long(std::floor(lo[0] / o.h)) - 1, i1 = long(std::ceil(hi[0] / o.h)) + 1;
    std::vector<Pt2> pts;
    for (long j = j0; j <= j1; j++)
        for (long i = i0; i <= i1; i++) {
            const std::uint64_t key = mix64(mix64(mix64(o.seed) ^ std::uint64_t(i)) ^ std::uint64_t(j));
            const double r = o.jitter * o.h * std::sqrt(unit(key)), t = 2 * M_PI * unit(mix64(key));
            const double x = (double(i) + 0.5 * double(j & 1)) * o.h + r * std::cos(t);
            const double y = double(j) * dy + r * std::sin(t);
            if (inside_with_margin(d, eb, x, y, dmin)) pts.push_back({x, y});
        }
    return pts;
}

std::vector<double> fibonacci_points(long n)
{
    if (n < 4) throw Error("a Fibonacci sphere needs at least 4 points");
    const double golden = M_PI * (3.0 - std::sqrt(5.0));  // the golden angle
    std::vector<double> xyz;
    xyz.reserve(3 * std::size_t(n));
    for (long i = 0; i < n; i++) {
        const double z = 1.0 - (2.0 * double(i) + 1.0) / double(n), r = std::sqrt(1.0 - z * z);
        const double t = golden * double(i);
        double p[3] = {r * std::cos(t), r * std::sin(t), z};
        const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        xyz.insert(xyz.end(), {p[0] / len, p[1] / len, p[2] / len});
    }
    return xyz;
}

// -------------------------------------------------------------------- OFF --

void write_off(const Mesh &m, std::FILE *fp, const std::string &path)
{
    std::fprintf(fp, "OFF\n%zu %zu 0\n", m.nv(), m.nf());
    for (std::size_t i = 0; i < m.nv(); i++)
        std::fprintf(fp, "%.17g %.17g %.17g\n", m.xyz[3 * i], m.xyz[3 * i + 1],
                     m.planar ? 0.0 : m.xyz[3 * i + 2]);
    for (std::size_t f = 0; f < m.nf(); f++)
        std::fprintf(fp, "3 %d %d %d\n", m.tri[3 * f], m.tri[3 * f + 1], m.tri[3 * f + 2]);
    if (std::ferror(fp)) throw Error("cannot write " + path + ": " + std::strerror(errno));
}

} // namespace mg

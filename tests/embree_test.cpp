// Embree backend against our own answers: brute force on random soups, the
// kd-tree traversal on the Cornell box and the SPD scenes. Closest hit, occlusion
// and the ignore filter, through every Embree entry point.
//
// Agreement rule. Two closest-hit answers are *identical* when both miss, or
// both hit the same primitive at points no farther apart than
// 1e-4·max(t_a, t_b)·|dir| + 1e-6·S (S = largest extent of the scene's box; the
// absolute term covers hits close to the origin). Two occlusion answers are
// identical when equal.
//
// Grazing criterion. A reported hit (primitive P, parameter t) of ray r, at
// the point p = r.at(t), is *grazing* when
//   (a) P is a triangle, polygon or patch and the ray's line passes within
//       1e-5·S of one of P's boundary edges (measured on the line, not at p:
//       t is ill-conditioned for glancing rays), or P is a cone and p lies
//       within 1e-5·S of one of its two rim circles; or
//   (b) |cos| between r.dir and P's geometric normal at p is below 1e-3
//       (a glancing plane hit, or a sphere's or cone's silhouette).
// A closest-hit mismatch is accepted only if one of the two reported hits is
// grazing. An occlusion mismatch is accepted only if every blocker reported by
// the side that says "blocked" is grazing. Each check asserts >= 99.99%
// identical answers and that every mismatch is grazing; it also asserts that
// grazing hits are rare among all hits (< 1%), so the criterion cannot excuse
// a systematic error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <sstream>

#include "lcts/geometry/polygon.h"
#include "lcts/geometry/primitives.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/load.h"
#include "lcts/traverse/traverse.h"
#include "lcts/visibility/embree_scene.h"
#include "test_util.h"

namespace lcts {
namespace {

constexpr float kRelT = 1e-4f;
constexpr float kAbsDist = 1e-6f;
constexpr float kEdgeEps = 1e-5f;
constexpr float kCosEps = 1e-3f;

// ---- Reference answers -----------------------------------------------------

// Closest hit by testing every primitive: smallest t, ties to the smallest id.
Hit brute_closest(const Geometry& g, const Ray& ray, const IgnorePrims& ignore = {}) {
    Hit best;
    Ray r = ray;
    for (std::uint32_t p = 0; p < g.size(); ++p) {
        if (ignore.contains(p)) continue;
        float t = 0;
        if (g.intersect(p, r, t) && (t < best.t || (t == best.t && p < best.prim))) {
            best = {t, p};
            r.tmax = t;
        }
    }
    return best;
}

// Every primitive that meets the segment (with its t), for occlusion mismatches.
std::vector<Hit> all_blockers(const Geometry& g, const Ray& ray,
                              const IgnorePrims& ignore) {
    std::vector<Hit> out;
    for (std::uint32_t p = 0; p < g.size(); ++p) {
        float t = 0;
        if (!ignore.contains(p) && g.intersect(p, ray, t)) out.push_back({t, p});
    }
    return out;
}

// ---- Grazing criterion -----------------------------------------------------

double circle_distance(const Vec3d& p, const Vec3d& c, const Vec3d& w, double r) {
    const Vec3d q = p - c;
    const double h = q.dot(w);
    const double radial = (q - h * w).norm();
    return std::hypot(h, radial - r);
}

// Distance between the infinite line o + s·d and the segment [a, b].
double line_segment_distance(const Vec3d& o, const Vec3d& d, const Vec3d& a,
                             const Vec3d& b) {
    const Vec3d e = b - a, w0 = o - a;
    const double A = d.dot(d), B = d.dot(e), C = e.dot(e), D = d.dot(w0), E = e.dot(w0);
    const double den = A * C - B * B;
    double u = den > 1e-12 * A * C ? std::clamp((A * E - B * D) / den, 0.0, 1.0) : 0.0;
    auto dist_at = [&](double uu) {
        const double s = (uu * B - D) / A;
        return (w0 + s * d - uu * e).norm();
    };
    return den > 1e-12 * A * C ? dist_at(u) : std::min(dist_at(0.0), dist_at(1.0));
}

// How close the hit is to primitive `prim`'s boundary: for triangles, polygons
// and patches the distance between the ray's line and the nearest boundary
// edge (independent of t, which is ill-conditioned for glancing rays); for
// cones the distance from the hit point to the nearer rim circle; infinite for
// spheres, which have no boundary.
double boundary_distance(const Geometry& g, std::uint32_t prim, const Ray& ray, float t) {
    const Vec3d o = ray.org.cast<double>(), dir = ray.dir.cast<double>();
    double d = std::numeric_limits<double>::infinity();
    switch (g.type(prim)) {
        case PrimType::Triangle: {
            const Triangle& tri = g.triangle(prim);
            const Vec3d a = tri.v0.cast<double>(), b = a + tri.e1.cast<double>(),
                        c = a + tri.e2.cast<double>();
            d = std::min({line_segment_distance(o, dir, a, b),
                          line_segment_distance(o, dir, b, c),
                          line_segment_distance(o, dir, c, a)});
            break;
        }
        case PrimType::Polygon:
        case PrimType::Patch: {
            const auto v = g.polygon_vertices(prim);
            for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
                d = std::min(d, line_segment_distance(o, dir, v[j].cast<double>(),
                                                      v[i].cast<double>()));
            break;
        }
        case PrimType::Cone: {
            const Cone& c = g.cone(prim);
            const Vec3d p = ray.at(t).cast<double>();
            const Vec3d w = (c.apex - c.base).cast<double>().normalized();
            d = std::min(circle_distance(p, c.base.cast<double>(), w, c.base_radius),
                         circle_distance(p, c.apex.cast<double>(), w, c.apex_radius));
            break;
        }
        case PrimType::Sphere:
            break;
    }
    return d;
}

Vec3 geometric_normal(const Geometry& g, std::uint32_t prim, const Vec3& p) {
    if (g.type(prim) == PrimType::Patch) return g.polygon(prim).normal;
    return g.normal(prim, p);
}

bool is_grazing(const Geometry& g, float scale, const Ray& ray, const Hit& hit) {
    if (!hit.valid()) return false;
    const Vec3 p = ray.at(hit.t);
    if (boundary_distance(g, hit.prim, ray, hit.t) <= kEdgeEps * scale) return true;
    const float cos =
        std::abs(geometric_normal(g, hit.prim, p).dot(ray.dir.normalized()));
    return !(cos >= kCosEps);
}

// A polygon's vertices, stored as floats, lie within its thickness of its
// plane; Embree's triangles and our plane may each sit anywhere in that slab,
// so along a glancing ray their hits may part by twice the thickness over the
// cosine.
double plane_uncertainty(const Geometry& g, const Ray& ray, const Hit& hit) {
    if (g.type(hit.prim) != PrimType::Polygon) return 0.0;
    const Polygon& p = g.polygon(hit.prim);
    double thickness = 0.0;
    for (const Vec3& v : g.polygon_vertices(hit.prim))
        thickness = std::max(thickness, std::abs(double(p.normal.dot(v)) - p.d));
    return 2.0 * thickness / std::abs(double(p.normal.dot(ray.dir.normalized())));
}

bool identical(const Geometry& g, const Ray& ray, float scale, const Hit& a,
               const Hit& b) {
    if (!a.valid() || !b.valid()) return a.valid() == b.valid();
    const float len = ray.dir.norm();
    return a.prim == b.prim &&
           std::abs(a.t - b.t) * len <= kRelT * std::max(a.t, b.t) * len +
                                            kAbsDist * scale +
                                            plane_uncertainty(g, ray, a);
}

std::string describe(const Ray& r) {
    std::ostringstream s;
    s.precision(9);
    s << "org (" << r.org.transpose() << ") dir (" << r.dir.transpose() << ") t ["
      << r.tmin << ", " << r.tmax << "]";
    return s.str();
}

// Tallies agreement of one group of queries and reports at the end.
class CrossCheck {
  public:
    /// `adversarial`: rays aimed at edges on purpose; mismatches are then
    /// expected to be frequent, and only their being grazing is asserted.
    CrossCheck(const Geometry& g, std::string what, std::uint64_t seed,
               bool adversarial = false)
        : m_g(g), m_what(std::move(what)), m_seed(seed), m_adversarial(adversarial) {
        const Aabb box = g.bounds();
        m_scale = box.empty() ? 1.0f : box.extent().maxCoeff();
    }

    void closest(const Ray& ray, const Hit& ours, const Hit& theirs) {
        ++m_queries;
        if (ours.valid()) {
            ++m_hits;
            if (is_grazing(m_g, m_scale, ray, ours)) ++m_grazing_hits;
        }
        if (identical(m_g, ray, m_scale, ours, theirs)) return;
        ++m_mismatches;
        if (is_grazing(m_g, m_scale, ray, ours) || is_grazing(m_g, m_scale, ray, theirs))
            return;
        fail(ray, "closest hit: ours prim " + std::to_string(ours.prim) + " t " +
                      std::to_string(ours.t) + ", Embree prim " +
                      std::to_string(theirs.prim) + " t " + std::to_string(theirs.t));
    }

    void occlusion(const Ray& ray, const IgnorePrims& ignore, bool ours, bool theirs,
                   const EmbreeScene& embree) {
        ++m_queries;
        if (ours == theirs) return;
        ++m_mismatches;
        // The side claiming "blocked" must have only grazing blockers.
        std::vector<Hit> blockers;
        if (ours) {
            blockers = all_blockers(m_g, ray, ignore);
        } else {
            blockers.push_back(embree.closest_hit(ray, ignore));
        }
        if (std::getenv("LCTS_VERBOSE")) {  // print accepted mismatches too
            std::printf("occlusion mismatch: ours %d, Embree %d, ray %s\n", ours, theirs,
                        describe(ray).c_str());
            for (const Hit& b : blockers)
                std::printf("  blocker %u t %g edge distance %g\n", b.prim, b.t,
                            boundary_distance(m_g, b.prim, ray, b.t));
        }
        for (const Hit& b : blockers) {
            if (!is_grazing(m_g, m_scale, ray, b)) {
                fail(ray, std::string("occlusion: ours ") + (ours ? "blocked" : "free") +
                              ", Embree " + (theirs ? "blocked" : "free") +
                              "; non-grazing blocker prim " + std::to_string(b.prim) +
                              " t " + std::to_string(b.t));
                return;
            }
        }
    }

    ~CrossCheck() {
        SCOPED_TRACE(m_what + ", seed " + std::to_string(m_seed));
        std::printf("  %-52s %8llu queries, %3llu differ (grazing), %llu grazing hits\n",
                    m_what.c_str(), static_cast<unsigned long long>(m_queries),
                    static_cast<unsigned long long>(m_mismatches),
                    static_cast<unsigned long long>(m_grazing_hits));
        EXPECT_GT(m_queries, 0u);
        EXPECT_EQ(m_failures, 0u) << "non-grazing mismatches";
        if (m_adversarial) return;
        EXPECT_LE(static_cast<double>(m_mismatches),
                  1e-4 * static_cast<double>(m_queries))
            << m_mismatches << " of " << m_queries << " answers differ";
        if (m_hits > 1000) {
            EXPECT_LT(static_cast<double>(m_grazing_hits),
                      0.01 * static_cast<double>(m_hits))
                << "the grazing criterion classes too many hits as grazing";
        }
    }

  private:
    void fail(const Ray& ray, const std::string& msg) {
        if (++m_failures <= 5)
            ADD_FAILURE() << m_what << " (seed " << m_seed << "): " << msg << " for ray "
                          << describe(ray);
    }

    const Geometry& m_g;
    std::string m_what;
    std::uint64_t m_seed;
    bool m_adversarial;
    float m_scale = 1.0f;
    std::uint64_t m_queries = 0, m_mismatches = 0, m_failures = 0, m_hits = 0,
                  m_grazing_hits = 0;
};

// ---- Random soups ----------------------------------------------------------

using Rng = std::mt19937_64;

Vec3 uniform_in(Rng& rng, const Vec3& lo, const Vec3& hi) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    return lo + Vec3{u(rng), u(rng), u(rng)}.cwiseProduct(hi - lo);  // braces: in order
}

Vec3 random_unit(Rng& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    Vec3 v;
    do v = Vec3{n(rng), n(rng), n(rng)};
    while (v.squaredNorm() < 1e-6f);
    return v.normalized();
}

// A star polygon with `n` corners (n even), alternating radii so that every
// other corner is reflex, in a random plane.
std::vector<Vec3> random_star(Rng& rng, int n, const Vec3& centre, float radius) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const Vec3 w = random_unit(rng);
    const Vec3 a = w.unitOrthogonal(), b = w.cross(a);
    std::vector<Vec3> v;
    const float inner = radius * (0.3f + 0.5f * u(rng));
    for (int i = 0; i < n; ++i) {
        const float phi = 2.0f * std::numbers::pi_v<float> * i / n;
        const float r = (i % 2 == 0 ? radius : inner) * (0.9f + 0.2f * u(rng));
        v.push_back(centre + r * (std::cos(phi) * a + std::sin(phi) * b));
    }
    return v;
}

enum SoupKind { kTriangles = 1, kPolygons = 2, kSpheres = 4, kCones = 8 };

Geometry random_soup(Rng& rng, int kinds, int count) {
    Geometry g;
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<int> choices;
    for (int k : {kTriangles, kPolygons, kSpheres, kCones})
        if (kinds & k) choices.push_back(k);
    for (int i = 0; i < count; ++i) {
        const int kind = choices[rng() % choices.size()];
        const Vec3 c = uniform_in(rng, Vec3::Zero(), Vec3::Ones());
        const float size = 0.03f + 0.15f * u(rng);
        switch (kind) {
            case kTriangles: {
                const Vec3 a = c + size * random_unit(rng), b = c + size * random_unit(rng),
                           d = c + size * random_unit(rng);
                g.add_triangle(a, b, d);
                break;
            }
            case kPolygons: {
                const int n =
                    (rng() % 4 == 0) ? 144 : 4 + 2 * static_cast<int>(rng() % 10);
                g.add_polygon(random_star(rng, n, c, size));
                break;
            }
            case kSpheres:
                g.add_sphere(c, 0.3f * size + 0.01f);
                break;
            case kCones: {
                const Vec3 apex = c + size * random_unit(rng);
                const int shape = static_cast<int>(rng() % 3);
                const float rb = 0.2f * size * (0.2f + u(rng));
                const float ra = shape == 0   ? rb
                                 : shape == 1 ? 0.0f
                                              : 0.2f * size * u(rng);
                g.add_cone(c, rb, apex, ra);
                break;
            }
        }
    }
    return g;
}

// Random rays through the unit cube region: finite segments and infinite rays.
Ray random_ray(Rng& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Ray r;
    r.org = uniform_in(rng, Vec3::Constant(-0.2f), Vec3::Constant(1.2f));
    const Vec3 target = uniform_in(rng, Vec3::Zero(), Vec3::Ones());
    r.dir = target - r.org;
    if (r.dir.squaredNorm() < 1e-8f) r.dir = Vec3::UnitX();
    r.tmin = 0.0f;
    r.tmax = rng() % 2 ? kInfinity : 2.0f * u(rng);
    return r;
}

constexpr std::array<EmbreePath, 3> kPaths{EmbreePath::Single, EmbreePath::Packet16,
                                           EmbreePath::Stream};
const char* path_name(EmbreePath p) {
    return p == EmbreePath::Single     ? "single"
           : p == EmbreePath::Packet16 ? "16"
                                       : "stream";
}

// Closest hit and occlusion (plain and with ignore lists) on one soup.
void check_soup(int kinds, int count, std::uint64_t seed, int n_rays) {
    Rng rng(seed);
    const Geometry g = random_soup(rng, kinds, count);
    const EmbreeScene embree(g);
    std::vector<Ray> rays;
    for (int i = 0; i < n_rays; ++i) rays.push_back(random_ray(rng));
    std::vector<Hit> ours(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) ours[i] = brute_closest(g, rays[i]);

    // Ignore lists: the first primitive hit and a random one, or nothing.
    std::vector<IgnorePrims> ignore(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i)
        if (i % 2 == 0)
            ignore[i] = {ours[i].prim, static_cast<std::uint32_t>(rng() % g.size())};

    std::vector<Hit> ours_ignoring(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i)
        ours_ignoring[i] = brute_closest(g, rays[i], ignore[i]);

    const std::string soup = "soup kinds " + std::to_string(kinds);
    for (EmbreePath path : kPaths) {
        const std::string where = soup + ", path " + path_name(path);
        std::vector<Hit> hits(rays.size());
        std::vector<std::uint8_t> occ(rays.size());
        {
            CrossCheck check(g, where + ", closest", seed);
            embree.closest_hits(rays, hits, path, false);
            for (std::size_t i = 0; i < rays.size(); ++i)
                check.closest(rays[i], ours[i], hits[i]);
        }
        {
            CrossCheck check(g, where + ", closest with ignore", seed);
            embree.closest_hits(rays, hits, path, false, ignore);
            for (std::size_t i = 0; i < rays.size(); ++i)
                check.closest(rays[i], ours_ignoring[i], hits[i]);
        }
        {
            CrossCheck check(g, where + ", occlusion with ignore", seed);
            embree.occluded(rays, occ, path, false, ignore);
            for (std::size_t i = 0; i < rays.size(); ++i)
                check.occlusion(rays[i], ignore[i], ours_ignoring[i].valid(), occ[i] != 0,
                                embree);
        }
    }
    // The single-ray calls agree with the batch ones.
    for (std::size_t i = 0; i < 200; ++i) {
        std::vector<Hit> one(1);
        embree.closest_hits(std::span(&rays[i], 1), one, EmbreePath::Single);
        const Hit h = embree.closest_hit(rays[i]);
        EXPECT_EQ(h.prim, one[0].prim);
        EXPECT_EQ(h.t, one[0].t);
        EXPECT_EQ(embree.occluded(rays[i], ignore[i]),
                  embree.closest_hit(rays[i], ignore[i]).valid());
    }
}

TEST(Embree, TriangleSoupMatchesBruteForce) {
    check_soup(kTriangles, 300, 1, 30000);
}
TEST(Embree, ConcavePolygonSoupMatchesBruteForce) {
    check_soup(kPolygons, 150, 2, 30000);
}
TEST(Embree, SphereSoupMatchesBruteForce) {
    check_soup(kSpheres, 300, 3, 30000);
}
TEST(Embree, ConeSoupMatchesBruteForce) {
    check_soup(kCones, 300, 4, 30000);
}
TEST(Embree, MixedSoupMatchesBruteForce) {
    check_soup(kTriangles | kPolygons | kSpheres | kCones, 400, 5, 30000);
}

// Rays aimed exactly at edges and corners of triangles and concave polygons:
// here Embree and our routines disagree often, and every disagreement must be
// grazing.
TEST(Embree, RaysThroughEdgesAndCornersDisagreeOnlyWhenGrazing) {
    const std::uint64_t seed = 6;
    Rng rng(seed);
    const Geometry g = random_soup(rng, kTriangles | kPolygons, 200);
    const EmbreeScene embree(g);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Ray> rays;
    for (int i = 0; i < 20000; ++i) {
        const std::uint32_t p = static_cast<std::uint32_t>(rng() % g.size());
        std::vector<Vec3> v;
        if (g.type(p) == PrimType::Triangle) {
            const Triangle& t = g.triangle(p);
            v = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        } else {
            const auto pv = g.polygon_vertices(p);
            v.assign(pv.begin(), pv.end());
        }
        const std::size_t k = rng() % v.size();
        const Vec3 target =
            i % 4 == 0 ? v[k] : Vec3(v[k] + u(rng) * (v[(k + 1) % v.size()] - v[k]));
        Ray r;
        r.org = uniform_in(rng, Vec3::Constant(-0.2f), Vec3::Constant(1.2f));
        r.dir = target - r.org;
        rays.push_back(r);
    }
    std::vector<Hit> hits(rays.size());
    for (EmbreePath path : kPaths) {
        CrossCheck check(g, std::string("edge rays, ") + path_name(path), seed, true);
        embree.closest_hits(rays, hits, path);
        for (std::size_t i = 0; i < rays.size(); ++i)
            check.closest(rays[i], brute_closest(g, rays[i]), hits[i]);
    }
}

// ---- Unit checks -----------------------------------------------------------

double shoelace(std::span<const Vec3> v, int au, int av) {
    double a = 0;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
        a += double(v[j][au]) * v[i][av] - double(v[i][au]) * v[j][av];
    return 0.5 * a;
}

TEST(Embree, EarClippingCoversConcavePolygonsExactly) {
    Rng rng(11);
    for (int trial = 0; trial < 200; ++trial) {
        const int n = trial % 5 == 0 ? 144 : 4 + 2 * (trial % 20);
        const std::vector<Vec3> star = random_star(rng, n, Vec3(0.5f, 0.5f, 0.5f), 0.4f);
        Geometry g;
        const std::uint32_t id = g.add_polygon(star);
        const Polygon& poly = g.polygon(id);
        const auto tris = lcts::triangulate_polygon(star, poly.axis_u, poly.axis_v);
        ASSERT_EQ(tris.size(), static_cast<std::size_t>(n - 2)) << "trial " << trial;
        const double area = shoelace(star, poly.axis_u, poly.axis_v);
        double sum = 0;
        for (const auto& t : tris) {
            const std::array<Vec3, 3> v{star[t[0]], star[t[1]], star[t[2]]};
            const double a = shoelace(v, poly.axis_u, poly.axis_v);
            EXPECT_GT(a * area, 0.0) << "ear with flipped orientation, trial " << trial;
            sum += a;
            // The ear's centroid lies inside the polygon (a fan would fail here).
            const Vec3 c = (v[0] + v[1] + v[2]) / 3.0f;
            float tt = 0;
            EXPECT_TRUE(g.intersect(id, Ray{c + poly.normal, -poly.normal, 0, 2}, tt))
                << "ear outside the polygon, trial " << trial;
        }
        EXPECT_NEAR(sum, area, 1e-5 * std::abs(area)) << "trial " << trial;
    }
}

TEST(Embree, GrazingCriterionSeparatesEdgesFromInteriors) {
    Geometry g;
    const std::uint32_t tri = g.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    const std::uint32_t sph = g.add_sphere({3, 0, 0}, 1);
    const Ray centre{{0.25f, 0.25f, 1}, {0, 0, -1}, 0, kInfinity};
    EXPECT_FALSE(is_grazing(g, 4.0f, centre, {1.0f, tri}));
    const Ray edge{{0.5f, 1e-6f, 1}, {0, 0, -1}, 0, kInfinity};
    EXPECT_TRUE(is_grazing(g, 4.0f, edge, {1.0f, tri}));
    const Ray head_on{{3, 0, 5}, {0, 0, -1}, 0, kInfinity};
    EXPECT_FALSE(is_grazing(g, 4.0f, head_on, {4.0f, sph}));
    const Ray tangent{{4, 0, 5}, {0, 0, -1}, 0, kInfinity};
    EXPECT_TRUE(is_grazing(g, 4.0f, tangent, {5.0f, sph}));
}

TEST(Embree, EmptyGeometryMissesEverything) {
    const Geometry g;
    const EmbreeScene embree(g);
    EXPECT_EQ(embree.triangle_count(), 0u);
    const Ray r{{0, 0, 0}, {1, 0, 0}, 0, kInfinity};
    EXPECT_FALSE(embree.closest_hit(r).valid());
    EXPECT_FALSE(embree.occluded(r));
}

TEST(Embree, MapsIdsAndHonoursSegmentsAndIgnores) {
    Geometry g;
    const std::uint32_t s = g.add_sphere({0, 0, 5}, 1);
    const std::array<Vec3, 4> quad{Vec3(-1, -1, 8), Vec3(1, -1, 8), Vec3(1, 1, 8),
                                   Vec3(-1, 1, 8)};
    const std::uint32_t q = g.add_polygon(quad);
    const std::uint32_t c = g.add_cone({0, 0, 10}, 1, {0, 0, 12}, 1);
    const EmbreeScene embree(g);
    EXPECT_EQ(embree.triangle_count(), 2u);
    const Ray r{{0, 0, 0}, {0, 0, 1}, 0, kInfinity};
    EXPECT_EQ(embree.closest_hit(r).prim, s);
    EXPECT_FLOAT_EQ(embree.closest_hit(r).t, 4.0f);
    EXPECT_EQ(embree.closest_hit(r, IgnorePrims{s, kNoPrimitive}).prim, q);
    EXPECT_FLOAT_EQ(embree.closest_hit(r, IgnorePrims{s, kNoPrimitive}).t, 8.0f);
    EXPECT_FALSE(embree.closest_hit(r, IgnorePrims{s, q}).valid());  // inside the tube
    EXPECT_FALSE(embree.occluded(r, IgnorePrims{s, q}));
    const Ray sideways{{-3, 0, 11}, {1, 0, 0}, 0, kInfinity};
    EXPECT_EQ(embree.closest_hit(sideways).prim, c);
    EXPECT_FLOAT_EQ(embree.closest_hit(sideways).t, 2.0f);
    EXPECT_FALSE(embree.occluded(sideways, IgnorePrims{c, kNoPrimitive}));
    EXPECT_TRUE(embree.occluded(sideways, IgnorePrims{s, q}));
    EXPECT_FALSE(embree.occluded(Ray{{0, 0, 0}, {0, 0, 1}, 0, 3.9f}));
    EXPECT_FALSE(embree.occluded(Ray{{0, 0, 0}, {0, 0, 1}, 5, 4}));  // empty segment
    EXPECT_GE(embree.commit_seconds(), 0.0);
}

// ---- Real scenes -----------------------------------------------------------

// Primary rays of a scene's camera, random segments inside its box, and
// surface-to-surface segments between random polygon points (with the two
// endpoint primitives ignored, as the solver does).
void check_scene(const std::filesystem::path& file, int res, int n_segments) {
    SCOPED_TRACE(file.string());
    const Scene scene = load_scene(file);
    const Geometry& g = scene.geometry;
    const KdTree tree(g, params_for(KdPreset::Default));
    const EmbreeScene embree(g);
    Rng rng(7);

    std::vector<Ray> rays;
    if (scene.camera)
        for (int y = 0; y < res; ++y)
            for (int x = 0; x < res; ++x)
                rays.push_back(scene.camera->primary_ray(x, y, res));
    const Aabb box = g.bounds();
    for (int i = 0; i < n_segments; ++i) {
        Ray r;
        r.org = uniform_in(rng, box.lo, box.hi);
        r.dir = uniform_in(rng, box.lo, box.hi) - r.org;
        r.tmax = rng() % 2 ? 1.0f : kInfinity;
        rays.push_back(r);
    }
    TraversalCounters counters;
    for (EmbreePath path : {EmbreePath::Single, EmbreePath::Stream}) {
        CrossCheck check(g, file.filename().string() + " closest, " + path_name(path), 7);
        std::vector<Hit> hits(rays.size());
        embree.closest_hits(rays, hits, path, path == EmbreePath::Stream);
        for (std::size_t i = 0; i < rays.size(); ++i)
            check.closest(rays[i], closest_hit(tree, rays[i], counters), hits[i]);
    }

    // Surface-to-surface segments between points of random polygons/triangles.
    std::vector<std::uint32_t> flat;
    for (std::uint32_t p = 0; p < g.size(); ++p)
        if (g.type(p) != PrimType::Sphere && g.type(p) != PrimType::Cone)
            flat.push_back(p);
    if (flat.size() < 2) return;
    auto sample = [&](std::uint32_t p) {
        std::uniform_real_distribution<float> u(0.0f, 1.0f);
        std::vector<Vec3> v;
        if (g.type(p) == PrimType::Triangle) {
            const Triangle& t = g.triangle(p);
            v = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        } else {
            const auto pv = g.polygon_vertices(p);
            v.assign(pv.begin(), pv.end());
        }
        const Polygon* poly = g.type(p) == PrimType::Triangle ? nullptr : &g.polygon(p);
        const auto tris = lcts::triangulate_polygon(v, poly ? poly->axis_u : 0,
                                                    poly ? poly->axis_v : 1);
        const auto& t = tris.empty() ? std::array<std::uint32_t, 3>{0, 1, 2}
                                     : tris[rng() % tris.size()];
        float a = u(rng), b = u(rng);
        if (a + b > 1) a = 1 - a, b = 1 - b;
        return Vec3(v[t[0]] + a * (v[t[1]] - v[t[0]]) + b * (v[t[2]] - v[t[0]]));
    };
    std::vector<Ray> segs;
    std::vector<IgnorePrims> ignore;
    for (int i = 0; i < n_segments; ++i) {
        const std::uint32_t p = flat[rng() % flat.size()], q = flat[rng() % flat.size()];
        if (p == q) continue;
        Ray r;
        r.org = sample(p);
        r.dir = sample(q) - r.org;
        r.tmin = 0;
        r.tmax = 1;
        // A segment in the plane of its own patch (coplanar patches, as on
        // tetra's big faces) has no defined answer and zero form factor: the
        // solver never asks, so neither do we.
        const float len = r.dir.norm();
        if (std::abs(geometric_normal(g, p, r.org).dot(r.dir)) <= kCosEps * len ||
            std::abs(geometric_normal(g, q, r.org).dot(r.dir)) <= kCosEps * len)
            continue;
        segs.push_back(r);
        ignore.push_back(IgnorePrims{p, q});
    }
    for (EmbreePath path : kPaths) {
        CrossCheck check(
            g, file.filename().string() + " surface segments, " + path_name(path), 7);
        std::vector<std::uint8_t> occ(segs.size());
        embree.occluded(segs, occ, path, false, ignore);
        for (std::size_t i = 0; i < segs.size(); ++i)
            check.occlusion(segs[i], ignore[i],
                            any_hit(tree, segs[i], counters, ignore[i]), occ[i] != 0,
                            embree);
    }
}

TEST(Embree, CornellBoxMatchesKdTree) {
    check_scene(test::source_dir() / "scenes" / "cornell-box.obj", 128, 20000);
}

class EmbreeSpd : public ::testing::TestWithParam<const char*> {};

TEST_P(EmbreeSpd, MatchesKdTree) {
    LCTS_REQUIRE_SHARED();
    check_scene(test::shared_dir() / "data" / "spd" / (std::string(GetParam()) + ".nff"),
                128, 10000);
}

INSTANTIATE_TEST_SUITE_P(Spd, EmbreeSpd,
                         ::testing::Values("balls", "gears", "lattice", "mount", "rings",
                                           "teapot", "tetra", "tree"));

TEST(Embree, GearsPolygonsTriangulateToTheirArea) {
    LCTS_REQUIRE_SHARED();
    const Scene scene = load_scene(test::shared_dir() / "data" / "spd" / "gears.nff");
    const Geometry& g = scene.geometry;
    int concave_big = 0;
    for (std::uint32_t p = 0; p < g.size(); ++p) {
        if (g.type(p) != PrimType::Polygon) continue;
        const Polygon& poly = g.polygon(p);
        const auto v = g.polygon_vertices(p);
        const auto tris = lcts::triangulate_polygon(v, poly.axis_u, poly.axis_v);
        const double area = std::abs(shoelace(v, poly.axis_u, poly.axis_v));
        double sum = 0;
        for (const auto& t : tris) {
            const std::array<Vec3, 3> e{v[t[0]], v[t[1]], v[t[2]]};
            sum += std::abs(shoelace(e, poly.axis_u, poly.axis_v));
        }
        EXPECT_NEAR(sum, area, 1e-4 * area)
            << "polygon " << p << " (" << v.size() << " corners)";
        if (v.size() == 144) ++concave_big;
    }
    EXPECT_GT(concave_big, 0) << "gears should contain 144-gons";
}

}  // namespace
}  // namespace lcts

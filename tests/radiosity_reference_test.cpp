// The hierarchical Cornell box against a brute-force reference (issue 3, test h).
//
// The reference is built here, independently of the hierarchical machinery: every
// input patch is cut into a uniform grid of elements of about equal area; the form
// factor of every element pair is the analytic point-to-polygon contour formula
// (Lambert; REFERENCES §5, written out again below) at stratified receiver points,
// each point weighted by one visibility segment to a stratified point of the part of
// the source element in front of it, cast with Embree; then Jacobi iteration of
// B = E + ρ Σ_j F_ij B_j to convergence, RGB. Nothing is stored: the reference is
// regenerated on every run (seeded, so it is the same every time).
//
// The hierarchical solution (SolverParams defaults plus the per-element variation
// criteria, receiver 2e-2 and source 2e-3) is averaged over each reference element
// by exact polygon overlap with its leaves and compared surface by surface: the five
// walls and the five visible faces of each block. The reference's own form factors
// are checked on each surface against an independent estimate: the fraction of
// cosine-weighted hemisphere rays from each element that first hit the front side
// of a patch. (A one-off path tracer with next-event estimation, not kept,
// 40 000 paths per element, agreed with the reference on 16 elements within 0.3–2.7 %.)
//
// Both meshes are of the same patches, so neither has the floor under the blocks
// (make_patches cuts it away). Measured: RMS per wall floor 1.4 %, ceiling 1.3 %,
// back 1.6 %, left 1.6 %, right 1.3 % (wall means within 0.03–0.18 %), 24 294
// leaves. At the default settings (BF refinement alone) it is floor 6.9 %, ceiling
// 9.5 %, back 4.8 %, left 6.6 %, right 4.0 %: leaves coarser than the reference
// where the radiosity varies, and a ceiling 1.6 % dark (2.3 % before the cut;
// docs/design-notes.md, "Energy").
#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "lcts/scene/load.h"
#include "lcts/util/timer.h"
#include "lcts/visibility/embree_scene.h"
#include "lcts/visibility/oracle.h"  // splitmix64
#include "radiosity/patches.h"
#include "radiosity/solver.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using lcts::Vec3d;

// Reference settings.
constexpr int kReferenceElements = 2000;  ///< aimed-at element count (all patches)
constexpr std::size_t kStrata = 4;  ///< k: k×k receiver points per pair, a segment each
constexpr std::size_t kSamples = kStrata * kStrata;
/// k for a near pair (centroids closer than twice the larger element's
/// diameter), where the point form factor varies most over the receiver: with
/// 4 × 4 points, the short block's front face's ΣF (a third of it from the
/// floor elements along its bottom edge) came out 0.6 % low, ±0.5 %.
constexpr std::size_t kNearStrata = 16;
constexpr double kJacobiTolerance = 1e-7;  ///< largest relative change per sweep
constexpr std::uint64_t kSeed = 0x5eed'c0de'2024'0003ull;

/// Uniform double in (0, 1) (never 0 or 1: samples stay off element edges).
double uniform(std::uint64_t& state) {
    return (static_cast<double>(lcts::splitmix64(state) >> 11) + 0.5) * 0x1.0p-53;
}

// ---------------------------------------------------------------------------
// Uniform mesh

double polygon_area(std::span<const Vec3d> v) {
    Vec3d n = Vec3d::Zero();
    for (std::size_t i = 0; i < v.size(); ++i) n += v[i].cross(v[(i + 1) % v.size()]);
    return 0.5 * n.norm();
}

/// A reference element: a convex quad (count 4) or triangle (count 3) of one
/// input patch, counter-clockwise about the patch normal.
///
/// Parameterisation of [0, 1)²: x(s, t) = v0 + s·a + t·b + s·t·c, bilinear on a
/// quad (a = v1 − v0, b = v3 − v0, c = v2 − v1 − v3 + v0); on a triangle
/// (a = v1 − v0, b = v2 − v0, c = 0) the square is first folded onto the
/// triangle s + t ≤ 1, which keeps it uniform in area. The area density is
/// J(s, t) = |∂x/∂s × ∂x/∂t| = |a×b + s·(a×c) + t·(c×b)|.
struct RefElement {
    std::array<Vec3d, 4> v{};
    int count = 4;
    std::uint32_t patch = 0;
    Vec3d normal = Vec3d::UnitZ();
    double area = 0.0;
    Vec3d centroid = Vec3d::Zero();  ///< of the corners; set by finish()
    double diameter = 0.0;           ///< largest corner distance; set by finish()
    Vec3d a = Vec3d::Zero(), b = Vec3d::Zero(), c = Vec3d::Zero();  ///< set by finish()
    Vec3d j0 = Vec3d::Zero(), js = Vec3d::Zero(),
          jt = Vec3d::Zero();  ///< J = |j0 + s·js + t·jt|

    std::span<const Vec3d> corners() const { return {v.data(), std::size_t(count)}; }

    /// Sets the area, centroid, diameter and parameterisation from the corners.
    void finish() {
        area = polygon_area(corners());
        centroid = Vec3d::Zero();
        diameter = 0.0;
        for (const Vec3d& p : corners()) {
            centroid += p;
            for (const Vec3d& q : corners())
                diameter = std::max(diameter, (p - q).norm());
        }
        centroid /= count;
        a = v[1] - v[0];
        b = (count == 4 ? v[3] : v[2]) - v[0];
        c = count == 4 ? Vec3d(v[2] - v[1] - v[3] + v[0]) : Vec3d::Zero();
        j0 = a.cross(b);
        js = a.cross(c);
        jt = c.cross(b);
    }
    Vec3d at(double s, double t) const {
        if (count == 3 && s + t > 1.0) {
            s = 1.0 - s;
            t = 1.0 - t;
        }
        return v[0] + s * a + t * b + (s * t) * c;
    }
    double jacobian(double s, double t) const {
        if (count == 3) return j0.norm();  // constant, folding included
        return (j0 + s * js + t * jt).norm();
    }
};

/// Cuts every patch into elements of about `target_area`: a quad into an
/// nu × nv grid of bilinear sub-quads (nu, nv from its longer opposite edges),
/// a triangle into n² triangles of equal area (n from its area).
std::vector<RefElement> uniform_mesh(const std::vector<InputPatch>& patches,
                                     double target_area) {
    const double h = std::sqrt(target_area);
    std::vector<RefElement> mesh;
    for (std::uint32_t p = 0; p < patches.size(); ++p) {
        const InputPatch& ip = patches[p];
        RefElement proto;
        proto.patch = p;
        proto.normal = ip.normal.cast<double>();
        const auto corner = [&](int i) { return ip.v[std::size_t(i)].cast<double>(); };
        if (ip.count == 4) {
            proto.count = 4;
            const auto divisions = [&](double a, double b) {
                return std::max(1, static_cast<int>(std::ceil(std::max(a, b) / h)));
            };
            const int nu =
                divisions((corner(1) - corner(0)).norm(), (corner(2) - corner(3)).norm());
            const int nv =
                divisions((corner(3) - corner(0)).norm(), (corner(2) - corner(1)).norm());
            RefElement whole = proto;
            for (int i = 0; i < 4; ++i) whole.v[i] = corner(i);
            whole.finish();
            for (int j = 0; j < nv; ++j)
                for (int i = 0; i < nu; ++i) {
                    RefElement e = proto;
                    const double s0 = double(i) / nu, s1 = double(i + 1) / nu;
                    const double t0 = double(j) / nv, t1 = double(j + 1) / nv;
                    e.v = {whole.at(s0, t0), whole.at(s1, t0), whole.at(s1, t1),
                           whole.at(s0, t1)};
                    e.finish();
                    mesh.push_back(e);
                }
        } else {
            proto.count = 3;
            const int n =
                std::max(1, static_cast<int>(std::ceil(std::sqrt(ip.area) / h)));
            const Vec3d o = corner(0), du = (corner(1) - o) / n, dv = (corner(2) - o) / n;
            const auto grid = [&](int a, int b) { return Vec3d(o + a * du + b * dv); };
            for (int b = 0; b < n; ++b)
                for (int a = 0; a + b < n; ++a) {
                    RefElement up = proto;  // same orientation as the patch
                    up.v = {grid(a, b), grid(a + 1, b), grid(a, b + 1), Vec3d::Zero()};
                    up.finish();
                    mesh.push_back(up);
                    if (a + b + 2 > n) continue;
                    RefElement down = proto;  // (a+1,b) → (a+1,b+1) → (a,b+1): also CCW
                    down.v = {grid(a + 1, b), grid(a + 1, b + 1), grid(a, b + 1),
                              Vec3d::Zero()};
                    down.finish();
                    mesh.push_back(down);
                }
        }
    }
    return mesh;
}

// ---------------------------------------------------------------------------
// Form factors and visibility

/// The part of convex polygon `poly` in the half-space n·(y − x) ≥ 0 that a
/// point x with normal n can see (Sutherland–Hodgman, one plane): at most one
/// vertex more than the polygon.
struct FrontPart {
    std::array<Vec3d, 8> v{};
    std::size_t count = 0;
    std::span<const Vec3d> view() const { return {v.data(), count}; }
};
FrontPart front_part(const Vec3d& x, const Vec3d& n, std::span<const Vec3d> poly) {
    FrontPart out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec3d& a = poly[i];
        const Vec3d& b = poly[(i + 1) % poly.size()];
        const double da = n.dot(a - x), db = n.dot(b - x);
        if (da >= 0.0) out.v[out.count++] = a;
        if ((da >= 0.0) != (db >= 0.0))
            out.v[out.count++] = a + (da / (da - db)) * (b - a);
    }
    return out;
}

/// Form factor from a differential area at `x` (unit normal `n`) to the part
/// `front` of a convex polygon that x can see (front_part), by Lambert's
/// contour formula F = (1/2π) |Σ_i γ_i n·(r_i × r_{i+1})/|r_i × r_{i+1}||,
/// r_i = v_i − x, γ_i the angle between r_i and r_{i+1}. `x` must lie in front
/// of the polygon and not on it.
double point_to_front_part(const Vec3d& x, const Vec3d& n, const FrontPart& front) {
    const std::size_t m = front.count;
    if (m < 3) return 0.0;
    double sum = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
        const Vec3d a = front.v[i] - x, b = front.v[(i + 1) % m] - x;
        const Vec3d c = a.cross(b);
        const double len = c.norm();
        if (len == 0.0) continue;  // collinear with x: the edge subtends no angle
        sum += std::atan2(len, a.dot(b)) * n.dot(c) / len;
    }
    return std::abs(sum) / (2.0 * std::numbers::pi);
}

/// The point of convex polygon `poly` at (u, v) in [0,1)², uniform by area: u
/// picks a fan triangle from the first vertex by area and is rescaled, then
/// (u', v) map onto that triangle.
Vec3d uniform_point(std::span<const Vec3d> poly, double u, double v) {
    double total = 0.0;
    std::array<double, 8> area{};
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
        area[i] = 0.5 * (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]).norm();
        total += area[i];
    }
    double pick = u * total;
    std::size_t t = 1;
    while (t + 2 < poly.size() && pick > area[t]) pick -= area[t++];
    double s = area[t] > 0.0 ? std::clamp(pick / area[t], 0.0, 1.0) : 0.0, w = v;
    if (s + w > 1.0) {
        s = 1.0 - s;
        w = 1.0 - w;
    }
    return poly[0] + s * (poly[t] - poly[0]) + w * (poly[t + 1] - poly[0]);
}

/// True when some corner of `b` lies strictly in front of `a`'s plane and some
/// corner of `a` strictly in front of `b`'s: otherwise no light passes a → b.
bool face_each_other(const RefElement& a, const RefElement& b, double tol) {
    const auto any_in_front = [tol](const RefElement& plane, const RefElement& pts) {
        for (const Vec3d& p : pts.corners())
            if (plane.normal.dot(p - plane.v[0]) > tol) return true;
        return false;
    };
    return any_in_front(a, b) && any_in_front(b, a);
}

/// k×k jittered points of the unit square, row by row, into `out`.
void stratified(std::uint64_t& state, std::size_t k,
                std::vector<std::array<double, 2>>& out) {
    out.resize(k * k);
    const double dk = static_cast<double>(k);
    for (std::size_t j = 0; j < k; ++j)
        for (std::size_t i = 0; i < k; ++i)
            out[j * k + i] = {(double(i) + uniform(state)) / dk,
                              (double(j) + uniform(state)) / dk};
}

/// True when the centroids of `a` and `b` are closer than twice the larger
/// element's diameter.
bool near_pair(const RefElement& a, const RefElement& b) {
    return (a.centroid - b.centroid).norm() < 2.0 * std::max(a.diameter, b.diameter);
}

/// One row of the form-factor matrix: (source element, F_receiver,source).
using Row = std::vector<std::pair<std::uint32_t, double>>;

/// F_ij for every source j of receiver element i:
///   F_ij ≈ Σ_s w_s F(x_s → P_j) v(x_s, y_s) / Σ_s w_s,
/// x_s the N = k² stratified receiver points (k = kStrata, kNearStrata for a
/// near_pair), F the contour formula over the
/// part of P_j in front of x_s, v = 1 when the segment from x_s to y_s is
/// unoccluded, y_s uniform by area on that same front part at the stratified
/// source points in a random order (a seeded permutation per pair), w_s =
/// J_i(x_s) the area density of the receiver's parameterisation. This
/// estimates (1/A_i) ∫_{A_i} F(x → P_j) V(x, P_j) dA_x with V the fraction of
/// the front part's area seen from x. (A y_s on P_j behind x's plane would
/// test a segment that no light follows: such segments, from block faces to
/// floor pieces that straddle the faces' planes, made the blocks' form-factor
/// sums up to 1.8 % lower than the hemisphere rays'.) The two elements' own
/// primitives are ignored by the segments.
Row form_factor_row(std::uint32_t i, const std::vector<RefElement>& mesh,
                    const std::vector<InputPatch>& patches, const lcts::EmbreeScene& rt,
                    double plane_tol) {
    const RefElement& ri = mesh[i];
    Row row;
    std::vector<lcts::Ray> rays;
    std::vector<double> point_ff, weight;
    std::vector<std::uint8_t> blocked;
    std::vector<std::array<double, 2>> recv, src;
    std::vector<std::size_t> order;
    for (std::uint32_t j = 0; j < mesh.size(); ++j) {
        const RefElement& sj = mesh[j];
        if (sj.patch == ri.patch || !face_each_other(ri, sj, plane_tol)) continue;
        std::uint64_t state = kSeed ^ (std::uint64_t(i) << 32 | j);
        lcts::splitmix64(state);
        const std::size_t k = near_pair(ri, sj) ? kNearStrata : kStrata;
        const std::size_t samples = k * k;
        stratified(state, k, recv);
        stratified(state, k, src);
        order.resize(samples);
        for (std::size_t s = 0; s < samples; ++s) order[s] = s;
        for (std::size_t s = samples - 1; s > 0; --s)  // Fisher–Yates
            std::swap(order[s], order[lcts::splitmix64(state) % (s + 1)]);
        rays.resize(samples);
        point_ff.resize(samples);
        weight.resize(samples);
        blocked.resize(samples);
        int live = 0;
        double weights = 0.0;
        for (std::size_t s = 0; s < samples; ++s) {
            const auto& p = recv[s];
            const auto& q = src[order[s]];
            const Vec3d x = ri.at(p[0], p[1]);
            // Nothing of P_j is seen from a point behind its plane.
            const FrontPart front = (x - sj.v[0]).dot(sj.normal) > 0.0
                                        ? front_part(x, ri.normal, sj.corners())
                                        : FrontPart{};
            point_ff[s] = point_to_front_part(x, ri.normal, front);
            weight[s] = ri.jacobian(p[0], p[1]);
            weights += weight[s];
            const Vec3d y =
                point_ff[s] > 0.0 ? uniform_point(front.view(), q[0], q[1]) : x;
            rays[s] = lcts::Ray{x.cast<float>(), (y - x).cast<float>(), 0.0f, 1.0f};
            live += point_ff[s] > 0.0 ? 1 : 0;
        }
        if (live == 0) continue;
        const lcts::IgnorePrims ignore(patches[ri.patch].prim, patches[sj.patch].prim);
        rt.occluded(rays, blocked, lcts::EmbreePath::Single, false,
                    std::span<const lcts::IgnorePrims>(&ignore, 1));
        double f = 0.0;
        for (std::size_t s = 0; s < samples; ++s)
            if (blocked[s] == 0) f += weight[s] * point_ff[s];
        if (f > 0.0) row.emplace_back(j, f / weights);
    }
    return row;
}

// ---------------------------------------------------------------------------
// The reference solution

struct Reference {
    std::vector<RefElement> mesh;
    std::vector<Vec3d> radiosity;  ///< per element, RGB
    std::vector<double> row_sum;   ///< Σ_j F_ij per element
    int iterations = 0;
};

/// Meshes `patches` uniformly, computes the form factors (Embree over `scene`)
/// and iterates B = E + ρ F B (Jacobi) until the largest relative change of an
/// element channel in one sweep is below kJacobiTolerance.
Reference brute_force_reference(const lcts::Scene& scene,
                                const std::vector<InputPatch>& patches) {
    Reference ref;
    double total_area = 0.0, extent = 0.0;
    for (const InputPatch& p : patches) {
        total_area += p.area;
        for (int i = 0; i < p.count; ++i)
            extent = std::max(extent, double(p.v[i].cwiseAbs().maxCoeff()));
    }
    ref.mesh = uniform_mesh(patches, total_area / kReferenceElements);
    const std::vector<RefElement>& mesh = ref.mesh;
    const std::size_t n = mesh.size();

    // Form factors, one row per receiver (rows are independent and seeded).
    const lcts::EmbreeScene rt(scene.geometry);
    std::vector<Row> rows(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i)
                              rows[i] = form_factor_row(std::uint32_t(i), mesh, patches,
                                                        rt, 1e-9 * extent);
                      });
    for (const Row& row : rows) {
        double sum = 0.0;
        for (const auto& [j, f] : row) sum += f;
        ref.row_sum.push_back(sum);
    }

    // Jacobi iteration: every element gathers the previous sweep's B.
    std::vector<Vec3d> b(n), next(n);
    double floor = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        b[i] = patches[mesh[i].patch].emission.cast<double>();
        floor = std::max(floor, b[i].maxCoeff());
    }
    floor *= 1e-9;
    for (ref.iterations = 1; ref.iterations <= 10000; ++ref.iterations) {
        double change = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            Vec3d gathered = Vec3d::Zero();
            for (const auto& [j, f] : rows[i]) gathered += f * b[j];
            const InputPatch& p = patches[mesh[i].patch];
            next[i] = p.emission.cast<double>() +
                      p.reflectance.cast<double>().cwiseProduct(gathered);
            for (int c = 0; c < 3; ++c)
                change = std::max(
                    change, std::abs(next[i][c] - b[i][c]) / std::max(next[i][c], floor));
        }
        b.swap(next);
        if (change < kJacobiTolerance) break;
    }
    ref.radiosity = std::move(b);
    return ref;
}

/// An independent check of the form factors: the fraction of cosine-weighted
/// directions from uniform points of each element whose first hit is the front
/// side of a patch, from rays[k] directions for element k. That is Σ_j F_ij
/// with occlusion, exactly (a back side receives nothing; what is left escapes
/// through the open front of the box).
std::vector<double> hemisphere_hit_fraction(const lcts::Scene& scene,
                                            const std::vector<InputPatch>& patches,
                                            const std::vector<RefElement>& mesh,
                                            const std::vector<int>& rays) {
    std::vector<Vec3> prim_normal(scene.geometry.size(), Vec3::Zero());
    for (const InputPatch& p : patches) prim_normal[p.prim] = p.normal;
    const lcts::EmbreeScene rt(scene.geometry);
    std::vector<double> out(mesh.size());
    tbb::parallel_for(std::size_t(0), mesh.size(), [&](std::size_t k) {
        const RefElement& e = mesh[k];
        const Vec3d t1 = (e.v[1] - e.v[0]).normalized(), t2 = e.normal.cross(t1);
        const lcts::IgnorePrims own(patches[e.patch].prim, lcts::kNoPrimitive);
        std::uint64_t state = kSeed ^ (0xc105'0000'0000ull + k);
        int front = 0;
        for (int m = 0; m < rays[k]; ++m) {
            const Vec3d x = e.at(uniform(state), uniform(state));
            // Cosine-weighted direction (Malley: a uniform disc point lifted).
            const double r2 = uniform(state),
                         phi = 2.0 * std::numbers::pi * uniform(state);
            const Vec3d d = std::sqrt(r2) * (std::cos(phi) * t1 + std::sin(phi) * t2) +
                            std::sqrt(1.0 - r2) * e.normal;
            const lcts::Ray ray{x.cast<float>(), d.cast<float>(), 0.0f, lcts::kInfinity};
            const lcts::Hit hit = rt.closest_hit(ray, own);
            if (hit.prim != lcts::kNoPrimitive &&
                prim_normal[hit.prim].dot(ray.dir) < 0.0f)
                ++front;
        }
        out[k] = double(front) / rays[k];
    });
    return out;
}

/// Σ F·V over the links of every element and of its ancestors: for a leaf, the
/// total (occluded) form factor the hierarchical solution gathers with.
std::vector<double> hierarchical_transport(const Solution& sol) {
    std::vector<double> sum(sol.elements.size(), 0.0);
    for (std::size_t e = 0; e < sol.elements.size(); ++e) {
        for (const Link& l : sol.links[e]) sum[e] += l.transport();
        // Children are created after their parent: its sum is complete.
        if (sol.elements[e].parent >= 0)
            sum[e] += sum[std::size_t(sol.elements[e].parent)];
    }
    return sum;
}

// ---------------------------------------------------------------------------
// The hierarchical solution over the reference elements

using Vec2d = Eigen::Vector2d;

double area_2d(const std::vector<Vec2d>& p) {
    double a = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec2d& u = p[i];
        const Vec2d& v = p[(i + 1) % p.size()];
        a += u.x() * v.y() - u.y() * v.x();
    }
    return 0.5 * a;
}

/// Area of the intersection of two convex counter-clockwise polygons: `subject`
/// clipped by every edge of `clip` (Sutherland–Hodgman).
double overlap_area(std::vector<Vec2d> subject, const std::vector<Vec2d>& clip) {
    for (std::size_t e = 0; e < clip.size() && !subject.empty(); ++e) {
        const Vec2d a = clip[e], d = clip[(e + 1) % clip.size()] - a;
        const auto side = [&](const Vec2d& p) {  // > 0: left of the edge (inside)
            return d.x() * (p.y() - a.y()) - d.y() * (p.x() - a.x());
        };
        std::vector<Vec2d> out;
        for (std::size_t i = 0; i < subject.size(); ++i) {
            const Vec2d& p = subject[i];
            const Vec2d& q = subject[(i + 1) % subject.size()];
            const double sp = side(p), sq = side(q);
            if (sp >= 0.0) out.push_back(p);
            if ((sp >= 0.0) != (sq >= 0.0)) out.push_back(p + (sp / (sp - sq)) * (q - p));
        }
        subject = std::move(out);
    }
    return subject.size() < 3 ? 0.0 : area_2d(subject);
}

/// For every reference element, the area-weighted average of the radiosity of
/// the hierarchical leaves over it: Σ_leaf |leaf ∩ e| B_leaf / Σ_leaf |leaf ∩ e|,
/// computed in the patch's plane. `coverage` receives Σ_leaf |leaf ∩ e| / |e|
/// (1 when the leaves tile the patch).
std::vector<Vec3d> leaves_over(const Solution& sol, const std::vector<RefElement>& mesh,
                               std::vector<double>& coverage) {
    // Leaves of each patch, as 2D polygons in the patch's plane (u, w, n right-handed).
    struct Leaf {
        std::vector<Vec2d> poly;
        Vec2d lo, hi;
        Vec3d radiosity;
    };
    const std::size_t np = sol.patches.size();
    std::vector<Vec3d> origin(np), axis_u(np), axis_w(np);
    for (std::size_t p = 0; p < np; ++p) {
        const InputPatch& ip = sol.patches[p];
        origin[p] = ip.v[0].cast<double>();
        axis_u[p] = (ip.v[1] - ip.v[0]).cast<double>().normalized();
        axis_w[p] = ip.normal.cast<double>().cross(axis_u[p]).normalized();
    }
    const auto project = [&](std::uint32_t p, const Vec3d& x) {
        const Vec3d d = x - origin[p];
        return Vec2d(d.dot(axis_u[p]), d.dot(axis_w[p]));
    };
    std::vector<std::vector<Leaf>> leaves(np);
    for (std::uint32_t id : sol.leaves()) {
        const Element& e = sol.elements[id];
        Leaf l;
        for (const Vec3& c : e.corners())
            l.poly.push_back(project(e.patch, c.cast<double>()));
        l.lo = l.hi = l.poly[0];
        for (const Vec2d& q : l.poly) {
            l.lo = l.lo.cwiseMin(q);
            l.hi = l.hi.cwiseMax(q);
        }
        l.radiosity = e.radiosity.cast<double>();
        leaves[e.patch].push_back(std::move(l));
    }
    std::vector<Vec3d> out(mesh.size(), Vec3d::Zero());
    coverage.assign(mesh.size(), 0.0);
    tbb::parallel_for(std::size_t(0), mesh.size(), [&](std::size_t k) {
        const RefElement& r = mesh[k];
        std::vector<Vec2d> poly;
        for (const Vec3d& c : r.corners()) poly.push_back(project(r.patch, c));
        Vec2d lo = poly[0], hi = poly[0];
        for (const Vec2d& q : poly) {
            lo = lo.cwiseMin(q);
            hi = hi.cwiseMax(q);
        }
        Vec3d sum = Vec3d::Zero();
        double area = 0.0;
        for (const Leaf& l : leaves[r.patch]) {
            if ((l.lo.array() > hi.array()).any() || (l.hi.array() < lo.array()).any())
                continue;
            const double a = overlap_area(l.poly, poly);
            sum += a * l.radiosity;
            area += a;
        }
        out[k] = area > 0.0 ? Vec3d(sum / area) : Vec3d::Zero();
        coverage[k] = area / r.area;
    });
    return out;
}

// ---------------------------------------------------------------------------
// Walls

/// The wall a patch belongs to: a non-emitting patch whose normal is within 2.6°
/// of an axis and which lies on the side of the scene's bounding box it faces
/// away from (within 1% of the box size); empty for the light, "blocks" for the
/// rest (the faces of the two blocks).
// The surface a patch belongs to: a wall, or a face of the short or the tall
// block named by its normal's dominant direction ("tall block -z" faces the
// open front); empty for the light.
std::string surface_of(const InputPatch& p, const lcts::Aabb& box) {
    if (p.emission.maxCoeff() > 0.0f) return {};
    Vec3 c = Vec3::Zero();
    float top = box.lo.y();
    for (int i = 0; i < p.count; ++i) {
        c += p.v[std::size_t(i)];
        top = std::max(top, p.v[std::size_t(i)].y());
    }
    c /= float(p.count);
    const float tol = 0.01f * box.extent().maxCoeff();
    const auto on = [&](int axis, float sign) {
        if (sign * p.normal[axis] < 0.999f) return false;
        const float plane = sign > 0 ? box.lo[axis] : box.hi[axis];
        return std::abs(c[axis] - plane) < tol;
    };
    if (on(1, +1)) return "floor";
    if (on(1, -1)) return "ceiling";
    if (on(2, -1)) return "back";
    if (on(0, -1)) return "left (red)";
    if (on(0, +1)) return "right (green)";
    // The short block is 165 mm high, the tall one 330 mm, the box 548.8 mm.
    const std::string block =
        top - box.lo.y() < 0.45f * box.extent().y() ? "short block " : "tall block ";
    int axis = 0;
    p.normal.cwiseAbs().maxCoeff(&axis);
    const char* const names[3][2] = {{"-x", "+x"}, {"-y", "top"}, {"-z", "+z"}};
    return block + names[axis][p.normal[axis] > 0.0f ? 1 : 0];
}

lcts::Scene cornell() {
    return lcts::load_scene(std::filesystem::path(LCTS_SOURCE_DIR) / "scenes" /
                            "cornell-box.obj");
}

// Metric, per surface W (a wall or a block's face; its reference elements e,
// areas a_e) and channel c:
//   rms_c = sqrt(Σ_e a_e (H_e,c − R_e,c)² / Σ_e a_e) / (Σ_e a_e R_e,c / Σ_e a_e),
//   mean_c = (Σ_e a_e (H_e,c − R_e,c) / Σ_e a_e) / (Σ_e a_e R_e,c / Σ_e a_e),
// R_e the reference radiosity of e, H_e the area-weighted average of the
// hierarchical leaves over e; a surface's figure is the largest of the three
// channels. Each wall must be within 2 % RMS and 0.5 % mean (measured: at
// most 1.6 % and 0.21 %; 0.84 % before links weighted their source's
// children, and the default settings' bias was −2.3 % on the ceiling), each
// block face within 5 % and 2 % (measured: 4.9 % and 1.9 %, on the short
// block's face towards the open front, whose mean radiosity is a tenth of the
// floor's; 36 reference elements).
TEST(RadiosityReference, CornellBoxSurfacesAgreeWithTheReference) {
    const lcts::Scene scene = cornell();

    lcts::Stopwatch clock;
    SolverParams params;
    params.receiver_variation = 2e-2;
    params.source_variation = 2e-3;
    const Solution sol = solve(scene, params);
    const double solve_seconds = clock.seconds();

    // The reference meshes the same input patches, so patch ids agree.
    const std::vector<InputPatch> patches = make_patches(scene);
    ASSERT_EQ(patches.size(), sol.patches.size());
    for (std::size_t p = 0; p < patches.size(); ++p)
        for (int i = 0; i < patches[p].count; ++i)
            ASSERT_EQ(patches[p].v[std::size_t(i)], sol.patches[p].v[std::size_t(i)]);

    clock.restart();
    const Reference ref = brute_force_reference(scene, patches);
    const double reference_seconds = clock.seconds();
    const std::vector<RefElement>& mesh = ref.mesh;
    const std::size_t n = mesh.size();
    ASSERT_GT(n, kReferenceElements * 3 / 4);
    ASSERT_LT(n, kReferenceElements * 3 / 2);
    ASSERT_LE(ref.iterations, 10000) << "Jacobi iteration did not converge";

    std::vector<double> coverage;
    const std::vector<Vec3d> hier = leaves_over(sol, mesh, coverage);
    for (std::size_t k = 0; k < n; ++k)
        ASSERT_NEAR(coverage[k], 1.0, 1e-4)
            << "leaves do not tile reference element " << k;
    const std::vector<double> transport = hierarchical_transport(sol);

    lcts::Aabb box;
    for (const InputPatch& p : patches)
        for (int i = 0; i < p.count; ++i) box.extend(p.v[std::size_t(i)]);
    // Per leaf and per reference element, its surface (empty for the light).
    std::vector<std::string> leaf_surface(sol.elements.size());
    for (std::uint32_t id : sol.leaves())
        leaf_surface[id] = surface_of(sol.patches[sol.elements[id].patch], box);
    std::vector<std::string> mesh_surface(n);
    for (std::size_t k = 0; k < n; ++k)
        mesh_surface[k] = surface_of(patches[mesh[k].patch], box);
    // The hemisphere rays' ΣF per element, with enough rays that their
    // binomial noise on a surface's mean ΣF, √((1 − f)/(f·N·count)) for N rays
    // on each of its count elements, is at most 0.1 % of it: 1024 rays per
    // element give f, then each surface gets the N that needs.
    std::vector<int> rays(n, 1024);
    const std::vector<double> first = hemisphere_hit_fraction(scene, patches, mesh, rays);
    std::map<std::string, std::pair<double, int>> first_sum;  // Σ f, count
    for (std::size_t k = 0; k < n; ++k) {
        first_sum[mesh_surface[k]].first += first[k];
        ++first_sum[mesh_surface[k]].second;
    }
    for (std::size_t k = 0; k < n; ++k) {
        const auto [sum, count] = first_sum[mesh_surface[k]];
        const double f = std::max(sum / count, 1e-3);
        rays[k] =
            std::max(1024, static_cast<int>(std::ceil((1.0 - f) / (f * count * 1e-6))));
    }
    const std::vector<double> closure =
        hemisphere_hit_fraction(scene, patches, mesh, rays);

    std::vector<std::string> surfaces = {"floor", "ceiling", "back", "left (red)",
                                         "right (green)"};
    for (const char* block : {"short block ", "tall block "})
        for (const char* face : {"-x", "+x", "-z", "+z", "top"})
            surfaces.push_back(std::string(block) + face);
    std::printf(
        "reference: %zu elements, %zu segments per pair (%zu near), %d Jacobi sweeps, "
        "%.1f s; hierarchical: %zu leaves, %zu links, %.1f s\n",
        n, kSamples, kNearStrata * kNearStrata, ref.iterations, reference_seconds,
        sol.stats.leaves, sol.stats.links, solve_seconds);
    std::printf("%-15s %5s  %-26s %-26s %-23s %s\n", "surface", "elems",
                "mean reference B (RGB)", "mean difference (RGB)", "RMS difference (RGB)",
                "mean ΣF: reference, hemisphere rays, hierarchical");
    for (const std::string& surface : surfaces) {
        double area = 0.0, f_ref = 0.0, f_rays = 0.0;
        Vec3d mean = Vec3d::Zero(), diff = Vec3d::Zero(), sq = Vec3d::Zero();
        int count = 0;
        for (std::size_t k = 0; k < n; ++k) {
            if (mesh_surface[k] != surface) continue;
            const double a = mesh[k].area;
            const Vec3d d = hier[k] - ref.radiosity[k];
            area += a;
            mean += a * ref.radiosity[k];
            diff += a * d;
            sq += a * d.cwiseProduct(d);
            f_ref += a * ref.row_sum[k];
            f_rays += a * closure[k];
            ++count;
        }
        ASSERT_GT(count, 0) << "no patch found for the " << surface;
        double leaf_area = 0.0, f_hier = 0.0;
        for (std::uint32_t id : sol.leaves())
            if (leaf_surface[id] == surface) {
                leaf_area += sol.elements[id].area;
                f_hier += sol.elements[id].area * transport[id];
            }
        mean /= area;
        f_ref /= area;
        f_rays /= area;
        f_hier /= leaf_area;
        const Vec3d bias = (diff / area).cwiseQuotient(mean);
        const Vec3d rms = (sq / area).cwiseSqrt().cwiseQuotient(mean);
        std::printf(
            "%-15s %5d  %7.4f %7.4f %7.4f   %+6.2f%% %+6.2f%% %+6.2f%%  %5.2f%% "
            "%5.2f%% %5.2f%%  %.4f %.4f %.4f\n",
            surface.c_str(), count, mean[0], mean[1], mean[2], 100 * bias[0],
            100 * bias[1], 100 * bias[2], 100 * rms[0], 100 * rms[1], 100 * rms[2], f_ref,
            f_rays, f_hier);
        std::string key = surface;
        std::erase_if(key, [](char c) { return c == '(' || c == ')'; });
        std::replace(key.begin(), key.end(), ' ', '_');
        testing::Test::RecordProperty("rms_percent_" + key,
                                      std::to_string(100 * rms.maxCoeff()));
        // The reference's form factors agree with the hemisphere rays (checks the
        // reference itself; the rays leave at most 0.1 % of noise).
        EXPECT_NEAR(f_ref, f_rays, 0.005 * f_rays)
            << surface << ": reference form factors";
        const bool wall = surface.find("block") == std::string::npos;
        EXPECT_LE(rms.maxCoeff(), wall ? 0.02 : 0.05)
            << surface << ": RMS relative difference (R, G, B) " << rms.transpose();
        EXPECT_LE(bias.cwiseAbs().maxCoeff(), wall ? 0.005 : 0.02)
            << surface << ": mean relative difference (R, G, B) " << bias.transpose();
    }
}

}  // namespace
}  // namespace radiosity

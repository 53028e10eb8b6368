#include "lcts/viewfactor/viewfactors.h"

#include <tbb/parallel_for.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <numbers>

#include "lcts/geometry/footprints.h"
#include "lcts/geometry/polygon.h"
#include "lcts/geometry/twins.h"
#include "lcts/shaft/shaft.h"
#include "lcts/util/timer.h"
#include "lcts/viewfactor/polygon_form_factor.h"
#include "lcts/viewfactor/shadows.h"
#include "lcts/visibility/shaft_oracle.h"

namespace lcts {
namespace {

// A convex polygon in both precisions: float for the oracle's samples, double
// for the contour integral.
struct Poly {
    std::vector<Vec3> f;
    std::vector<Vec3d> d;
    std::uint32_t prim = kNoPrimitive;
    std::uint32_t twin = kNoPrimitive;  // prim's back-to-back twin, if any
    double area = 0.0;
};

Poly make_poly(std::vector<Vec3d> d, std::uint32_t prim, std::uint32_t twin) {
    Poly p;
    // The oracle samples a copy shrunk by 1e-5 of its size toward the
    // centroid, so no segment ends within rounding of a neighbour sharing an
    // edge (which a ray test could count as a hit at t = 1).
    Vec3d c = Vec3d::Zero();
    for (const Vec3d& v : d) c += v;
    c /= static_cast<double>(d.size());
    p.f.reserve(d.size());
    for (const Vec3d& v : d) p.f.push_back((c + (1.0 - 1e-5) * (v - c)).cast<float>());
    p.area = polygon_area(d);
    p.d = std::move(d);
    p.prim = prim;
    p.twin = twin;
    return p;
}

// Splits a convex polygon in two across its longest extent along an edge
// direction, at the middle of that extent.
std::pair<Poly, Poly> split(const Poly& p) {
    const std::size_t n = p.d.size();
    Vec3d axis = Vec3d::UnitX();
    double best = -1.0, lo_best = 0.0, hi_best = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3d e = p.d[(i + 1) % n] - p.d[i];
        if (!(e.norm() > 0.0)) continue;
        const Vec3d u = e.normalized();
        double lo = INFINITY, hi = -INFINITY;
        for (const Vec3d& v : p.d) {
            lo = std::min(lo, u.dot(v));
            hi = std::max(hi, u.dot(v));
        }
        if (hi - lo > best) {
            best = hi - lo;
            axis = u;
            lo_best = lo;
            hi_best = hi;
        }
    }
    const double cut = 0.5 * (lo_best + hi_best);
    std::vector<Vec3d> a, b;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3d& x = p.d[i];
        const Vec3d& y = p.d[(i + 1) % n];
        const double dx = axis.dot(x) - cut, dy = axis.dot(y) - cut;
        if (dx <= 0.0) a.push_back(x);
        if (dx >= 0.0) b.push_back(x);
        if ((dx < 0.0 && dy > 0.0) || (dx > 0.0 && dy < 0.0)) {
            const Vec3d m = x + (dx / (dx - dy)) * (y - x);
            a.push_back(m);
            b.push_back(m);
        }
    }
    return {make_poly(std::move(a), p.prim, p.twin), make_poly(std::move(b), p.prim, p.twin)};
}

struct PairResult {
    std::uint32_t q = 0;
    double visible = 0.0;   // exchange area with occlusion
    double variance = 0.0;  // squared error bound of `visible`
};

struct Work {
    OracleCounters counters;
    std::uint64_t leaves = 0;
};

// Blockers a pair at the depth limit may have for its shadows to be
// integrated exactly, and pieces one point's shadows may make.
constexpr std::size_t kMaxShadowBlockers = 4;
constexpr int kMaxShadowPieces = 64;
// A pair whose form-factor kernel varies by more than this over it (the
// point-to-point value at the centroids against the exact G): its segments'
// weights are unequal, so few of them carry its estimate.
constexpr double kKernelVariation = 0.02;

// True when the kernel's value between the centroids of `r` and `s`, times
// their areas, differs from their exact exchange area `g` by more than
// kKernelVariation of it.
bool kernel_varies(const Poly& r, const Poly& s, double g) {
    Vec3d cr = Vec3d::Zero(), cs = Vec3d::Zero();
    for (const Vec3d& v : r.d) cr += v;
    for (const Vec3d& v : s.d) cs += v;
    const Vec3d d =
        cs / static_cast<double>(s.d.size()) - cr / static_cast<double>(r.d.size());
    const double d2 = d.squaredNorm();
    const Vec3d nr = newell_normal_d(r.d).normalized(),
                ns = newell_normal_d(s.d).normalized();
    const double centroids = r.area * s.area * std::max(0.0, nr.dot(d)) *
                             std::max(0.0, -ns.dot(d)) / (std::numbers::pi * d2 * d2);
    return !(std::abs(centroids - g) <= kKernelVariation * g);
}

// The standard error of a sampled visibility `a` of exchange area `g`: the
// segments counted as the effective sample size (Σw)²/Σw² of their weights
// (the form-factor kernel, unbounded near a shared edge); an answer every
// segment agrees on gets the error of the Laplace estimate (k + 1)/(n + 2).
double sampled_error(const VisibilityAnswer& a, double g) {
    const double v = a.visibility;
    const double n = std::max(1.0, a.effective_samples);
    double var = v * (1.0 - v);
    if (!(var > 0.0)) {
        const double p = (v * n + 1.0) / (n + 2.0);
        var = p * (1.0 - p);
    }
    return g * std::sqrt(var / n);
}

class Refiner {
  public:
    // `loops`: the vertex loops of the convex planar primitives (empty for the
    // others). `candidates`: lists the primitives that may block a pair (null:
    // every pair is queried, and those at the depth limit sampled); when it is
    // `oracle` itself, queries are answered from the lists it gathered.
    Refiner(const VisibilityOracle& oracle, const ViewFactorParams& params,
            const std::vector<std::vector<Vec3d>>& loops, const ShaftOracle* candidates)
        : m_oracle(oracle),
          m_params(params),
          m_loops(loops),
          m_candidates(candidates),
          m_oracle_is_candidates(candidates != nullptr &&
                                 &oracle ==
                                     static_cast<const VisibilityOracle*>(candidates)) {}

    // Adds the visible exchange area of receiver `r` ← source `s` (unoccluded
    // exchange area `g`) to `out`, refining while the bound exceeds `budget`.
    void refine(const Poly& r, const Poly& s, double g, double budget, int depth,
                const ShaftCandidates* parent_candidates, const OracleState* parent,
                std::uint64_t seed, PairResult& out, Work& work) const {
        // A pair none of whose possible blockers reaches into its convex hull
        // is visible. A pair at the depth limit is not split. Where the kernel
        // varies over it and what may block it is a few convex polygons,
        // their shadows are integrated exactly from stratified points of its
        // smaller piece; otherwise it casts twice the base segments at once.
        // (Casting more only when the first ones agree, as above the limit,
        // and keeping them, would bias it: an agreeing answer would be
        // replaced by one that is sometimes partial, never by a more agreeing
        // one.)
        const bool at_limit = depth >= m_params.max_depth;
        const bool shadows = at_limit && kernel_varies(r, s, g);
        ShaftCandidates candidates;
        // One list of blockers per level of the recursion, kept for reuse (a
        // deque keeps the upper levels' lists in place as it grows).
        thread_local std::deque<std::vector<std::vector<Vec3d>>> per_level;
        const auto level = static_cast<std::size_t>(depth);
        if (per_level.size() <= level) per_level.resize(level + 1);
        std::vector<std::vector<Vec3d>>& blockers = per_level[level];
        // The pair's hull, for its own queries (made before its halves').
        thread_local Shaft hull;
        // The shadows need every blocker; the test for none, the first.
        const bool known =
            m_candidates != nullptr &&
            hull_blockers(r, s, parent_candidates, shadows ? kMaxShadowBlockers + 1 : 1,
                          candidates, hull, blockers, work);
        if (known && blockers.empty()) {
            out.visible += g;
            ++work.leaves;
            return;
        }
        if (shadows && known && blockers.size() <= kMaxShadowBlockers &&
            estimate_from_shadows(r, s, g, blockers, seed, out, work))
            return;
        VisibilityQuery q;
        q.receiver = {r.f, r.prim, r.twin};
        q.source = {s.f, s.prim, s.twin};
        q.samples = at_limit ? 2 * m_params.rays : m_params.rays;
        q.seed = seed;
        q.parent = parent;
        q.want_state = !at_limit;
        // The shaft oracle answers from the lists just gathered.
        const auto query = [&](OracleCounters& c) {
            return m_oracle_is_candidates
                       ? m_candidates->query_with(q, candidates, hull, c)
                       : m_oracle.query(q, c);
        };
        VisibilityAnswer a;
        double v = 1.0, bound = 0.0;
        for (;;) {
            OracleCounters c;
            a = query(c);
            work.counters += c;
            v = a.visibility;
            if (c.links_without_rays > 0) {  // decided exactly
                out.visible += g * v;
                ++work.leaves;
                return;
            }
            const bool partial = v * (1.0 - v) > 0.0;
            // An answer every segment agrees on is exact when the segments met
            // no other primitive on their way (tests against a primitive whose
            // plane the segments touch only at their ends, such as a wall
            // beside the piece or a neighbour on its own wall, do not count);
            // when they did (something lies in the shaft) more segments are
            // cast (up to 4 times the base count) before the pair is split.
            if (!partial && c.intersections == c.end_plane_tests) {
                out.visible += g * v;
                ++work.leaves;
                return;
            }
            bound = sampled_error(a, g);
            if (at_limit || partial || bound <= budget || q.samples >= 4 * m_params.rays)
                break;
            q.samples *= 4;
        }
        if (at_limit) {
            out.visible += g * v;
            out.variance += bound * bound;
            ++work.leaves;
            return;
        }
        if (bound <= budget) {
            // The samples that chose to stop here would bias the estimate
            // toward uniform answers: estimate the leaf from fresh samples.
            std::uint64_t fresh = seed ^ 0x5bd1e995u;
            q.seed = splitmix64(fresh);
            q.parent = a.state.get();
            q.want_state = false;
            OracleCounters c2;
            const double v2 = query(c2).visibility;
            work.counters += c2;
            out.visible += g * v2;
            out.variance += bound * bound;
            ++work.leaves;
            return;
        }
        // Split the larger polygon; the halves' errors add in quadrature. The
        // first half may use half the squared budget, the second what the
        // first left (at least half): a half found visible leaves it all.
        std::uint64_t st = seed;
        const bool split_receiver = r.area >= s.area;
        const auto [half0, half1] = split(split_receiver ? r : s);
        // The halves' exchange areas add up to the whole's: one contour
        // integral gives both (a remainder within rounding of 0 is 0).
        const double g0 = split_receiver ? polygon_exchange_area(half0.d, s.d)
                                         : polygon_exchange_area(r.d, half0.d);
        const std::array<double, 2> gh{g0, g - g0 > 1e-12 * g ? g - g0 : 0.0};
        const double squared = budget * budget, start = out.variance;
        for (int k = 0; k < 2; ++k) {
            const Poly& half = k == 0 ? half0 : half1;
            const Poly& hr = split_receiver ? half : r;
            const Poly& hs = split_receiver ? s : half;
            const double used = out.variance - start;
            const double half_budget = std::sqrt(
                k == 0 ? 0.5 * squared : std::max(squared - used, 0.5 * squared));
            if (gh[k] > 0.0)
                refine(hr, hs, gh[k], half_budget, depth + 1,
                       m_candidates != nullptr ? &candidates : nullptr, a.state.get(),
                       splitmix64(st), out, work);
        }
    }

  private:
    // The pair's possible blockers, exactly: its shaft candidates (culled
    // from `parent`'s), written to `candidates` (and the shaft that culled
    // them to `hull`), each clipped to the pair's convex hull, written to
    // `blockers` (those of positive area, the first `enough` of them). False
    // when a candidate met before is not a convex polygon (a sphere, a cone,
    // a concave polygon), whose part in the hull is not computed.
    bool hull_blockers(const Poly& r, const Poly& s, const ShaftCandidates* parent,
                       std::size_t enough, ShaftCandidates& candidates, Shaft& hull,
                       std::vector<std::vector<Vec3d>>& blockers, Work& work) const {
        candidates = m_candidates->candidates(
            {r.f, r.prim, r.twin}, {s.f, s.prim, s.twin}, work.counters, parent, &hull);
        // In primitive order, so the shadows sum their blockers in an order that
        // does not depend on how the lists were gathered.
        std::sort(candidates.blockers.begin(), candidates.blockers.end());
        std::size_t count = 0;
        thread_local std::vector<Vec3d> rest;
        thread_local std::vector<const Plane*> crossed;
        for (const std::uint32_t p : candidates.blockers) {  // not the pair's own
            const std::vector<Vec3d>& loop = m_loops[p];
            if (loop.empty()) return false;
            // The hull's planes the loop crosses; none if it lies beyond one
            // (the shaft's planes less its rounding margin: the hull itself).
            crossed.clear();
            bool beyond = false;
            for (const Plane& plane : hull.planes()) {
                bool in = false, out = false;
                for (const Vec3d& v : loop) {
                    const double d = plane.distance(v) + hull.margin();
                    in = in || d < 0.0;
                    out = out || d > 0.0;
                }
                if (!in) {
                    beyond = true;
                    break;
                }
                if (out) crossed.push_back(&plane);
            }
            if (beyond) continue;
            if (blockers.size() <= count) blockers.emplace_back();
            std::vector<Vec3d>& part = blockers[count];
            part = loop;
            for (const Plane* plane : crossed) {
                clip_polygon_front(part, -plane->n, (plane->d - hull.margin()) * plane->n,
                                   rest);
                part.swap(rest);
                if (part.size() < 3) break;
            }
            if (part.size() >= 3 && newell_normal_d(part).squaredNorm() > 0.0 &&
                ++count == enough)
                break;
        }
        blockers.resize(count);
        return true;
    }

    // The leaf estimate from the exact shadows of `blockers` (see refine);
    // false, adding nothing, when one point's shadows take too many pieces.
    bool estimate_from_shadows(const Poly& r, const Poly& s, double g,
                               std::span<const std::vector<Vec3d>> blockers,
                               std::uint64_t seed, PairResult& out, Work& work) const {
        const Poly& a = r.area <= s.area ? r : s;
        const Poly& b = r.area <= s.area ? s : r;
        std::uint64_t st = seed ^ 0x5bd1e995u;
        const std::optional<HiddenExchange> h = hidden_exchange(
            a.d, a.f, b.d, g, blockers, m_params.rays, splitmix64(st), kMaxShadowPieces);
        if (!h) return false;
        out.visible += g - h->hidden;
        out.variance += h->error * h->error;
        ++work.leaves;
        return true;
    }

    const VisibilityOracle& m_oracle;
    const ViewFactorParams& m_params;
    const std::vector<std::vector<Vec3d>>& m_loops;
    const ShaftOracle* m_candidates;
    bool m_oracle_is_candidates;  // queries go to m_candidates's query_with
};

}  // namespace

std::string_view enforcement_name(Enforcement e) {
    return name_in(kEnforcementNames, e);
}

std::optional<Enforcement> parse_enforcement(std::string_view name) {
    return parse_in(kEnforcementNames, name);
}

ViewFactorMatrix compute_view_factors(const SurfaceSet& set, const Geometry& geometry,
                                      const KdTree* tree, const ViewFactorParams& params,
                                      const RowExchange* ranks) {
    const Stopwatch clock;
    const std::size_t n = set.surfaces.size();
    const std::size_t np = set.pieces.size();
    ViewFactorMatrix m;
    for (const Surface& s : set.surfaces) {
        m.names.push_back(s.name);
        m.area.push_back(s.area);
        m.emissivity.push_back(s.emissivity);
    }
    m.F.assign(n * n, 0.0);
    m.bound.assign(n * n, 0.0);

    // The two one-sided faces of a thin panel do not shadow each other.
    const std::vector<std::uint32_t> twins =
        back_to_back_twins(geometry, static_cast<float>(contact_tolerance(geometry)));
    std::vector<Poly> pieces;
    pieces.reserve(np);
    for (const SurfacePiece& p : set.pieces) {
        std::vector<Vec3d> d;
        for (const Vec3& v : p.vertices) d.push_back(v.cast<double>());
        pieces.push_back(make_poly(std::move(d), p.prim, twins[p.prim]));
    }

    // Pass 1: exact unoccluded exchange areas of every piece pair p < q.
    std::vector<std::vector<std::pair<std::uint32_t, double>>> unoccluded(np);
    tbb::parallel_for(std::size_t(0), np, [&](std::size_t p) {
        for (std::size_t q = p + 1; q < np; ++q) {
            const double g = polygon_exchange_area(pieces[p].d, pieces[q].d);
            if (g > 0.0) unoccluded[p].emplace_back(static_cast<std::uint32_t>(q), g);
        }
    });
    std::vector<double> surface_g(n * n, 0.0);
    for (std::size_t p = 0; p < np; ++p) {
        const std::size_t i = set.pieces[p].surface;
        for (const auto& [q, g] : unoccluded[p]) {
            const std::size_t j = set.pieces[q].surface;
            surface_g[i * n + j] += g;
            if (i != j) surface_g[j * n + i] += g;
        }
    }

    // Pass 2: visibility, refined per piece pair within its share of the budget.
    std::vector<std::vector<Vec3d>> loops(geometry.size());
    for (std::uint32_t p = 0; p < geometry.size(); ++p) {
        const PrimType t = geometry.type(p);
        if (t == PrimType::Sphere || t == PrimType::Cone ||
            !is_convex_primitive(geometry, p))
            continue;
        for (const Vec3& v : vertex_loop(geometry, p))
            loops[p].push_back(v.cast<double>());
    }
    // With a tree, the polygon shaft's candidates are the pairs' possible
    // blockers; the shaft oracle (the default) is that same oracle.
    std::unique_ptr<ShaftOracle> candidates;
    if (tree != nullptr)
        candidates = std::make_unique<ShaftOracle>(*tree, ShaftKind::Polygon);
    std::unique_ptr<VisibilityOracle> other;
    if (candidates == nullptr || params.visibility != VisibilityMethod::Shaft)
        other = make_visibility_oracle(params.visibility, geometry, tree);
    const Refiner refiner(other ? *other : *candidates, params, loops, candidates.get());
    std::vector<std::vector<PairResult>> results(np);
    std::vector<Work> work(np);
    // Rows per rank: largest estimated cost first, each to the least loaded.
    const int rank = ranks ? ranks->rank() : 0;
    const int size = ranks ? ranks->size() : 1;
    std::vector<int> owner(np, 0);
    if (size > 1) {
        std::vector<std::size_t> order(np);
        for (std::size_t p = 0; p < np; ++p) order[p] = p;
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            return unoccluded[a].size() > unoccluded[b].size();
        });
        std::vector<std::size_t> load(static_cast<std::size_t>(size), 0);
        for (const std::size_t p : order) {
            const auto least = static_cast<int>(
                std::min_element(load.begin(), load.end()) - load.begin());
            owner[p] = least;
            load[static_cast<std::size_t>(least)] += unoccluded[p].size() + 1;
        }
    }
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, np, 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
            for (std::size_t p = range.begin(); p != range.end(); ++p) {
                if (owner[p] != rank) continue;
                const std::size_t i = set.pieces[p].surface;
                for (const auto& [q, g] : unoccluded[p]) {
                    const std::size_t j = set.pieces[q].surface;
                    const double total = surface_g[i * n + j];
                    // Within one surface a pair counts twice (p→q and q→p).
                    const double budget = params.eps * std::min(m.area[i], m.area[j]) *
                                          std::sqrt(g / total) * (i == j ? 0.5 : 1.0);
                    std::uint64_t seed = (static_cast<std::uint64_t>(p) << 32) ^ q;
                    PairResult r;
                    r.q = q;
                    // Only what lies in front of the other piece exchanges:
                    // the oracle's shaft and samples cover just that.
                    auto [front_p, front_q] = exchanging_parts(pieces[p].d, pieces[q].d);
                    refiner.refine(
                        make_poly(std::move(front_p), pieces[p].prim, pieces[p].twin),
                        make_poly(std::move(front_q), pieces[q].prim, pieces[q].twin), g,
                        budget, 0, nullptr, nullptr, splitmix64(seed), r, work[p]);
                    results[p].push_back(r);
                }
            }
        });

    // Gather the other ranks' rows: per row p, its counters and its pairs.
    if (size > 1) {
        std::vector<double> mine;
        for (std::size_t p = 0; p < np; ++p) {
            if (owner[p] != rank) continue;
            const Work& w = work[p];
            mine.insert(
                mine.end(),
                {static_cast<double>(p), static_cast<double>(results[p].size()),
                 static_cast<double>(w.leaves), static_cast<double>(w.counters.rays),
                 static_cast<double>(w.counters.links),
                 static_cast<double>(w.counters.links_without_rays)});
            for (const PairResult& r : results[p])
                mine.insert(mine.end(),
                            {static_cast<double>(r.q), r.visible, r.variance});
        }
        const std::vector<double> all = ranks->all_gather(mine);
        for (std::size_t k = 0; k + 6 <= all.size();) {
            const auto p = static_cast<std::size_t>(all[k]);
            const auto count = static_cast<std::size_t>(all[k + 1]);
            Work& w = work[p];
            w.leaves = static_cast<std::uint64_t>(all[k + 2]);
            w.counters.rays = static_cast<std::uint64_t>(all[k + 3]);
            w.counters.links = static_cast<std::uint64_t>(all[k + 4]);
            w.counters.links_without_rays = static_cast<std::uint64_t>(all[k + 5]);
            k += 6;
            results[p].clear();
            for (std::size_t c = 0; c < count; ++c, k += 3)
                results[p].push_back(
                    {static_cast<std::uint32_t>(all[k]), all[k + 1], all[k + 2]});
        }
    }

    // Reduce in a fixed order (independent of threads and ranks).
    std::vector<double> exchange(n * n, 0.0), variance(n * n, 0.0);
    for (std::size_t p = 0; p < np; ++p) {
        const std::size_t i = set.pieces[p].surface;
        for (const PairResult& r : results[p]) {
            const std::size_t j = set.pieces[r.q].surface;
            exchange[i * n + j] += r.visible;
            variance[i * n + j] += r.variance;
            if (i != j) {
                exchange[j * n + i] += r.visible;
                variance[j * n + i] += r.variance;
            } else {
                // Both orders of a pair within one surface count.
                exchange[i * n + j] += r.visible;
                variance[i * n + j] += 3.0 * r.variance;
            }
        }
        m.stats.piece_pairs += unoccluded[p].size();
        m.stats.leaf_links += work[p].leaves;
        m.stats.rays += work[p].counters.rays;
        m.stats.queries += work[p].counters.links;
        m.stats.decided_without_rays += work[p].counters.links_without_rays;
    }
    for (const SurfaceContact& c : set.contacts) {
        exchange[c.a * n + c.b] += c.exchange_area;
        exchange[c.b * n + c.a] += c.exchange_area;
    }
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
            m.f(i, j) = exchange[i * n + j] / m.area[i];
            m.bound[i * n + j] = std::sqrt(variance[i * n + j]) / m.area[i];
            if (m.bound[i * n + j] > params.eps * (1.0 + 1e-9)) ++m.stats.pairs_above_eps;
        }
    }
    m.stats.seconds = clock.seconds();
    return m;
}

namespace {

std::vector<double> row_sums(const ViewFactorMatrix& m) {
    const std::size_t n = m.size();
    std::vector<double> s(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) s[i] += m.f(i, j);
    return s;
}

std::vector<double> reciprocity_errors(const ViewFactorMatrix& m) {
    const std::size_t n = m.size();
    std::vector<double> e(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
            const double a = m.area[i] * m.f(i, j), b = m.area[j] * m.f(j, i);
            const double big = std::max(a, b);
            if (big > 0.0) e[i] = std::max(e[i], std::abs(a - b) / big);
        }
    }
    return e;
}

double max_abs_deviation(const std::vector<double>& v, double target) {
    double e = 0.0;
    for (double x : v) e = std::max(e, std::abs(x - target));
    return e;
}

double max_of(const std::vector<double>& v) {
    double e = 0.0;
    for (double x : v) e = std::max(e, x);
    return e;
}

// Least-squares closure of the symmetric exchange areas (see the header).
void close_rows(ViewFactorMatrix& m, std::vector<std::size_t>& unclosable) {
    const std::size_t n = m.size();
    std::vector<double> w(n * n, 0.0);  // E⁰, symmetric
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j)
            w[i * n + j] = 0.5 * (m.area[i] * m.f(i, j) + m.area[j] * m.f(j, i));
    std::vector<double> e = w;
    for (int round = 0; round < 100; ++round) {
        // Free entries are those of w still > 0; rows without any cannot move.
        std::vector<double> diag(n, 0.0), rhs(n, 0.0);
        std::vector<Eigen::Triplet<double>> trip;
        for (std::size_t i = 0; i < n; ++i) {
            rhs[i] = m.area[i];
            for (std::size_t j = 0; j < n; ++j) {
                const double wij = w[i * n + j];
                rhs[i] -= wij;
                if (wij <= 0.0) continue;
                diag[i] += (i == j ? 2.0 : 1.0) * wij;
                if (i != j)
                    trip.emplace_back(static_cast<int>(i), static_cast<int>(j), wij);
            }
        }
        double scale = 0.0;
        for (double d : diag) scale = std::max(scale, d);
        for (std::size_t i = 0; i < n; ++i)
            trip.emplace_back(static_cast<int>(i), static_cast<int>(i),
                              diag[i] > 0.0 ? diag[i] + 1e-13 * scale : 1.0);
        Eigen::SparseMatrix<double> a(static_cast<int>(n), static_cast<int>(n));
        a.setFromTriplets(trip.begin(), trip.end());
        Eigen::VectorXd b(static_cast<int>(n));
        for (std::size_t i = 0; i < n; ++i)
            b[static_cast<int>(i)] = diag[i] > 0.0 ? rhs[i] : 0.0;
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
        Eigen::VectorXd lambda = solver.solve(b);
        if (solver.info() != Eigen::Success) lambda.setZero();
        bool negative = false;
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = 0; j < n; ++j) {
                const double wij = w[i * n + j];
                if (wij <= 0.0) {
                    e[i * n + j] = 0.0;
                    continue;
                }
                const double v = wij * (1.0 + lambda[static_cast<int>(i)] +
                                        lambda[static_cast<int>(j)]);
                e[i * n + j] = v;
                if (v < 0.0) negative = true;
            }
        }
        if (!negative) break;
        // Fix the entries that went negative at 0 and solve again.
        for (std::size_t k = 0; k < n * n; ++k)
            if (e[k] < 0.0) w[k] = e[k] = 0.0;
    }
    unclosable.clear();
    for (std::size_t i = 0; i < n; ++i) {
        bool any = false;
        for (std::size_t j = 0; j < n; ++j) {
            m.f(i, j) = std::max(0.0, e[i * n + j]) / m.area[i];
            any = any || e[i * n + j] > 0.0;
        }
        if (!any) unclosable.push_back(i);
    }
}

}  // namespace

ViewFactorReport enforce_view_factors(ViewFactorMatrix& m, Enforcement e) {
    ViewFactorReport r;
    r.enforce = e;
    const std::size_t n = m.size();
    r.row_sum_before = row_sums(m);
    r.reciprocity_before = reciprocity_errors(m);
    for (std::size_t i = 0; i < n; ++i) {
        double b = 0.0;
        for (std::size_t j = 0; j < n; ++j) b += m.bound[i * n + j];
        r.max_row_sum_bound = std::max(r.max_row_sum_bound, b);
    }
    if (e == Enforcement::Reciprocity) {
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = i + 1; j < n; ++j) {
                const double x = 0.5 * (m.area[i] * m.f(i, j) + m.area[j] * m.f(j, i));
                m.f(i, j) = x / m.area[i];
                m.f(j, i) = x / m.area[j];
            }
        }
    } else if (e == Enforcement::Closure) {
        close_rows(m, r.unclosable);
    }
    r.row_sum_after = row_sums(m);
    r.reciprocity_after = reciprocity_errors(m);
    r.max_row_sum_error_before = max_abs_deviation(r.row_sum_before, 1.0);
    r.max_row_sum_error_after = max_abs_deviation(r.row_sum_after, 1.0);
    r.max_reciprocity_error_before = max_of(r.reciprocity_before);
    r.max_reciprocity_error_after = max_of(r.reciprocity_after);
    return r;
}

}  // namespace lcts

#include "radiosity/solver.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cmath>

#include "lcts/scene/error.h"
#include "lcts/util/progress.h"
#include "lcts/visibility/hlcts_oracle.h"
#include "lcts/visibility/shaft_oracle.h"
#include "radiosity/form_factor.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using lcts::Vec3d;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
    std::uint64_t s = a ^ (b * 0xd6e8feb86659fd93ull + 0x632be59bd9b4e019ull);
    return lcts::splitmix64(s);
}

// The ids behind an oracle state: an HLCTS's cut entries or a shaft's
// candidates; null for states of other oracles (or none).
std::unique_ptr<const LinkDetail> describe(const lcts::OracleState* state) {
    if (const auto* h = dynamic_cast<const lcts::HlctsState*>(state)) {
        auto d = std::make_unique<LinkDetail>();
        for (const lcts::LctsEntry& e : h->cut.entries())
            d->cut.push_back({e.node, e.last});
        return d;
    }
    if (const auto* s = dynamic_cast<const lcts::ShaftCandidates*>(state)) {
        auto d = std::make_unique<LinkDetail>();
        d->candidates = s->blockers;
        d->candidates.insert(d->candidates.end(), s->boundary.begin(), s->boundary.end());
        d->blockers = s->blockers.size();
        return d;
    }
    return nullptr;
}

enum Decision : std::uint8_t { kKeep = 0, kRefineSource = 1, kRefineReceiver = 2 };

// Runs body(i) for i in [0, n) in parallel; body writes only data owned by i.
template <class F>
void parallel_each(std::size_t n, const F& body) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                      });
}

class Solver {
  public:
    Solver(const lcts::Scene& scene, const SolverParams& params, const lcts::KdTree* tree)
        : m_scene(scene), m_params(params), m_tree(tree) {}

    Solution run();

  private:
    Vec3 world(const InputPatch& p, std::uint32_t pu, std::uint32_t pv) const;
    void finish_element(Element& e) const;
    void make_roots();
    void subdivide(std::uint32_t id);
    // Evaluates link r ← s; form_factor 0 when no energy flows.
    Link evaluate(std::uint32_t r, std::uint32_t s, const lcts::OracleState* parent);
    bool faces(const InputPatch& recv, const InputPatch& src) const;
    void initial_links();
    bool refine_round();
    double iterate_once();
    Vec3 push_pull(std::uint32_t id, const Vec3& down, double& change);
    void compute_energy();

    const lcts::Scene& m_scene;
    const SolverParams& m_params;
    const lcts::KdTree* m_tree;
    std::unique_ptr<lcts::VisibilityOracle> m_oracle;
    Solution m_sol;
    double m_power = 0.0;     // Σ max_rgb(E)·A
    double m_min_area = 0.0;  // absolute
    double m_floor = 0.0;     // radiosity floor for relative changes
    double m_plane_tol = 0.0;
    tbb::combinable<lcts::OracleCounters> m_counters;
    tbb::combinable<double> m_vis_seconds;
};

Vec3 Solver::world(const InputPatch& p, std::uint32_t pu, std::uint32_t pv) const {
    const double s = std::ldexp(static_cast<double>(pu), -Element::kParamBits);
    const double t = std::ldexp(static_cast<double>(pv), -Element::kParamBits);
    const Vec3d p0 = p.v[0].cast<double>(), p1 = p.v[1].cast<double>();
    const Vec3d p2 = p.v[2].cast<double>();
    if (p.count == 3) return (p0 + s * (p1 - p0) + t * (p2 - p0)).cast<float>();
    const Vec3d p3 = p.v[3].cast<double>();
    return ((1 - s) * (1 - t) * p0 + s * (1 - t) * p1 + s * t * p2 + (1 - s) * t * p3)
        .cast<float>();
}

void Solver::finish_element(Element& e) const {
    const InputPatch& p = m_sol.patches[e.patch];
    Vec3d c = Vec3d::Zero();
    for (int i = 0; i < e.count; ++i) {
        e.v[i] = world(p, e.pu[i], e.pv[i]);
        c += e.v[i].cast<double>();
    }
    e.centre = (c / e.count).cast<float>();
    const Vec3d v0 = e.v[0].cast<double>(), v1 = e.v[1].cast<double>();
    const Vec3d v2 = e.v[2].cast<double>();
    if (e.count == 3) {
        e.area = static_cast<float>(0.5 * (v1 - v0).cross(v2 - v0).norm());
    } else {
        const Vec3d v3 = e.v[3].cast<double>();
        e.area = static_cast<float>(0.5 * (v2 - v0).cross(v3 - v1).norm());
    }
}

void Solver::make_roots() {
    constexpr std::uint32_t one = 1u << Element::kParamBits;
    m_sol.elements.reserve(m_sol.patches.size() * 8);
    for (std::uint32_t i = 0; i < m_sol.patches.size(); ++i) {
        const InputPatch& p = m_sol.patches[i];
        Element e;
        e.patch = i;
        e.count = static_cast<std::uint8_t>(p.count);
        e.pu = {0, one, one, 0};
        e.pv = {0, 0, one, one};
        if (p.count == 3) {
            e.pu = {0, one, 0, 0};
            e.pv = {0, 0, one, 0};
        }
        e.key = mix(0x243f6a8885a308d3ull, i);
        finish_element(e);
        e.area = static_cast<float>(p.area);
        e.radiosity = p.emission;
        m_sol.elements.push_back(e);
    }
}

void Solver::subdivide(std::uint32_t id) {
    const Element parent = m_sol.elements[id];
    std::array<std::uint32_t, 4> u = parent.pu, v = parent.pv;
    auto mid = [](std::uint32_t a, std::uint32_t b) { return (a + b) / 2; };
    // Corner index lists of the four children in terms of parent corners and
    // edge midpoints: quad → 4 quads, triangle → 4 triangles (the centre one
    // keeps the orientation).
    struct P {
        std::uint32_t u, v;
    };
    std::array<std::array<P, 4>, 4> kids{};
    const P c0{u[0], v[0]}, c1{u[1], v[1]}, c2{u[2], v[2]}, c3{u[3], v[3]};
    const P m01{mid(u[0], u[1]), mid(v[0], v[1])}, m12{mid(u[1], u[2]), mid(v[1], v[2])};
    if (parent.count == 4) {
        const P m23{mid(u[2], u[3]), mid(v[2], v[3])};
        const P m30{mid(u[3], u[0]), mid(v[3], v[0])};
        const P ctr{mid(u[0], u[2]), mid(v[0], v[2])};
        kids = {{{c0, m01, ctr, m30},
                 {m01, c1, m12, ctr},
                 {ctr, m12, c2, m23},
                 {m30, ctr, m23, c3}}};
    } else {
        const P m20{mid(u[2], u[0]), mid(v[2], v[0])};
        kids = {{{c0, m01, m20, c0},
                 {m01, c1, m12, c0},
                 {m20, m12, c2, c0},
                 {m12, m20, m01, c0}}};
    }
    const auto first = static_cast<std::int32_t>(m_sol.elements.size());
    m_sol.elements[id].first_child = first;
    for (int k = 0; k < 4; ++k) {
        Element e;
        e.patch = parent.patch;
        e.parent = static_cast<std::int32_t>(id);
        e.count = parent.count;
        e.level = static_cast<std::uint8_t>(parent.level + 1);
        e.key = mix(parent.key, static_cast<std::uint64_t>(k) + 1);
        for (int i = 0; i < 4; ++i) {
            e.pu[i] = kids[k][i].u;
            e.pv[i] = kids[k][i].v;
        }
        finish_element(e);
        e.radiosity = parent.radiosity;
        e.irradiance = parent.irradiance;
        m_sol.elements.push_back(e);
    }
}

bool Solver::faces(const InputPatch& recv, const InputPatch& src) const {
    // Some source vertex strictly in front of the receiver's plane, and some
    // receiver vertex strictly in front of the source's plane.
    auto any_in_front = [&](const InputPatch& plane, const InputPatch& pts) {
        for (int i = 0; i < pts.count; ++i)
            if (plane.normal.dot(pts.v[i] - plane.v[0]) > m_plane_tol) return true;
        return false;
    };
    return any_in_front(recv, src) && any_in_front(src, recv);
}

Link Solver::evaluate(std::uint32_t r, std::uint32_t s, const lcts::OracleState* parent) {
    const Element& er = m_sol.elements[r];
    const Element& es = m_sol.elements[s];
    const InputPatch& pr = m_sol.patches[er.patch];
    const InputPatch& ps = m_sol.patches[es.patch];
    const std::uint64_t seed = mix(er.key, es.key);
    Link link;
    link.source = s;
    // Near pairs (closer than √2 times the receiver's diameter: twice the side
    // of a square; e.g. elements sharing an edge, or a small receiver beside a
    // large source): the point form factor varies fast over the receiver (it
    // falls to 0 along a shared edge line), so use 16x the receiver points.
    int points = m_params.ff_points;
    double diameter2 = 0.0;
    for (int i = 0; i < er.count; ++i)
        for (int j = i + 1; j < er.count; ++j)
            diameter2 = std::max<double>(diameter2, (er.v[i] - er.v[j]).squaredNorm());
    const double gap = polygon_distance(er.corners(), es.corners());
    if (gap * gap < 2.0 * diameter2) points *= 16;
    const FormFactorEstimate ff =
        element_form_factor(er.corners(), pr.normal, es.corners(), ps.normal, points,
                            seed ^ 0x9b05688c2b3e6c1full);
    link.form_factor = static_cast<float>(ff.mean);
    link.form_factor_min = static_cast<float>(ff.min);
    link.form_factor_max = static_cast<float>(ff.max);
    if (!(link.form_factor > 0.0f)) {
        link.form_factor = 0.0f;
        return link;
    }
    lcts::VisibilityQuery q;
    q.receiver = {er.corners(), pr.prim};
    q.source = {es.corners(), ps.prim};
    q.samples = m_params.rays;
    q.seed = seed;
    q.parent = parent;
    // Only a link that can still be refined needs its oracle state (the BF
    // rule subdivides the larger element, and only above the minimum area).
    const bool refinable = std::max(er.area, es.area) > m_min_area;
    q.want_state = refinable || m_params.keep_link_details;
    const auto t0 = Clock::now();
    lcts::VisibilityAnswer a = m_oracle->query(q, m_counters.local());
    m_vis_seconds.local() += seconds_since(t0);
    link.visibility = a.visibility;
    if (m_params.keep_link_details) link.detail = describe(a.state.get());
    // A link whose samples are all blocked is refined rarely (see
    // refine_round); its children start afresh rather than it holding state.
    if (refinable && link.visibility > 0.0f) link.state = std::move(a.state);
    return link;
}

void Solver::initial_links() {
    const std::size_t n = m_sol.patches.size();
    parallel_each(n, [&](std::size_t r) {
        std::vector<Link>& out = m_sol.links[r];
        for (std::size_t s = 0; s < n; ++s) {
            if (s == r || !faces(m_sol.patches[r], m_sol.patches[s])) continue;
            Link l = evaluate(static_cast<std::uint32_t>(r),
                              static_cast<std::uint32_t>(s), nullptr);
            if (l.form_factor > 0.0f) out.push_back(std::move(l));
        }
    });
}

bool Solver::refine_round() {
    std::vector<Element>& el = m_sol.elements;
    const std::size_t before = el.size();
    std::vector<std::atomic<std::uint8_t>> split(before);
    const double threshold = m_params.eps * m_power;
    const double unseen_bound = std::min(1.0, 3.0 / std::max(1, m_params.rays));
    const double recv_variation = m_params.receiver_variation;
    const double src_variation = m_params.source_variation;
    std::atomic<bool> any{false};
    auto splittable = [&](const Element& e) {
        return e.area > m_min_area && e.level < Element::kParamBits;
    };
    // Per element: the range of its leaves' radiosity, largest over the
    // channels (children come after their parent, so one backward pass).
    std::vector<float> spread(src_variation > 0.0 ? before : 0, 0.0f);
    {
        std::vector<Vec3> lo(spread.size()), hi(spread.size());
        for (std::size_t i = spread.size(); i-- > 0;) {
            const Element& e = el[i];
            lo[i] = hi[i] = e.radiosity;
            if (e.leaf()) continue;
            for (int k = 0; k < 4; ++k) {
                const auto c = static_cast<std::size_t>(e.first_child + k);
                lo[i] = lo[i].cwiseMin(lo[c]);
                hi[i] = hi[i].cwiseMax(hi[c]);
            }
            spread[i] = (hi[i] - lo[i]).maxCoeff();
        }
    }

    // Decide per link (receiver variation, source variation, then BF); mark
    // the elements to subdivide.
    parallel_each(before, [&](std::size_t r) {
        const Element& er = el[r];
        const double rho = m_sol.patches[er.patch].reflectance.maxCoeff();
        const double b_r = std::max<double>(er.radiosity.maxCoeff(), m_floor);
        for (Link& l : m_sol.links[r]) {
            l.decision = kKeep;
            const Element& es = el[l.source];
            // Visibility lowers the estimate only for links whose samples are
            // all blocked, and only to the visible fraction such links may
            // still have: with N blocked samples it is below 3/N at 95%
            // confidence (rule of three).
            const double seen = l.visibility > 0.0f ? 1.0 : unseen_bound;
            const double b_s = es.radiosity.maxCoeff();
            Decision d = kKeep;
            // Over the receiver the transport ranges over the points' form
            // factors, and from 0 when some samples are blocked (a shadow edge
            // may cross it).
            const double ff_range =
                l.form_factor_max - (l.visibility < 1.0f ? 0.0f : l.form_factor_min);
            const bool vary_r = recv_variation > 0.0 &&
                                rho * b_s * ff_range * seen > recv_variation * b_r &&
                                splittable(er);
            const bool vary_s =
                src_variation > 0.0 &&
                rho * l.form_factor * seen * spread[l.source] > src_variation * b_r &&
                splittable(es);
            // The receiver first: refining the source would split the link's
            // form-factor range without narrowing the receiver's.
            if (vary_r)
                d = kRefineReceiver;
            else if (vary_s)
                d = kRefineSource;
            if (d == kKeep) {
                const double err = b_s * l.form_factor_max * seen * er.area;
                if (err <= threshold) continue;
                d = er.area >= es.area ? kRefineReceiver : kRefineSource;
                if (!splittable(d == kRefineReceiver ? er : es)) continue;
            }
            l.decision = d;
            split[d == kRefineReceiver ? r : l.source].store(1,
                                                             std::memory_order_relaxed);
            any.store(true, std::memory_order_relaxed);
        }
    });
    if (!any.load()) return false;

    // Subdivide in index order: element ids do not depend on scheduling.
    for (std::uint32_t i = 0; i < before; ++i)
        if (split[i].load(std::memory_order_relaxed) != 0 && el[i].leaf()) subdivide(i);

    // Replace refined links by links to or from the children.
    const std::size_t after = el.size();
    std::vector<std::vector<Link>> own(before), from_parent(after);
    parallel_each(before, [&](std::size_t r) {
        const auto rid = static_cast<std::uint32_t>(r);
        for (Link& l : m_sol.links[r]) {
            if (l.decision == kKeep) {
                // A link kept through a round releases its oracle state: should
                // it be refined in a later round, its children start afresh.
                // This bounds the states held to the links of one round.
                l.state.reset();
                own[r].push_back(std::move(l));
                continue;
            }
            const lcts::OracleState* parent = l.state.get();
            if (l.decision == kRefineSource) {
                const auto c0 = static_cast<std::uint32_t>(el[l.source].first_child);
                for (std::uint32_t c = c0; c < c0 + 4; ++c) {
                    Link k = evaluate(rid, c, parent);
                    if (k.form_factor > 0.0f) own[r].push_back(std::move(k));
                }
            } else {
                const auto c0 = static_cast<std::uint32_t>(el[r].first_child);
                for (std::uint32_t c = c0; c < c0 + 4; ++c) {
                    Link k = evaluate(c, l.source, parent);
                    if (k.form_factor > 0.0f) from_parent[c].push_back(std::move(k));
                }
            }
        }
    });
    m_sol.links.resize(after);
    parallel_each(after, [&](std::size_t e) {
        std::vector<Link>& dst = m_sol.links[e];
        dst = std::move(from_parent[e]);
        if (e < before)
            for (Link& l : own[e]) dst.push_back(std::move(l));
        dst.shrink_to_fit();
    });
    return true;
}

Vec3 Solver::push_pull(std::uint32_t id, const Vec3& down, double& change) {
    // Hanrahan et al. 1991 §4: push irradiance down, pull area-averaged B up.
    Element& e = m_sol.elements[id];
    const Vec3 h = e.gathered + down;
    if (e.leaf()) {
        const InputPatch& p = m_sol.patches[e.patch];
        const Vec3 b = p.emission + p.reflectance.cwiseProduct(h);
        for (int c = 0; c < 3; ++c) {
            const double denom = std::max<double>(std::abs(b[c]), m_floor);
            change = std::max(change, std::abs(b[c] - e.radiosity[c]) / denom);
        }
        e.irradiance = h;
        e.radiosity = b;
        return b;
    }
    Vec3d sum = Vec3d::Zero();
    double area = 0.0;
    for (int k = 0; k < 4; ++k) {
        const auto c = static_cast<std::uint32_t>(e.first_child + k);
        const Vec3 b = push_pull(c, h, change);
        const double a = m_sol.elements[c].area;
        sum += a * b.cast<double>();
        area += a;
    }
    e.radiosity = (sum / area).cast<float>();
    return e.radiosity;
}

double Solver::iterate_once() {
    std::vector<Element>& el = m_sol.elements;
    // Jacobi gather: every receiver reads the previous iteration's B.
    parallel_each(el.size(), [&](std::size_t r) {
        Vec3d g = Vec3d::Zero();
        for (const Link& l : m_sol.links[r])
            g += static_cast<double>(l.transport()) *
                 el[l.source].radiosity.cast<double>();
        el[r].gathered = g.cast<float>();
    });
    std::vector<double> change(m_sol.patches.size(), 0.0);
    parallel_each(m_sol.patches.size(), [&](std::size_t p) {
        push_pull(static_cast<std::uint32_t>(p), Vec3::Zero(), change[p]);
    });
    double worst = 0.0;
    for (double c : change) worst = std::max(worst, c);
    return worst;
}

void Solver::compute_energy() {
    std::vector<Element>& el = m_sol.elements;
    SolveStats& st = m_sol.stats;
    // Power leaving the leaves with the B the final gather uses.
    Vec3d leaving = Vec3d::Zero(), emitted = Vec3d::Zero();
    for (std::uint32_t id : m_sol.leaves()) {
        leaving += el[id].area * el[id].radiosity.cast<double>();
        emitted += el[id].area * m_sol.patches[el[id].patch].emission.cast<double>();
    }
    iterate_once();
    Vec3d delivered = Vec3d::Zero(), absorbed = Vec3d::Zero();
    for (const Element& e : el) delivered += e.area * e.gathered.cast<double>();
    for (std::uint32_t id : m_sol.leaves()) {
        const Element& e = el[id];
        const Vec3d one_minus_rho =
            (Vec3d::Ones() - m_sol.patches[e.patch].reflectance.cast<double>());
        absorbed += e.area * one_minus_rho.cwiseProduct(e.irradiance.cast<double>());
    }
    st.emitted = emitted.mean();
    st.absorbed = absorbed.mean();
    st.escaped = (leaving - delivered).mean();
}

Solution Solver::run() {
    m_sol.visibility = m_params.visibility;
    m_sol.patches = make_patches(m_scene);
    if (m_sol.patches.empty())
        throw lcts::InputError(m_scene.source, 0,
                               "the scene has no triangles or polygons to solve");
    lcts::Aabb box;
    for (const InputPatch& p : m_sol.patches) {
        m_sol.total_area += p.area;
        m_power += p.area * p.emission.maxCoeff();
        m_floor = std::max<double>(m_floor, p.emission.maxCoeff());
        for (int i = 0; i < p.count; ++i) box.extend(p.v[i]);
    }
    m_floor = std::max(1e-30, 1e-6 * m_floor);
    m_min_area = m_params.min_area * m_sol.total_area;
    m_plane_tol = 1e-6 * static_cast<double>(box.extent().maxCoeff());

    tbb::task_arena arena(m_params.threads > 0 ? m_params.threads
                                               : tbb::task_arena::automatic);
    m_sol.stats.threads = arena.max_concurrency();
    arena.execute([&] {
        SolveStats& st = m_sol.stats;
        auto t0 = Clock::now();
        m_oracle =
            lcts::make_visibility_oracle(m_params.visibility, m_scene.geometry, m_tree);
        st.seconds_setup = seconds_since(t0);

        // Refinement interleaved with iterations (BF refinement, HSA 1991 §5).
        make_roots();
        m_sol.links.resize(m_sol.elements.size());
        t0 = Clock::now();
        initial_links();
        st.seconds_refine += seconds_since(t0);
        double change = 1.0;
        {
            lcts::Progress bar("refine", static_cast<std::uint64_t>(m_params.max_rounds),
                               m_params.progress);
            for (int round = 0; round < m_params.max_rounds; ++round) {
                t0 = Clock::now();
                for (int it = 0; it < 50 && st.iterations < m_params.max_iterations;
                     ++it) {
                    change = iterate_once();
                    ++st.iterations;
                    if (change < 10.0 * m_params.tolerance) break;
                }
                st.seconds_solve += seconds_since(t0);
                t0 = Clock::now();
                const bool refined = refine_round();
                st.seconds_refine += seconds_since(t0);
                bar.advance();
                if (!refined) break;
                ++st.refinement_rounds;
            }
            bar.done();
        }
        // Refinement is over: the oracle states are no longer needed, nor
        // are the links that carry nothing (kept so far to be refined).
        parallel_each(m_sol.links.size(), [&](std::size_t r) {
            std::vector<Link>& list = m_sol.links[r];
            std::erase_if(list, [](const Link& l) { return !(l.transport() > 0.0f); });
            for (Link& l : list) l.state.reset();
        });

        // Iterate to the tolerance.
        t0 = Clock::now();
        {
            lcts::Progress bar("solve",
                               static_cast<std::uint64_t>(
                                   std::max(1, m_params.max_iterations - st.iterations)),
                               m_params.progress);
            change = 1.0;
            while (st.iterations < m_params.max_iterations) {
                change = iterate_once();
                ++st.iterations;
                bar.advance();
                if (change < m_params.tolerance) break;
            }
            bar.done();
        }
        st.final_change = change;
        compute_energy();
        st.seconds_solve += seconds_since(t0);

        m_counters.combine_each(
            [&](const lcts::OracleCounters& c) { st.visibility += c; });
        double vis = 0.0;
        m_vis_seconds.combine_each([&](double s) { vis += s; });
        st.seconds_visibility = vis / std::max(1, st.threads);
    });
    SolveStats& st = m_sol.stats;
    st.elements = m_sol.elements.size();
    st.leaves = m_sol.leaves().size();
    for (const auto& l : m_sol.links) st.links += l.size();
    return std::move(m_sol);
}

}  // namespace

std::vector<std::uint32_t> Solution::leaves() const {
    std::vector<std::uint32_t> out;
    std::vector<std::uint32_t> stack;
    for (std::uint32_t p = 0; p < patches.size(); ++p) {
        stack.push_back(p);
        while (!stack.empty()) {
            const std::uint32_t id = stack.back();
            stack.pop_back();
            const Element& e = elements[id];
            if (e.leaf()) {
                out.push_back(id);
                continue;
            }
            for (int k = 3; k >= 0; --k)
                stack.push_back(static_cast<std::uint32_t>(e.first_child + k));
        }
    }
    return out;
}

Solution solve(const lcts::Scene& scene, const SolverParams& params,
               const lcts::KdTree* tree) {
    Solver solver(scene, params, tree);
    return solver.run();
}

}  // namespace radiosity

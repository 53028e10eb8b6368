#include "radiosity/refinement.h"

#include <algorithm>
#include <atomic>

#include "lcts/util/progress.h"
#include "radiosity/elements.h"
#include "radiosity/parallel_each.h"

namespace radiosity {

using lcts::Vec3;

Refinement::Refinement(Solution& sol, const SolverParams& params,
                       LinkEvaluator& evaluator, double power, double min_area,
                       double floor)
    : m_sol(sol),
      m_params(params),
      m_evaluator(evaluator),
      m_power(power),
      m_min_area(min_area),
      m_floor(floor) {}

double Refinement::estimate_patch_links_bytes() const {
    const std::size_t n = m_sol.patches.size();
    if (n < 2) return 0.0;
    const double pairs = static_cast<double>(n) * static_cast<double>(n - 1);
    constexpr std::uint64_t kSamples = 1u << 16;
    std::uint64_t facing = 0, tried = 0;
    if (pairs <= static_cast<double>(kSamples)) {
        for (std::size_t r = 0; r < n; ++r)
            for (std::size_t s = 0; s < n; ++s) {
                if (s == r) continue;
                ++tried;
                facing += m_evaluator.faces(m_sol.patches[r], m_sol.patches[s]);
            }
    } else {
        std::uint64_t seed = 0x5eed;
        while (tried < kSamples) {
            const std::size_t r = lcts::splitmix64(seed) % n;
            const std::size_t s = lcts::splitmix64(seed) % n;
            if (s == r) continue;
            ++tried;
            facing += m_evaluator.faces(m_sol.patches[r], m_sol.patches[s]);
        }
    }
    return pairs * static_cast<double>(facing) / static_cast<double>(tried) *
           (sizeof(Link) + sizeof(lcts::OracleStatePtr));
}

double Refinement::link_bytes() const {
    const lcts::OracleCounters c = m_evaluator.counters();
    const double state = c.links > 0 ? double(c.state_bytes) / double(c.links) : 0.0;
    return sizeof(Link) + sizeof(lcts::OracleStatePtr) + state;
}

double Refinement::estimated_bytes() const {
    std::size_t links = 0, held = 0;
    for (std::size_t r = 0; r < m_sol.links.size(); ++r) {
        links += m_sol.links[r].size();
        if (r < m_states.size())
            for (const lcts::OracleStatePtr& s : m_states[r]) held += s != nullptr;
    }
    // Cluster links (with clustering) hold no oracle state.
    std::size_t cluster_links = 0;
    for (const auto& l : m_sol.links_to_clusters) cluster_links += l.size();
    for (const auto& l : m_sol.links_from_clusters) cluster_links += l.size();
    const double base = sizeof(Link) + sizeof(lcts::OracleStatePtr);
    return static_cast<double>(m_sol.elements.size()) * sizeof(Element) +
           static_cast<double>(links) * base +
           static_cast<double>(held) * (link_bytes() - base) +
           static_cast<double>(m_sol.clusters.size()) * sizeof(Cluster) +
           static_cast<double>(cluster_links) * sizeof(Link);
}

void Refinement::link_patches() {
    const std::size_t n = m_sol.patches.size();
    m_sol.links.resize(m_sol.elements.size());
    m_states.resize(m_sol.elements.size());
    lcts::Progress bar("link", n, m_params.progress);
    parallel_each(n, [&](std::size_t r) {
        std::vector<Link>& out = m_sol.links[r];
        for (std::size_t s = 0; s < n; ++s) {
            if (s == r || !m_evaluator.faces(m_sol.patches[r], m_sol.patches[s]))
                continue;
            EvaluatedLink l = m_evaluator.evaluate(
                static_cast<std::uint32_t>(r), static_cast<std::uint32_t>(s), nullptr);
            if (!(l.link.form_factor > 0.0f)) continue;
            out.push_back(std::move(l.link));
            m_states[r].push_back(std::move(l.state));
        }
        bar.advance();
    });
}

void Refinement::add_link_lists() {
    m_sol.links.resize(m_sol.elements.size());
    m_states.resize(m_sol.elements.size());
}

void Refinement::add_link(std::uint32_t receiver, EvaluatedLink&& l) {
    m_sol.links[receiver].push_back(std::move(l.link));
    m_states[receiver].push_back(std::move(l.state));
}

std::vector<std::vector<std::uint8_t>> Refinement::decide(
    bool& any, std::vector<std::uint8_t>& split) const {
    const std::vector<Element>& el = m_sol.elements;
    const std::size_t before = el.size();
    std::vector<std::vector<std::uint8_t>> decisions(before);
    std::vector<std::atomic<std::uint8_t>> marks(before);
    const double threshold = m_params.eps * m_power;
    const double recv_variation = m_params.receiver_variation;
    const double src_variation = m_params.source_variation;
    std::atomic<bool> found{false};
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
        const std::vector<Link>& links = m_sol.links[r];
        decisions[r].assign(links.size(), kKeep);
        for (std::size_t i = 0; i < links.size(); ++i) {
            const Link& l = links[i];
            const Element& es = el[l.source];
            const double b_s = es.radiosity.maxCoeff();
            Decision d = kKeep;
            // Over the receiver the transport ranges over the points' form
            // factors, and from 0 when some samples are blocked (a shadow edge
            // may cross it).
            const double ff_range =
                l.form_factor_max - (l.visibility < 1.0f ? 0.0f : l.form_factor_min);
            const bool vary_r = recv_variation > 0.0 &&
                                rho * b_s * ff_range > recv_variation * b_r &&
                                splittable(er);
            const bool vary_s =
                src_variation > 0.0 &&
                rho * l.form_factor * spread[l.source] > src_variation * b_r &&
                splittable(es);
            // The receiver first: refining the source would split the link's
            // form-factor range without narrowing the receiver's.
            if (vary_r)
                d = kRefineReceiver;
            else if (vary_s)
                d = kRefineSource;
            // Visibility does not lower the estimate: links whose samples are
            // all blocked would be kept for it, and those are the links whose
            // blocked share came out high, so what they keep would be lost
            // (measured in docs/design-notes.md, "Energy").
            if (d == kKeep) {
                const double err = b_s * l.form_factor_max * er.area;
                if (err <= threshold) continue;
                d = er.area >= es.area ? kRefineReceiver : kRefineSource;
                if (!splittable(d == kRefineReceiver ? er : es)) continue;
            }
            decisions[r][i] = d;
            marks[d == kRefineReceiver ? r : l.source].store(1,
                                                             std::memory_order_relaxed);
            found.store(true, std::memory_order_relaxed);
        }
    });
    any = found.load();
    split.resize(before);
    for (std::size_t i = 0; i < before; ++i)
        split[i] = marks[i].load(std::memory_order_relaxed);
    return decisions;
}

bool Refinement::round() {
    bool any = false;
    std::vector<std::uint8_t> split;
    const std::vector<std::vector<std::uint8_t>> decisions = decide(any, split);
    if (!any) return false;
    std::vector<Element>& el = m_sol.elements;
    const std::size_t before = el.size();

    // The round's growth at most: four links per refined link, four elements
    // per split leaf. Stop refining rather than exceed the budget.
    if (m_params.max_memory > 0) {
        std::size_t refined = 0, splits = 0;
        for (const auto& d : decisions)
            for (std::uint8_t x : d) refined += x != kKeep;
        for (std::size_t i = 0; i < before; ++i) splits += split[i] != 0 && el[i].leaf();
        const double growth = 4.0 * static_cast<double>(refined) * link_bytes() +
                              4.0 * static_cast<double>(splits) * sizeof(Element);
        if (estimated_bytes() + growth > static_cast<double>(m_params.max_memory)) {
            m_budget_reached = true;
            return false;
        }
    }

    // Subdivide in index order: element ids do not depend on scheduling.
    for (std::uint32_t i = 0; i < before; ++i)
        if (split[i] != 0 && el[i].leaf()) subdivide_element(m_sol, i);

    // Replace refined links by links to or from the children.
    const std::size_t after = el.size();
    std::vector<std::vector<EvaluatedLink>> own(before), from_parent(after);
    parallel_each(before, [&](std::size_t r) {
        const auto rid = static_cast<std::uint32_t>(r);
        std::vector<Link>& links = m_sol.links[r];
        // Room for every link the decisions can make, so that no list grows
        // past its size: four per refined link, on r or on its children.
        std::size_t on_r = 0, on_children = 0;
        for (const std::uint8_t d : decisions[r]) {
            on_r += d == kKeep ? 1 : d == kRefineSource ? 4 : 0;
            on_children += d == kRefineReceiver ? 1 : 0;
        }
        own[r].reserve(on_r);
        if (on_children > 0)
            for (int k = 0; k < 4; ++k)
                from_parent[static_cast<std::size_t>(el[r].first_child + k)].reserve(
                    on_children);
        for (std::size_t i = 0; i < links.size(); ++i) {
            Link& l = links[i];
            const auto d = static_cast<Decision>(decisions[r][i]);
            if (d == kKeep) {
                // A link kept through a round releases its oracle state: should
                // it be refined in a later round, its children start afresh.
                own[r].push_back({std::move(l), nullptr});
                continue;
            }
            const lcts::OracleState* parent = m_states[r][i].get();
            if (d == kRefineSource) {
                const auto c0 = static_cast<std::uint32_t>(el[l.source].first_child);
                for (std::uint32_t c = c0; c < c0 + 4; ++c) {
                    EvaluatedLink k = m_evaluator.evaluate(rid, c, parent);
                    if (k.link.form_factor > 0.0f) own[r].push_back(std::move(k));
                }
            } else {
                const auto c0 = static_cast<std::uint32_t>(el[r].first_child);
                for (std::uint32_t c = c0; c < c0 + 4; ++c) {
                    EvaluatedLink k = m_evaluator.evaluate(c, l.source, parent);
                    if (k.link.form_factor > 0.0f) from_parent[c].push_back(std::move(k));
                }
            }
        }
        // The old links and their states are spent.
        std::vector<Link>().swap(links);
        std::vector<lcts::OracleStatePtr>().swap(m_states[r]);
    });
    m_sol.links.resize(after);
    m_states.resize(after);
    parallel_each(after, [&](std::size_t e) {
        std::vector<Link>& links = m_sol.links[e];
        std::vector<lcts::OracleStatePtr>& states = m_states[e];
        const std::size_t count =
            from_parent[e].size() + (e < before ? own[e].size() : 0);
        links.reserve(count);
        states.reserve(count);
        auto append = [&](std::vector<EvaluatedLink>& list) {
            for (EvaluatedLink& l : list) {
                links.push_back(std::move(l.link));
                states.push_back(std::move(l.state));
            }
            std::vector<EvaluatedLink>().swap(list);
        };
        append(from_parent[e]);
        if (e < before) append(own[e]);
    });
    weigh_sources();
    return true;
}

void Refinement::weigh_sources() {
    // Links with blocked samples got theirs from their segments when they
    // were evaluated; unoccluded weights would count a shadow on part of the
    // source as lit (a lamp hanging below a ceiling hides the bright ceiling
    // above it from the floor).
    parallel_each(m_sol.links.size(), [&](std::size_t r) {
        for (Link& l : m_sol.links[r]) {
            const std::array<std::uint8_t, 4>& w = l.source_weights;
            if (l.visibility != 1.0f || m_sol.elements[l.source].leaf() ||
                (w[0] | w[1] | w[2] | w[3]) != 0)
                continue;
            l.source_weights =
                m_evaluator.source_weights(static_cast<std::uint32_t>(r), l.source);
        }
    });
}

void Refinement::finish() {
    parallel_each(m_sol.links.size(), [&](std::size_t r) {
        std::erase_if(m_sol.links[r],
                      [](const Link& l) { return !(l.transport() > 0.0f); });
    });
    m_states.clear();
}

}  // namespace radiosity

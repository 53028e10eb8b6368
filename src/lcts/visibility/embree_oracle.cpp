#include "lcts/visibility/embree_oracle.h"

namespace lcts {

EmbreeOracle::EmbreeOracle(const Geometry& geometry)
    : m_scene(std::make_unique<EmbreeScene>(geometry)) {}

VisibilityAnswer EmbreeOracle::query(const VisibilityQuery& q,
                                     OracleCounters& counters) const {
    ++counters.links;
    if (q.samples <= 0) {
        ++counters.links_without_rays;
        return {};
    }
    const LinkSamples s = link_samples(q);
    const IgnorePrims ignore = ignored_primitives(q);
    m_scene->occluded(s.segments, s.blocked, EmbreePath::Packet16, /*coherent=*/true,
                      std::span<const IgnorePrims>(&ignore, 1));
    counters.rays += s.segments.size();
    return visibility_from_samples(q, s.weight, s.blocked);
}

void EmbreeOracle::query_volumes(const VolumeQuery& q, std::span<std::uint8_t> blocked,
                                 OracleCounters& counters) const {
    ++counters.links;
    m_scene->occluded(q.segments, blocked.first(q.segments.size()), EmbreePath::Packet16,
                      /*coherent=*/false, q.ignore);
    counters.rays += q.segments.size();
}

}  // namespace lcts

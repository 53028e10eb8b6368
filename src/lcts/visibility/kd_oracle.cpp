#include "lcts/visibility/kd_oracle.h"

#include <vector>

#include "lcts/traverse/traverse.h"

namespace lcts {

KdOracle::KdOracle(const KdTree& tree, KdTraversal traversal)
    : m_tree(&tree), m_traversal(traversal) {}

bool KdOracle::occluded(const Ray& ray, const IgnorePrims& ignore,
                        TraversalCounters& tc) const {
    return m_traversal == KdTraversal::Ropes ? any_hit_rope(*m_tree, ray, tc, ignore)
                                             : any_hit(*m_tree, ray, tc, ignore);
}

VisibilityAnswer KdOracle::query(const VisibilityQuery& q,
                                 OracleCounters& counters) const {
    ++counters.links;
    if (q.samples <= 0) {
        ++counters.links_without_rays;
        return {};
    }
    return cast_link_segments(
        q, counters,
        [&](const Ray& ray, const IgnorePrims& ignore, TraversalCounters& tc) {
            return occluded(ray, ignore, tc);
        });
}

void KdOracle::query_volumes(const VolumeQuery& q, std::span<std::uint8_t> blocked,
                             OracleCounters& counters) const {
    cast_volume_segments(
        q, blocked, counters,
        [&](const Ray& ray, const IgnorePrims& ignore, TraversalCounters& tc) {
            return occluded(ray, ignore, tc);
        });
}

}  // namespace lcts

#pragma once
// Visibility by Embree 3 occlusion queries: a link's segments go to Embree in
// packets of 16 (rtcOccluded16, coherent flag), the link's two patches
// rejected by the scene's ignore filter.

#include <memory>

#include "lcts/visibility/embree_scene.h"
#include "lcts/visibility/oracle.h"

namespace lcts {

class EmbreeOracle final : public VisibilityOracle {
  public:
    /// Builds an Embree scene over `geometry` (which must outlive the oracle).
    explicit EmbreeOracle(const Geometry& geometry);

    VisibilityMethod method() const override { return VisibilityMethod::Embree; }
    /// Casts query.samples segments in packets of 16; keeps no per-link state.
    /// Embree reports no traversal steps or intersection counts (left 0).
    VisibilityAnswer query(const VisibilityQuery& query,
                           OracleCounters& counters) const override;
    /// The segments in packets of 16, each with its own ignore list.
    void query_volumes(const VolumeQuery& query, std::span<std::uint8_t> blocked,
                       OracleCounters& counters) const override;

  private:
    std::unique_ptr<EmbreeScene> m_scene;
};

}  // namespace lcts

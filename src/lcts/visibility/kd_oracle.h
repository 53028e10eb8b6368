#pragma once
// Visibility by one any-hit traversal of the kd-tree per sample segment:
// Havran's recursive TA_B^rec (the reference the LCTS oracles must reproduce
// exactly) or rope traversal (Havran–Bittner–Žára), with the same answers.

#include "lcts/kdtree/kdtree.h"
#include "lcts/visibility/oracle.h"

namespace lcts {

/// How a kd oracle traverses the tree.
enum class KdTraversal : std::uint8_t { Hierarchical, Ropes };

class KdOracle final : public VisibilityOracle {
  public:
    /// Uses `tree` (not owned; must outlive the oracle).
    explicit KdOracle(const KdTree& tree,
                      KdTraversal traversal = KdTraversal::Hierarchical);

    VisibilityMethod method() const override {
        return m_traversal == KdTraversal::Ropes ? VisibilityMethod::Rope
                                                 : VisibilityMethod::Kd;
    }
    /// Casts query.samples segments; keeps no per-link state.
    VisibilityAnswer query(const VisibilityQuery& query,
                           OracleCounters& counters) const override;
    /// One any-hit traversal per segment.
    void query_volumes(const VolumeQuery& query, std::span<std::uint8_t> blocked,
                       OracleCounters& counters) const override;

  private:
    // One segment's any-hit by this oracle's traversal.
    bool occluded(const Ray& ray, const IgnorePrims& ignore, TraversalCounters& tc) const;

    const KdTree* m_tree;
    KdTraversal m_traversal = KdTraversal::Hierarchical;
};

}  // namespace lcts

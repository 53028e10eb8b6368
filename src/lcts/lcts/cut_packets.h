#pragma once
// Any-hit of many segments from one HLCTS at once: the segments of a link (or
// of a volume query) walk the cut together, in the lanes of SegmentPacket,
// and each primitive they meet is tested by the exact packet kernel.

#include <cstdint>
#include <span>

#include "lcts/geometry/primitives.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/lcts/lcts.h"
#include "lcts/traverse/counters.h"
#include "lcts/traverse/traverse.h"

namespace lcts {

/// Sets blocked[i] (blocked.size() >= segments.size()) to 1 when a primitive
/// that segment i does not ignore meets it, else to 0: any_hit's answer, for
/// segments inside the cut's shaft. `ignore` holds one IgnorePrims for every
/// segment, one per segment, or none.
///
/// From each entry of the cut all segments descend the kd-tree together: a
/// segment goes on into a child while it meets the child's cell grown by four
/// times the traversal tolerance, so it reaches every leaf TA_B^rec reaches
/// from that entry. A leaf's primitives are tested by packet_hits, each once
/// per packet of segments, against every segment of the packet not yet
/// blocked; a segment stops once blocked. Adds, per segment, its node visits
/// as steps and its primitive tests as intersections to `counters`. The lanes'
/// intervals are computed in AVX2 where the CPU has it and `simd` is set,
/// otherwise one lane after the other (same answers).
void any_hit_packets_from_cut(const KdTree& tree, const Lcts& cut,
                              std::span<const Ray> segments,
                              std::span<const IgnorePrims> ignore,
                              std::span<std::uint8_t> blocked,
                              TraversalCounters& counters, bool simd = true);

}  // namespace lcts

#pragma once
// The exact packet kernel: one primitive against up to eight segments at once.
// With AVX2 (checked at run time) triangles and polygons are tested in eight
// SIMD lanes that repeat the scalar tests of primitives.cpp operation by
// operation, so every lane gives bit for bit Geometry::intersect's answer;
// other primitives, and CPUs without AVX2, take the scalar test per lane.

#include <cstdint>
#include <span>

#include "lcts/geometry/primitives.h"

namespace lcts {

/// Up to kWidth segments in structure-of-arrays form; lanes at or beyond
/// `count` hold no segment and must not be asked for.
struct SegmentPacket {
    static constexpr int kWidth = 8;
    alignas(32) float ox[kWidth], oy[kWidth], oz[kWidth];
    alignas(32) float dx[kWidth], dy[kWidth], dz[kWidth];
    alignas(32) float tmin[kWidth], tmax[kWidth];
    int count = 0;

    /// Lane mask of the `count` filled lanes.
    std::uint32_t lanes() const { return (1u << count) - 1u; }
    /// Fills the packet from the first kWidth of `segments` (at least one;
    /// unused lanes hold a copy of the first segment).
    void load(std::span<const Ray> segments);
};

/// The lanes among `active` (bit i = lane i) whose segment meets primitive
/// `prim` of `geometry` with t in [tmin, tmax]: exactly the lanes for which
/// geometry.intersect(prim, segment, t) is true.
std::uint32_t packet_hits(const Geometry& geometry, std::uint32_t prim,
                          const SegmentPacket& packet, std::uint32_t active);

/// The same answer from the scalar test, one lane after the other: the
/// fallback packet_hits takes without AVX2, exposed so it can be tested.
std::uint32_t packet_hits_scalar(const Geometry& geometry, std::uint32_t prim,
                                 const SegmentPacket& packet, std::uint32_t active);

/// True when packet_hits runs triangles and polygons in AVX2 lanes here.
bool packet_kernel_uses_simd();

}  // namespace lcts

#include "lcts/lcts/cut_packets.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

#include "lcts/geometry/segment_packet.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace lcts {
namespace {

constexpr int kWidth = SegmentPacket::kWidth;

// A packet's segments per axis, for the slab tests. Segments parallel to an
// axis (an inverse direction that is not finite) take part by the range
// [lo, hi] their coordinate spans; the others have lo = −∞, hi = +∞.
struct PacketAxes {
    alignas(32) float org[3][kWidth];
    alignas(32) float inv[3][kWidth];  // 0 for parallel lanes
    alignas(32) float lo[3][kWidth], hi[3][kWidth];
    // All bits set where the lane's segment is parallel to the axis, or its
    // direction is positive (a blend mask for the SIMD path).
    alignas(32) std::int32_t parallel[3][kWidth];
    alignas(32) std::int32_t positive[3][kWidth];

    explicit PacketAxes(const SegmentPacket& p) {
        const float* o[3] = {p.ox, p.oy, p.oz};
        const float* d[3] = {p.dx, p.dy, p.dz};
        for (int k = 0; k < 3; ++k)
            for (int i = 0; i < kWidth; ++i) {
                const float iv = 1.0f / d[k][i];
                const bool par = !std::isfinite(iv);
                org[k][i] = o[k][i];
                inv[k][i] = par ? 0.0f : iv;
                parallel[k][i] = par ? -1 : 0;
                positive[k][i] = d[k][i] > 0.0f ? -1 : 0;
                lo[k][i] = par ? std::min(o[k][i], o[k][i] + d[k][i]) : -kInfinity;
                hi[k][i] = par ? std::max(o[k][i], o[k][i] + d[k][i]) : kInfinity;
            }
    }
};

// The lanes' parameter intervals inside one node's grown cell (t0 > t1: the
// lane's segment does not meet the cell).
struct Intervals {
    alignas(32) float t0[kWidth], t1[kWidth];

    std::uint32_t lanes_scalar() const {
        std::uint32_t m = 0;
        for (int i = 0; i < kWidth; ++i) m |= (t0[i] <= t1[i] ? 1u : 0u) << i;
        return m;
    }
};

// A node to visit with the packet's intervals in its cell; left uninitialised
// when made (the walk writes both at once).
struct StackEntry {
    StackEntry() {}
    StackEntry(std::uint32_t n, const Intervals& i) : node(n), in(i) {}
    std::uint32_t node;
    Intervals in;
};

// The packet's intervals [tmin, tmax] clipped to `box` grown by delta.
Intervals clip_to_box_scalar(const SegmentPacket& p, const PacketAxes& a, const Aabb& box,
                             float delta) {
    Intervals r;
    for (int i = 0; i < kWidth; ++i) {
        r.t0[i] = p.tmin[i];
        r.t1[i] = p.tmax[i];
    }
    for (int k = 0; k < 3; ++k) {
        const float lo = box.lo[k] - delta, hi = box.hi[k] + delta;
        for (int i = 0; i < kWidth; ++i) {
            const float ta = (lo - a.org[k][i]) * a.inv[k][i];
            const float tb = (hi - a.org[k][i]) * a.inv[k][i];
            const bool par = a.parallel[k][i] != 0;
            const float near = par ? -kInfinity : std::min(ta, tb);
            const float far = par ? kInfinity : std::max(ta, tb);
            const bool inside = a.lo[k][i] <= hi && a.hi[k][i] >= lo;
            r.t0[i] = inside ? std::max(r.t0[i], near) : kInfinity;
            r.t1[i] = std::min(r.t1[i], far);
        }
    }
    return r;
}

// The children's intervals of a node split at s on axis k: the parts of `in`
// inside the children's cells grown by delta. `in` may be `right`.
void split_scalar(const PacketAxes& a, int k, float s, float delta, const Intervals& in,
                  Intervals& left, Intervals& right) {
    for (int i = 0; i < kWidth; ++i) {
        // Where the segment crosses the right cell's low plane (s − delta) and
        // the left cell's high plane (s + delta); the near child (the side the
        // segment comes from) ends at the later crossing, the far one starts at
        // the earlier.
        const float t_lo = (s - delta - a.org[k][i]) * a.inv[k][i];
        const float t_hi = (s + delta - a.org[k][i]) * a.inv[k][i];
        const bool par = a.parallel[k][i] != 0, pos = a.positive[k][i] != 0;
        const float first = par ? -kInfinity : std::min(t_lo, t_hi);
        const float last = par ? kInfinity : std::max(t_lo, t_hi);
        const float near0 = in.t0[i], near1 = std::min(in.t1[i], last);
        const float far0 = std::max(in.t0[i], first), far1 = in.t1[i];
        const bool left_ok = a.lo[k][i] <= s + delta, right_ok = a.hi[k][i] >= s - delta;
        left.t0[i] = left_ok ? (pos ? near0 : far0) : kInfinity;
        left.t1[i] = pos ? near1 : far1;
        right.t0[i] = right_ok ? (pos ? far0 : near0) : kInfinity;
        right.t1[i] = pos ? far1 : near1;
    }
}

#if defined(__x86_64__) || defined(__i386__)
#define LCTS_CUT_PACKETS_AVX2 1
#define LCTS_AVX2 __attribute__((target("avx2")))

// Intervals::lanes_scalar, clip_to_box_scalar and split_scalar in eight AVX
// lanes: the same operations, each ternary a blend.
LCTS_AVX2 Intervals clip_to_box_avx2(const SegmentPacket& p, const PacketAxes& a,
                                     const Aabb& box, float delta) {
    const __m256 inf = _mm256_set1_ps(kInfinity), minus_inf = _mm256_set1_ps(-kInfinity);
    __m256 t0 = _mm256_load_ps(p.tmin), t1 = _mm256_load_ps(p.tmax);
    for (int k = 0; k < 3; ++k) {
        const __m256 lo = _mm256_set1_ps(box.lo[k] - delta);
        const __m256 hi = _mm256_set1_ps(box.hi[k] + delta);
        const __m256 o = _mm256_load_ps(a.org[k]), iv = _mm256_load_ps(a.inv[k]);
        const __m256 par = _mm256_castsi256_ps(
            _mm256_load_si256(reinterpret_cast<const __m256i*>(a.parallel[k])));
        const __m256 ta = _mm256_mul_ps(_mm256_sub_ps(lo, o), iv);
        const __m256 tb = _mm256_mul_ps(_mm256_sub_ps(hi, o), iv);
        const __m256 near = _mm256_blendv_ps(_mm256_min_ps(ta, tb), minus_inf, par);
        const __m256 far = _mm256_blendv_ps(_mm256_max_ps(ta, tb), inf, par);
        const __m256 inside =
            _mm256_and_ps(_mm256_cmp_ps(_mm256_load_ps(a.lo[k]), hi, _CMP_LE_OQ),
                          _mm256_cmp_ps(_mm256_load_ps(a.hi[k]), lo, _CMP_GE_OQ));
        t0 = _mm256_blendv_ps(inf, _mm256_max_ps(t0, near), inside);
        t1 = _mm256_min_ps(t1, far);
    }
    Intervals r;
    _mm256_store_ps(r.t0, t0);
    _mm256_store_ps(r.t1, t1);
    return r;
}

LCTS_AVX2 std::uint32_t lanes_avx2(const Intervals& in) {
    return static_cast<std::uint32_t>(_mm256_movemask_ps(
        _mm256_cmp_ps(_mm256_load_ps(in.t0), _mm256_load_ps(in.t1), _CMP_LE_OQ)));
}

LCTS_AVX2 void split_avx2(const PacketAxes& a, int k, float s, float delta,
                          const Intervals& in, Intervals& left, Intervals& right) {
    const __m256 inf = _mm256_set1_ps(kInfinity), minus_inf = _mm256_set1_ps(-kInfinity);
    const __m256 o = _mm256_load_ps(a.org[k]), iv = _mm256_load_ps(a.inv[k]);
    const __m256 par = _mm256_castsi256_ps(
        _mm256_load_si256(reinterpret_cast<const __m256i*>(a.parallel[k])));
    const __m256 pos = _mm256_castsi256_ps(
        _mm256_load_si256(reinterpret_cast<const __m256i*>(a.positive[k])));
    const __m256 s_lo = _mm256_set1_ps(s - delta), s_hi = _mm256_set1_ps(s + delta);
    const __m256 t_lo = _mm256_mul_ps(_mm256_sub_ps(s_lo, o), iv);
    const __m256 t_hi = _mm256_mul_ps(_mm256_sub_ps(s_hi, o), iv);
    const __m256 first = _mm256_blendv_ps(_mm256_min_ps(t_lo, t_hi), minus_inf, par);
    const __m256 last = _mm256_blendv_ps(_mm256_max_ps(t_lo, t_hi), inf, par);
    const __m256 t0 = _mm256_load_ps(in.t0), t1 = _mm256_load_ps(in.t1);
    const __m256 near1 = _mm256_min_ps(t1, last), far0 = _mm256_max_ps(t0, first);
    const __m256 left_ok = _mm256_cmp_ps(_mm256_load_ps(a.lo[k]), s_hi, _CMP_LE_OQ);
    const __m256 right_ok = _mm256_cmp_ps(_mm256_load_ps(a.hi[k]), s_lo, _CMP_GE_OQ);
    _mm256_store_ps(left.t0,
                    _mm256_blendv_ps(inf, _mm256_blendv_ps(far0, t0, pos), left_ok));
    _mm256_store_ps(left.t1, _mm256_blendv_ps(t1, near1, pos));
    _mm256_store_ps(right.t0,
                    _mm256_blendv_ps(inf, _mm256_blendv_ps(t0, far0, pos), right_ok));
    _mm256_store_ps(right.t1, _mm256_blendv_ps(near1, t1, pos));
}
#endif

// The lanes whose segment meets the cell.
std::uint32_t lanes(const Intervals& in, bool simd) {
#ifdef LCTS_CUT_PACKETS_AVX2
    if (simd) return lanes_avx2(in);
#endif
    return in.lanes_scalar();
}

Intervals clip_to_box(const SegmentPacket& p, const PacketAxes& a, const Aabb& box,
                      float delta, bool simd) {
#ifdef LCTS_CUT_PACKETS_AVX2
    if (simd) return clip_to_box_avx2(p, a, box, delta);
#endif
    return clip_to_box_scalar(p, a, box, delta);
}

void split(const PacketAxes& a, int k, float s, float delta, const Intervals& in,
           Intervals& left, Intervals& right, bool simd) {
#ifdef LCTS_CUT_PACKETS_AVX2
    if (simd) return split_avx2(a, k, s, delta, in, left, right);
#endif
    split_scalar(a, k, s, delta, in, left, right);
}

// One thread's buffers: the walk's stack, the entries' cells, and a stamp
// per primitive (stamp[p] == serial: p was tested for the current packet).
struct Walk {
    std::vector<StackEntry> stack;
    std::vector<Aabb> cells;
    std::vector<std::uint32_t> stamp;
    std::uint32_t serial = 0;
};

Walk& scratch() {
    thread_local Walk w;
    return w;
}

}  // namespace

void any_hit_packets_from_cut(const KdTree& tree, const Lcts& cut,
                              std::span<const Ray> segments,
                              std::span<const IgnorePrims> ignore,
                              std::span<std::uint8_t> blocked,
                              TraversalCounters& counters, bool simd) {
    const Geometry& g = tree.geometry();
    Walk& w = scratch();
    static const bool cpu_simd = packet_kernel_uses_simd();
    simd = simd && cpu_simd;
    float scale = std::max(tree.bounds().lo.cwiseAbs().maxCoeff(),
                           tree.bounds().hi.cwiseAbs().maxCoeff());
    for (const Ray& r : segments) scale = std::max(scale, r.org.cwiseAbs().maxCoeff());
    // Four times TA_B^rec's tolerance (make_tolerance) for any of the segments.
    const float delta = 4.0f * scale * 0x1p-18f;
    w.cells.clear();
    for (const LctsEntry& e : cut.entries())
        w.cells.push_back(e.leaf && e.empty ? Aabb{} : tree.cell(e.node));
    if (w.stamp.size() < g.size()) w.stamp.resize(g.size(), 0);
    for (std::size_t first = 0; first < segments.size(); first += kWidth) {
        SegmentPacket packet;
        packet.load(segments.subspan(first));
        const PacketAxes axes(packet);
        if (++w.serial == 0) {
            std::fill(w.stamp.begin(), w.stamp.end(), 0u);
            w.serial = 1;
        }
        // Lanes of the packet that ignore `prim`.
        auto ignoring = [&](std::uint32_t prim) {
            if (ignore.empty()) return 0u;
            if (ignore.size() == 1) return ignore[0].contains(prim) ? ~0u : 0u;
            std::uint32_t lanes = 0;
            for (int i = 0; i < packet.count; ++i)
                if (ignore[first + static_cast<std::size_t>(i)].contains(prim))
                    lanes |= 1u << i;
            return lanes;
        };
        std::uint32_t open = packet.lanes();
        const auto entries = cut.entries();
        for (std::size_t e = 0; e < entries.size() && open != 0; ++e) {
            if (entries[e].leaf && entries[e].empty) continue;
            w.stack.clear();
            w.stack.push_back(
                {entries[e].node, clip_to_box(packet, axes, w.cells[e], delta, simd)});
            while (!w.stack.empty() && open != 0) {
                const std::size_t top = w.stack.size() - 1;
                const std::uint32_t node = w.stack[top].node;
                const std::uint32_t active = lanes(w.stack[top].in, simd) & open;
                if (active == 0) {
                    w.stack.pop_back();
                    continue;
                }
                counters.steps += static_cast<std::uint64_t>(std::popcount(active));
                const KdNode& nd = tree.node(node);
                if (!nd.is_leaf()) {
                    // The right child takes this node's place, the left goes on
                    // top (visited first); the intervals are split in place.
                    w.stack.emplace_back();
                    StackEntry& right = w.stack[top];
                    StackEntry& left = w.stack[top + 1];
                    left.node = node + 1;
                    right.node = nd.right_child();
                    split(axes, nd.axis(), nd.split(), delta, right.in, left.in, right.in,
                          simd);
                    continue;
                }
                w.stack.pop_back();
                for (std::uint32_t prim : tree.leaf_prims(node)) {
                    if (w.stamp[prim] == w.serial) continue;
                    w.stamp[prim] = w.serial;
                    const std::uint32_t test = open & ~ignoring(prim);
                    if (test == 0) continue;
                    counters.intersections +=
                        static_cast<std::uint64_t>(std::popcount(test));
                    open &= ~packet_hits(g, prim, packet, test);
                    if (open == 0) break;
                }
            }
        }
        for (int i = 0; i < packet.count; ++i)
            blocked[first + static_cast<std::size_t>(i)] = (open >> i & 1u) ? 0 : 1;
    }
    counters.rays += segments.size();
}

}  // namespace lcts

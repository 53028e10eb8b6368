#pragma once
// The one Embree 3 wrapper of the project: a BVH over a Geometry, with
// closest-hit and occlusion queries through Embree's single-ray, 16-wide packet
// and stream entry points. Used by the `embree` visibility oracle, by
// `radiosity render --method embree` and by the ray-casting benchmark.
//
// How each primitive type reaches Embree:
// - Triangle → one Embree triangle (same three corners).
// - Polygon and Patch → Embree triangles by ear clipping in the polygon's
//   projection plane (correct for concave polygons such as gears' 144-gons;
//   never a fan). Zero-area ears are dropped.
// - Sphere and Cone → one user geometry whose intersect/occluded callbacks call
//   Geometry::intersect, the project's one routine per type, so for those
//   primitives Embree answers bit for bit what the kd-tree traversals answer.
// The scene is built with RTC_SCENE_FLAG_ROBUST: without it Embree misses rays
// running exactly along a diagonal shared by two ears of one polygon (seen on
// the SPD rings floor). Triangles still use Embree's own test, so t and the
// hit/miss decision can differ from ours for rays grazing an edge or a glancing
// plane; tests/embree_test.cpp states and checks that criterion.
//
// Ignore filter (the two patches of a visibility link): the scene is built with
// RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION, and a query that ignores primitives
// installs a context filter function that rejects hits whose primitive is in
// the ray's IgnorePrims (found through RTCRay::id). The user-geometry callbacks
// check the same IgnorePrims directly. Queries without an ignore list install no
// filter and pay nothing for it.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "lcts/geometry/primitives.h"
#include "lcts/traverse/traverse.h"  // IgnorePrims

namespace lcts {

/// Which Embree entry point a batch query uses.
enum class EmbreePath {
    Single,    ///< rtcIntersect1 / rtcOccluded1, one call per ray
    Packet16,  ///< rtcIntersect16 / rtcOccluded16 on consecutive groups of 16 rays
    Stream,    ///< rtcIntersect1M / rtcOccluded1M on the whole batch
};

/// An Embree scene (device, geometries, BVH) built from a Geometry.
/// Thread-safe for concurrent queries once constructed. Not copyable or movable.
class EmbreeScene {
  public:
    /// Builds and commits the Embree scene (RTC_BUILD_QUALITY_MEDIUM) over every
    /// primitive of `geometry`, which must outlive this object and must not
    /// change. An empty geometry gives a scene every ray misses. Throws
    /// std::runtime_error when Embree reports an error (e.g. out of memory).
    explicit EmbreeScene(const Geometry& geometry);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    const Geometry& geometry() const { return *m_geometry; }
    /// Wall-clock seconds of rtcCommitScene (the BVH build), measured once.
    double commit_seconds() const { return m_commit_seconds; }
    /// Wall-clock seconds spent triangulating and filling Embree's buffers.
    double setup_seconds() const { return m_setup_seconds; }
    /// Number of Embree triangles (input triangles plus polygon ears).
    std::uint32_t triangle_count() const {
        return static_cast<std::uint32_t>(m_tri_prim.size());
    }

    /// Closest hit of the segment [ray.tmin, ray.tmax] (rtcIntersect1), skipping
    /// the primitives in `ignore`. `ray.dir` need not be unit; t is in units of
    /// |dir|. A miss returns Hit{} (prim == kNoPrimitive). Rays with
    /// tmin > tmax miss.
    Hit closest_hit(const Ray& ray, const IgnorePrims& ignore = {}) const;
    /// True when some primitive not in `ignore` meets the segment (rtcOccluded1).
    bool occluded(const Ray& ray, const IgnorePrims& ignore = {}) const;

    /// Closest hits of a batch: `hits.size()` must equal `rays.size()` (any size,
    /// including 0). `path` picks the entry point; `coherent` sets
    /// RTC_INTERSECT_CONTEXT_FLAG_COHERENT (for rays from a common origin or
    /// tile). `ignore` is empty (ignore nothing), one entry (for every ray) or
    /// one entry per ray. Answers are the same for every path up to Embree's
    /// choice between primitives hit at exactly the same t.
    void closest_hits(std::span<const Ray> rays, std::span<Hit> hits, EmbreePath path,
                      bool coherent = false,
                      std::span<const IgnorePrims> ignore = {}) const;
    /// Occlusion of a batch: `occluded[i]` becomes 1 when ray i is blocked, else 0.
    /// Sizes and `ignore` as for closest_hits.
    void occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                  EmbreePath path, bool coherent = false,
                  std::span<const IgnorePrims> ignore = {}) const;

    /// Our primitive id of Embree's (geomID, primID), or kNoPrimitive when the
    /// pair is unknown. Exposed for tests and diagnostics.
    std::uint32_t primitive_of(unsigned geom_id, unsigned prim_id) const;

    struct Impl;  ///< Embree handles and callback data (defined in the .cpp)

  private:
    const Geometry* m_geometry;
    std::vector<std::uint32_t> m_tri_prim;   // Embree triangle primID → our id
    std::vector<std::uint32_t> m_user_prim;  // user-geometry primID → our id
    std::unique_ptr<Impl> m_impl;
    double m_commit_seconds = 0.0;
    double m_setup_seconds = 0.0;
};

}  // namespace lcts

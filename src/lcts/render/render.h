#pragma once
// Ray casting for hidden-surface removal: primary rays of a pinhole camera,
// one closest-hit query per pixel by a chosen method, flat |cos| shading.
//
// The image is cut into square pixel blocks; a BlockTracer answers all primary
// rays of one block at a time, so methods that exploit coherence inside a block
// (Embree streams; LCTS methods building a shaft from the block's corner rays)
// fit the same loop as the per-ray kd traversals. Blocks are traced in parallel
// (TBB); every pixel's answer depends only on its own ray, so the image and the
// summed counters are identical for any thread count.

#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/render/image.h"
#include "lcts/scene/scene.h"
#include "lcts/traverse/counters.h"
#include "lcts/util/enum_names.h"
#include "lcts/util/progress.h"
#include "lcts/visibility/embree_scene.h"

namespace lcts {

/// Closest-hit method used for the primary rays.
enum class RenderMethod {
    Hierarchical,  ///< TA_B^rec over the kd-tree (closest_hit)
    Rope,          ///< rope traversal over the kd-tree (closest_hit_rope)
    Brute,         ///< every primitive per ray (closest_hit_brute)
    Embree,        ///< Embree BVH, coherent rtcIntersect1M per block
    // LCTS sampling schemes (§5.2); their tracer is lcts::LctsTracer
    // (lcts/render/lcts_render.h), which make_tracer does not build.
    Slcts1D,  ///< "slcts-1d"
    Slcts2D,  ///< "slcts-2d"
    Hlcts1D,  ///< "hlcts-1d"
    Hlcts2D,  ///< "hlcts-2d"
};

/// The names of the methods on the command line and in stats.
inline constexpr NameTable<RenderMethod, 8> kRenderMethodNames{{
    {RenderMethod::Hierarchical, "hierarchical"},
    {RenderMethod::Rope, "rope"},
    {RenderMethod::Brute, "brute"},
    {RenderMethod::Embree, "embree"},
    {RenderMethod::Slcts1D, "slcts-1d"},
    {RenderMethod::Slcts2D, "slcts-2d"},
    {RenderMethod::Hlcts1D, "hlcts-1d"},
    {RenderMethod::Hlcts2D, "hlcts-2d"},
}};

/// Lower-case name of a method as used on the command line and in stats
/// ("hierarchical", "rope", "brute", "embree", "slcts-1d", ...).
std::string_view method_name(RenderMethod method);
/// The method named `name` (as method_name), or nullopt.
std::optional<RenderMethod> parse_render_method(std::string_view name);
/// True when the method traverses the kd-tree (needs RenderAccel::kd).
bool uses_kdtree(RenderMethod method);

/// Pixels [x0, x1) × [y0, y1) of the image; row y0 is the top row of the block.
struct PixelBlock {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    std::size_t size() const { return static_cast<std::size_t>(width()) * height(); }
};

/// Answers the primary rays of one pixel block. Implementations must be
/// thread-safe for concurrent trace() calls on different blocks.
class BlockTracer {
  public:
    virtual ~BlockTracer() = default;
    /// Closest hits of `rays` (the block's primary rays in row-major order
    /// within `block`, rays.size() == block.size()) into `hits` (same size).
    /// Adds traversal work to `counters` (left untouched by methods without
    /// counters).
    virtual void trace(const PixelBlock& block, std::span<const Ray> rays,
                       std::span<Hit> hits, TraversalCounters& counters) const = 0;
    /// False when the method has no traversal counters (Embree).
    virtual bool has_counters() const { return true; }
};

/// Acceleration structures a method may need; both are borrowed and must
/// outlive the tracer.
struct RenderAccel {
    const KdTree* kd = nullptr;           ///< for Hierarchical and Rope
    const EmbreeScene* embree = nullptr;  ///< for Embree
};

/// The tracer of `method` over `geometry`. Throws std::invalid_argument when
/// `accel` lacks the structure the method needs.
std::unique_ptr<BlockTracer> make_tracer(RenderMethod method, const Geometry& geometry,
                                         const RenderAccel& accel);

/// An Embree tracer through entry point `path` (RenderMethod::Embree is
/// EmbreePath::Stream: the block as one coherent stream). `scene` is borrowed.
std::unique_ptr<BlockTracer> make_embree_tracer(const EmbreeScene& scene,
                                                EmbreePath path);

/// Figures of one rendering.
struct RenderStats {
    std::uint64_t rays = 0;             ///< primary rays cast (resolution²)
    std::uint64_t rays_hit = 0;         ///< rays that hit a primitive
    bool has_counters = true;           ///< false: `counters` is not measured (Embree)
    TraversalCounters counters;         ///< summed over all rays
    double seconds_ray_shooting = 0.0;  ///< wall time of ray generation + tracing
    double seconds_shading = 0.0;       ///< wall time of shading
};

struct RenderResult {
    Image image;
    std::vector<Hit> hits;  ///< per pixel, row-major, row 0 at the top
    RenderStats stats;
};

/// Rendering parameters.
struct RenderSettings {
    int resolution = 512;  ///< image is resolution × resolution, >= 1
    int block_size = 16;   ///< pixel block edge, >= 1
};

/// Renders `scene` seen by `camera`: one primary ray per pixel centre
/// (Camera::primary_ray), closest hit by `tracer`, colour = material colour ×
/// |cos| between ray and Geometry::normal at the hit, scene.background on a
/// miss. `progress`, when not null, advances by one unit per pixel.
/// Throws std::invalid_argument for resolution or block_size < 1.
RenderResult render(const Scene& scene, const Camera& camera,
                    const RenderSettings& settings, const BlockTracer& tracer,
                    Progress* progress = nullptr);

/// The shade of one hit: material colour × |cos(ray, normal)|, or `background`.
Vec3 shade(const Scene& scene, const Ray& ray, const Hit& hit, const Vec3& background);

}  // namespace lcts

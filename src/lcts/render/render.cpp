#include "lcts/render/render.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "lcts/traverse/traverse.h"
#include "lcts/util/timer.h"
#include "lcts/visibility/embree_scene.h"

namespace lcts {
namespace {

// Per-ray kd-tree methods: one query per pixel.
class HierarchicalTracer final : public BlockTracer {
  public:
    explicit HierarchicalTracer(const KdTree& tree) : m_tree(tree) {}
    void trace(const PixelBlock&, std::span<const Ray> rays, std::span<Hit> hits,
               TraversalCounters& counters) const override {
        for (std::size_t i = 0; i < rays.size(); ++i)
            hits[i] = closest_hit(m_tree, rays[i], counters);
    }

  private:
    const KdTree& m_tree;
};

class RopeTracer final : public BlockTracer {
  public:
    explicit RopeTracer(const KdTree& tree) : m_tree(tree) {}
    void trace(const PixelBlock&, std::span<const Ray> rays, std::span<Hit> hits,
               TraversalCounters& counters) const override {
        for (std::size_t i = 0; i < rays.size(); ++i)
            hits[i] = closest_hit_rope(m_tree, rays[i], counters);
    }

  private:
    const KdTree& m_tree;
};

class BruteTracer final : public BlockTracer {
  public:
    explicit BruteTracer(const Geometry& geometry) : m_geometry(geometry) {}
    void trace(const PixelBlock&, std::span<const Ray> rays, std::span<Hit> hits,
               TraversalCounters& counters) const override {
        for (std::size_t i = 0; i < rays.size(); ++i)
            hits[i] = closest_hit_brute(m_geometry, rays[i], counters);
    }

  private:
    const Geometry& m_geometry;
};

// Embree through one entry point; a block's primary rays are coherent.
class EmbreeTracer final : public BlockTracer {
  public:
    EmbreeTracer(const EmbreeScene& scene, EmbreePath path)
        : m_scene(scene), m_path(path) {}
    void trace(const PixelBlock&, std::span<const Ray> rays, std::span<Hit> hits,
               TraversalCounters&) const override {
        m_scene.closest_hits(rays, hits, m_path, /*coherent=*/true);
    }
    bool has_counters() const override { return false; }

  private:
    const EmbreeScene& m_scene;
    EmbreePath m_path;
};

}  // namespace

std::string_view method_name(RenderMethod method) {
    return name_in(kRenderMethodNames, method);
}

std::optional<RenderMethod> parse_render_method(std::string_view name) {
    return parse_in(kRenderMethodNames, name);
}

bool uses_kdtree(RenderMethod method) {
    return method != RenderMethod::Brute && method != RenderMethod::Embree;
}

std::unique_ptr<BlockTracer> make_tracer(RenderMethod method, const Geometry& geometry,
                                         const RenderAccel& accel) {
    switch (method) {
        case RenderMethod::Hierarchical:
            if (!accel.kd) break;
            return std::make_unique<HierarchicalTracer>(*accel.kd);
        case RenderMethod::Rope:
            if (!accel.kd) break;
            return std::make_unique<RopeTracer>(*accel.kd);
        case RenderMethod::Brute:
            return std::make_unique<BruteTracer>(geometry);
        case RenderMethod::Embree:
            if (!accel.embree) break;
            return make_embree_tracer(*accel.embree, EmbreePath::Stream);
        case RenderMethod::Slcts1D:
        case RenderMethod::Slcts2D:
        case RenderMethod::Hlcts1D:
        case RenderMethod::Hlcts2D:
            throw std::invalid_argument(
                "make_tracer: LCTS methods are built by LctsTracer");
    }
    throw std::invalid_argument("make_tracer: method '" +
                                std::string(method_name(method)) +
                                "' needs an acceleration structure that was not given");
}

std::unique_ptr<BlockTracer> make_embree_tracer(const EmbreeScene& scene,
                                                EmbreePath path) {
    return std::make_unique<EmbreeTracer>(scene, path);
}

Vec3 shade(const Scene& scene, const Ray& ray, const Hit& hit, const Vec3& background) {
    if (!hit.valid()) return background;
    const Vec3 p = ray.at(hit.t);
    const Vec3 n = scene.geometry.normal(hit.prim, p);
    const float len = ray.dir.norm();
    float cos = len > 0.0f ? std::abs(n.dot(ray.dir)) / len : 0.0f;
    if (!std::isfinite(cos)) cos = 0.0f;
    return scene.material_of(hit.prim).color * std::min(cos, 1.0f);
}

RenderResult render(const Scene& scene, const Camera& camera,
                    const RenderSettings& settings, const BlockTracer& tracer,
                    Progress* progress) {
    const int res = settings.resolution;
    const int bs = settings.block_size;
    if (res < 1) throw std::invalid_argument("render: resolution must be >= 1");
    if (bs < 1) throw std::invalid_argument("render: block size must be >= 1");

    RenderResult result;
    result.image = Image(res, res, scene.background);
    result.hits.assign(static_cast<std::size_t>(res) * res, Hit{});
    const int blocks_x = (res + bs - 1) / bs;
    const int blocks = blocks_x * blocks_x;

    // Trace every block: generate its rays, ask the tracer, scatter the hits.
    tbb::enumerable_thread_specific<TraversalCounters> counters;
    const Stopwatch trace_clock;
    tbb::parallel_for(tbb::blocked_range<int>(0, blocks, 1), [&](const auto& range) {
        std::vector<Ray> rays;
        std::vector<Hit> hits;
        TraversalCounters& local = counters.local();
        for (int b = range.begin(); b != range.end(); ++b) {
            PixelBlock block;
            block.x0 = (b % blocks_x) * bs;
            block.y0 = (b / blocks_x) * bs;
            block.x1 = std::min(block.x0 + bs, res);
            block.y1 = std::min(block.y0 + bs, res);
            rays.clear();
            for (int y = block.y0; y < block.y1; ++y)
                for (int x = block.x0; x < block.x1; ++x)
                    rays.push_back(camera.primary_ray(x, y, res));
            hits.assign(rays.size(), Hit{});
            tracer.trace(block, rays, hits, local);
            std::size_t i = 0;
            for (int y = block.y0; y < block.y1; ++y)
                for (int x = block.x0; x < block.x1; ++x)
                    result.hits[static_cast<std::size_t>(y) * res + x] = hits[i++];
            if (progress) progress->advance(block.size());
        }
    });
    result.stats.seconds_ray_shooting = trace_clock.seconds();

    // Shade (cheap, separate so the ray-shooting time is the tracer's).
    const Stopwatch shade_clock;
    tbb::enumerable_thread_specific<std::uint64_t> hit_counts(0);
    tbb::parallel_for(tbb::blocked_range<int>(0, res), [&](const auto& rows) {
        std::uint64_t& n_hit = hit_counts.local();
        for (int y = rows.begin(); y != rows.end(); ++y) {
            for (int x = 0; x < res; ++x) {
                const Hit& hit = result.hits[static_cast<std::size_t>(y) * res + x];
                if (!hit.valid()) continue;
                ++n_hit;
                result.image.at(x, y) =
                    shade(scene, camera.primary_ray(x, y, res), hit, scene.background);
            }
        }
    });
    result.stats.seconds_shading = shade_clock.seconds();

    result.stats.rays = static_cast<std::uint64_t>(res) * res;
    result.stats.rays_hit = hit_counts.combine(std::plus<>());
    result.stats.has_counters = tracer.has_counters();
    result.stats.counters = counters.combine(
        [](TraversalCounters a, const TraversalCounters& b) { return a += b; });
    result.stats.counters.rays = result.stats.rays;
    return result;
}

}  // namespace lcts

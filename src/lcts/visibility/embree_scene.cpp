#include "lcts/visibility/embree_scene.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include "lcts/geometry/polygon.h"
#include "lcts/util/timer.h"

namespace lcts {
namespace {

constexpr unsigned kTriangleGeomId = 0;
constexpr unsigned kUserGeomId = 1;
constexpr float kNegInfinity = -std::numeric_limits<float>::infinity();

// One device for the process; Embree devices are thread-safe and expensive.
RTCDevice shared_device() {
    static RTCDevice device = [] {
        RTCDevice d = rtcNewDevice(nullptr);
        if (!d) throw std::runtime_error("Embree: cannot create a device");
        return d;
    }();
    return device;
}

void check_device(RTCDevice device, const char* what) {
    const RTCError err = rtcGetDeviceError(device);
    if (err != RTC_ERROR_NONE)
        throw std::runtime_error(std::string("Embree error ") +
                                 std::to_string(static_cast<int>(err)) + " in " + what);
}

// Query context: Embree's context first (so the callbacks can cast back), then
// the ignore lists of the rays, indexed by RTCRay::id.
struct QueryContext {
    RTCIntersectContext rtc;
    const EmbreeScene* scene = nullptr;
    std::span<const IgnorePrims> ignore;  // size 0, 1 (all rays) or one per ray

    const IgnorePrims* ignore_for(unsigned ray_id) const {
        if (ignore.empty()) return nullptr;
        return ignore.size() == 1 ? &ignore[0] : &ignore[ray_id];
    }
};

bool ignores_anything(std::span<const IgnorePrims> ignore) {
    for (const IgnorePrims& ig : ignore)
        if (!ig.empty()) return true;
    return false;
}

void fill_ray(const Ray& r, unsigned id, RTCRay& out) {
    out.org_x = r.org.x();
    out.org_y = r.org.y();
    out.org_z = r.org.z();
    out.dir_x = r.dir.x();
    out.dir_y = r.dir.y();
    out.dir_z = r.dir.z();
    out.time = 0.0f;
    out.mask = 0xffffffffu;
    out.id = id;
    out.flags = 0;
    if (r.tmin <= r.tmax) {
        out.tnear = r.tmin;
        out.tfar = r.tmax;
    } else {  // empty segment: an inactive ray
        out.tnear = 0.0f;
        out.tfar = kNegInfinity;
    }
}

void clear_hit(RTCHit& hit) {
    hit.geomID = RTC_INVALID_GEOMETRY_ID;
    hit.primID = RTC_INVALID_GEOMETRY_ID;
    hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// Lanes 0..15 of `packet` from rays[first ...] (lanes past the end inactive);
// valid[j] is -1 for an active lane with a non-empty segment, else 0.
void fill_packet(std::span<const Ray> rays, std::size_t first, RTCRay16& packet,
                 int valid[16]) {
    const std::size_t count = std::min<std::size_t>(16, rays.size() - first);
    for (std::size_t j = 0; j < 16; ++j) {
        RTCRay r;
        const bool active = j < count;
        fill_ray(active ? rays[first + j] : Ray{}, static_cast<unsigned>(first + j), r);
        valid[j] = active && r.tnear <= r.tfar ? -1 : 0;
        packet.org_x[j] = r.org_x;
        packet.org_y[j] = r.org_y;
        packet.org_z[j] = r.org_z;
        packet.tnear[j] = r.tnear;
        packet.dir_x[j] = r.dir_x;
        packet.dir_y[j] = r.dir_y;
        packet.dir_z[j] = r.dir_z;
        packet.time[j] = 0.0f;
        packet.tfar[j] = r.tfar;
        packet.mask[j] = r.mask;
        packet.id[j] = r.id;
        packet.flags[j] = 0;
    }
}

}  // namespace

struct EmbreeScene::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;

    QueryContext make_context(const EmbreeScene* owner, bool coherent,
                              std::span<const IgnorePrims> ignore) const {
        QueryContext ctx;
        rtcInitIntersectContext(&ctx.rtc);
        ctx.rtc.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT
                                 : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
        ctx.scene = owner;
        if (ignores_anything(ignore)) {
            ctx.ignore = ignore;
            ctx.rtc.filter = &Impl::ignore_filter;
        }
        return ctx;
    }

    // Context filter for Embree's own triangles: reject ignored primitives.
    static void ignore_filter(const RTCFilterFunctionNArguments* args) {
        const auto* ctx = reinterpret_cast<const QueryContext*>(args->context);
        for (unsigned i = 0; i < args->N; ++i) {
            if (args->valid[i] != -1) continue;
            const IgnorePrims* ig = ctx->ignore_for(RTCRayN_id(args->ray, args->N, i));
            if (!ig) continue;
            const std::uint32_t prim =
                ctx->scene->primitive_of(RTCHitN_geomID(args->hit, args->N, i),
                                         RTCHitN_primID(args->hit, args->N, i));
            if (ig->contains(prim)) args->valid[i] = 0;
        }
    }

    static void user_bounds(const RTCBoundsFunctionArguments* args) {
        const auto* self = static_cast<const EmbreeScene*>(args->geometryUserPtr);
        const Aabb box = self->m_geometry->bounds(self->m_user_prim[args->primID]);
        RTCBounds* b = args->bounds_o;
        b->lower_x = box.lo.x();
        b->lower_y = box.lo.y();
        b->lower_z = box.lo.z();
        b->upper_x = box.hi.x();
        b->upper_y = box.hi.y();
        b->upper_z = box.hi.z();
    }

    static Ray ray_of(RTCRayN* rays, unsigned n, unsigned i) {
        Ray r;
        r.org = Vec3(RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i),
                     RTCRayN_org_z(rays, n, i));
        r.dir = Vec3(RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i),
                     RTCRayN_dir_z(rays, n, i));
        r.tmin = RTCRayN_tnear(rays, n, i);
        r.tmax = RTCRayN_tfar(rays, n, i);
        return r;
    }

    // Spheres and cones: Geometry::intersect, with the closest-hit tie rule of
    // the kd traversals (equal t: the smaller primitive id wins).
    static void user_intersect(const RTCIntersectFunctionNArguments* args) {
        const auto* self = static_cast<const EmbreeScene*>(args->geometryUserPtr);
        const auto* ctx = reinterpret_cast<const QueryContext*>(args->context);
        const std::uint32_t prim = self->m_user_prim[args->primID];
        RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
        RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
        for (unsigned i = 0; i < args->N; ++i) {
            if (args->valid[i] != -1) continue;
            const IgnorePrims* ig = ctx->ignore_for(RTCRayN_id(rays, args->N, i));
            if (ig && ig->contains(prim)) continue;
            const Ray r = ray_of(rays, args->N, i);
            float t = 0.0f;
            if (!self->m_geometry->intersect(prim, r, t)) continue;
            const unsigned old_geom = RTCHitN_geomID(hits, args->N, i);
            if (t == r.tmax && old_geom != RTC_INVALID_GEOMETRY_ID &&
                self->primitive_of(old_geom, RTCHitN_primID(hits, args->N, i)) < prim)
                continue;
            const Vec3 n = self->m_geometry->normal(prim, r.at(t));
            RTCRayN_tfar(rays, args->N, i) = t;
            RTCHitN_Ng_x(hits, args->N, i) = n.x();
            RTCHitN_Ng_y(hits, args->N, i) = n.y();
            RTCHitN_Ng_z(hits, args->N, i) = n.z();
            RTCHitN_u(hits, args->N, i) = 0.0f;
            RTCHitN_v(hits, args->N, i) = 0.0f;
            RTCHitN_primID(hits, args->N, i) = args->primID;
            RTCHitN_geomID(hits, args->N, i) = args->geomID;
            RTCHitN_instID(hits, args->N, i, 0) = args->context->instID[0];
        }
    }

    static void user_occluded(const RTCOccludedFunctionNArguments* args) {
        const auto* self = static_cast<const EmbreeScene*>(args->geometryUserPtr);
        const auto* ctx = reinterpret_cast<const QueryContext*>(args->context);
        const std::uint32_t prim = self->m_user_prim[args->primID];
        for (unsigned i = 0; i < args->N; ++i) {
            if (args->valid[i] != -1) continue;
            const IgnorePrims* ig = ctx->ignore_for(RTCRayN_id(args->ray, args->N, i));
            if (ig && ig->contains(prim)) continue;
            float t = 0.0f;
            if (self->m_geometry->intersect(prim, ray_of(args->ray, args->N, i), t))
                RTCRayN_tfar(args->ray, args->N, i) = kNegInfinity;
        }
    }
};

EmbreeScene::EmbreeScene(const Geometry& geometry)
    : m_geometry(&geometry), m_impl(std::make_unique<Impl>()) {
    const Stopwatch setup;
    RTCDevice device = shared_device();
    m_impl->device = device;
    RTCScene scene = rtcNewScene(device);
    m_impl->scene = scene;
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
    rtcSetSceneFlags(scene,
                     RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION | RTC_SCENE_FLAG_ROBUST);

    // Gather triangles (input triangles and polygon ears) and user primitives.
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> indices;
    for (std::uint32_t prim = 0; prim < geometry.size(); ++prim) {
        switch (geometry.type(prim)) {
            case PrimType::Triangle: {
                const Triangle& t = geometry.triangle(prim);
                const auto base = static_cast<std::uint32_t>(vertices.size());
                vertices.push_back(t.v0);
                vertices.push_back(t.v0 + t.e1);
                vertices.push_back(t.v0 + t.e2);
                indices.push_back({base, base + 1, base + 2});
                m_tri_prim.push_back(prim);
                break;
            }
            case PrimType::Polygon:
            case PrimType::Patch: {
                const Polygon& poly = geometry.polygon(prim);
                const std::span<const Vec3> v = geometry.polygon_vertices(prim);
                const auto base = static_cast<std::uint32_t>(vertices.size());
                vertices.insert(vertices.end(), v.begin(), v.end());
                for (const auto& tri : triangulate_polygon(v, poly.axis_u, poly.axis_v)) {
                    indices.push_back({base + tri[0], base + tri[1], base + tri[2]});
                    m_tri_prim.push_back(prim);
                }
                break;
            }
            case PrimType::Sphere:
            case PrimType::Cone:
                m_user_prim.push_back(prim);
                break;
        }
    }

    if (!indices.empty()) {
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                    3 * sizeof(float), vertices.size()));
        auto* ib = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), indices.size()));
        if (!vb || !ib) {
            rtcReleaseGeometry(geom);
            check_device(device, "rtcSetNewGeometryBuffer");
            throw std::runtime_error("Embree: cannot allocate triangle buffers");
        }
        for (std::size_t i = 0; i < vertices.size(); ++i)
            for (int k = 0; k < 3; ++k) vb[3 * i + k] = vertices[i][k];
        for (std::size_t i = 0; i < indices.size(); ++i)
            for (int k = 0; k < 3; ++k) ib[3 * i + k] = indices[i][k];
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(scene, geom, kTriangleGeomId);
        rtcReleaseGeometry(geom);
    }
    if (!m_user_prim.empty()) {
        RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(m_user_prim.size()));
        rtcSetGeometryUserData(geom, this);
        rtcSetGeometryBoundsFunction(geom, &Impl::user_bounds, this);
        rtcSetGeometryIntersectFunction(geom, &Impl::user_intersect);
        rtcSetGeometryOccludedFunction(geom, &Impl::user_occluded);
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(scene, geom, kUserGeomId);
        rtcReleaseGeometry(geom);
    }
    check_device(device, "scene setup");
    m_setup_seconds = setup.seconds();

    // Build the BVH.
    const Stopwatch commit;
    rtcCommitScene(scene);
    m_commit_seconds = commit.seconds();
    check_device(device, "rtcCommitScene");
}

EmbreeScene::~EmbreeScene() {
    if (m_impl && m_impl->scene) rtcReleaseScene(m_impl->scene);
}

std::uint32_t EmbreeScene::primitive_of(unsigned geom_id, unsigned prim_id) const {
    if (geom_id == kTriangleGeomId && prim_id < m_tri_prim.size())
        return m_tri_prim[prim_id];
    if (geom_id == kUserGeomId && prim_id < m_user_prim.size())
        return m_user_prim[prim_id];
    return kNoPrimitive;
}

Hit EmbreeScene::closest_hit(const Ray& ray, const IgnorePrims& ignore) const {
    QueryContext ctx = m_impl->make_context(this, false, {&ignore, 1});
    RTCRayHit rh;
    fill_ray(ray, 0, rh.ray);
    clear_hit(rh.hit);
    rtcIntersect1(m_impl->scene, &ctx.rtc, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};
    return {rh.ray.tfar, primitive_of(rh.hit.geomID, rh.hit.primID)};
}

bool EmbreeScene::occluded(const Ray& ray, const IgnorePrims& ignore) const {
    QueryContext ctx = m_impl->make_context(this, false, {&ignore, 1});
    RTCRay r;
    fill_ray(ray, 0, r);
    const bool active = r.tnear <= r.tfar;
    rtcOccluded1(m_impl->scene, &ctx.rtc, &r);
    return active && r.tfar == kNegInfinity;
}

void EmbreeScene::closest_hits(std::span<const Ray> rays, std::span<Hit> hits,
                               EmbreePath path, bool coherent,
                               std::span<const IgnorePrims> ignore) const {
    if (hits.size() != rays.size())
        throw std::invalid_argument("EmbreeScene::closest_hits: size mismatch");
    QueryContext ctx = m_impl->make_context(this, coherent, ignore);
    const std::size_t n = rays.size();
    auto to_hit = [&](unsigned geom, unsigned prim, float t) -> Hit {
        if (geom == RTC_INVALID_GEOMETRY_ID) return {};
        return {t, primitive_of(geom, prim)};
    };
    switch (path) {
        case EmbreePath::Single:
            for (std::size_t i = 0; i < n; ++i) {
                RTCRayHit rh;
                fill_ray(rays[i], static_cast<unsigned>(i), rh.ray);
                clear_hit(rh.hit);
                rtcIntersect1(m_impl->scene, &ctx.rtc, &rh);
                hits[i] = to_hit(rh.hit.geomID, rh.hit.primID, rh.ray.tfar);
            }
            break;
        case EmbreePath::Packet16:
            for (std::size_t first = 0; first < n; first += 16) {
                alignas(64) RTCRayHit16 rh;
                alignas(64) int valid[16];
                const std::size_t count = std::min<std::size_t>(16, n - first);
                fill_packet(rays, first, rh.ray, valid);
                for (std::size_t j = 0; j < 16; ++j) {
                    rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
                    rh.hit.primID[j] = RTC_INVALID_GEOMETRY_ID;
                    rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
                }
                rtcIntersect16(valid, m_impl->scene, &ctx.rtc, &rh);
                for (std::size_t j = 0; j < count; ++j)
                    hits[first + j] =
                        to_hit(rh.hit.geomID[j], rh.hit.primID[j], rh.ray.tfar[j]);
            }
            break;
        case EmbreePath::Stream: {
            thread_local std::vector<RTCRayHit> buffer;
            buffer.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                fill_ray(rays[i], static_cast<unsigned>(i), buffer[i].ray);
                clear_hit(buffer[i].hit);
            }
            if (n > 0)
                rtcIntersect1M(m_impl->scene, &ctx.rtc, buffer.data(),
                               static_cast<unsigned>(n), sizeof(RTCRayHit));
            for (std::size_t i = 0; i < n; ++i)
                hits[i] = to_hit(buffer[i].hit.geomID, buffer[i].hit.primID,
                                 buffer[i].ray.tfar);
            break;
        }
    }
}

void EmbreeScene::occluded(std::span<const Ray> rays, std::span<std::uint8_t> occluded,
                           EmbreePath path, bool coherent,
                           std::span<const IgnorePrims> ignore) const {
    if (occluded.size() != rays.size())
        throw std::invalid_argument("EmbreeScene::occluded: size mismatch");
    QueryContext ctx = m_impl->make_context(this, coherent, ignore);
    const std::size_t n = rays.size();
    switch (path) {
        case EmbreePath::Single:
            for (std::size_t i = 0; i < n; ++i) {
                RTCRay r;
                fill_ray(rays[i], static_cast<unsigned>(i), r);
                const bool active = r.tnear <= r.tfar;
                rtcOccluded1(m_impl->scene, &ctx.rtc, &r);
                occluded[i] = active && r.tfar == kNegInfinity;
            }
            break;
        case EmbreePath::Packet16:
            for (std::size_t first = 0; first < n; first += 16) {
                alignas(64) RTCRay16 rp;
                alignas(64) int valid[16];
                const std::size_t count = std::min<std::size_t>(16, n - first);
                fill_packet(rays, first, rp, valid);
                rtcOccluded16(valid, m_impl->scene, &ctx.rtc, &rp);
                for (std::size_t j = 0; j < count; ++j)
                    occluded[first + j] = valid[j] == -1 && rp.tfar[j] == kNegInfinity;
            }
            break;
        case EmbreePath::Stream: {
            thread_local std::vector<RTCRay> buffer;
            thread_local std::vector<std::uint8_t> active;
            buffer.resize(n);
            active.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                fill_ray(rays[i], static_cast<unsigned>(i), buffer[i]);
                active[i] = buffer[i].tnear <= buffer[i].tfar;
            }
            if (n > 0)
                rtcOccluded1M(m_impl->scene, &ctx.rtc, buffer.data(),
                              static_cast<unsigned>(n), sizeof(RTCRay));
            for (std::size_t i = 0; i < n; ++i)
                occluded[i] = active[i] && buffer[i].tfar == kNegInfinity;
            break;
        }
    }
}

}  // namespace lcts

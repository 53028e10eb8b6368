#include "lcts/geometry/segment_packet.h"

#include <immintrin.h>

namespace lcts {
namespace {

Ray lane_ray(const SegmentPacket& p, int i) {
    Ray r;
    r.org = Vec3(p.ox[i], p.oy[i], p.oz[i]);
    r.dir = Vec3(p.dx[i], p.dy[i], p.dz[i]);
    r.tmin = p.tmin[i];
    r.tmax = p.tmax[i];
    return r;
}

#if defined(__x86_64__) || defined(__i386__)
#define LCTS_PACKET_AVX2 1

// Every function below repeats its scalar twin in primitives.cpp: the same
// operations on the same operands in the same order (no fused multiply–add),
// with each early return turned into a lane mask.
#define LCTS_AVX2 __attribute__((target("avx2")))

LCTS_AVX2 inline __m256 splat(float x) {
    return _mm256_set1_ps(x);
}
LCTS_AVX2 inline __m256 mul(__m256 a, __m256 b) {
    return _mm256_mul_ps(a, b);
}
LCTS_AVX2 inline __m256 add(__m256 a, __m256 b) {
    return _mm256_add_ps(a, b);
}
LCTS_AVX2 inline __m256 sub(__m256 a, __m256 b) {
    return _mm256_sub_ps(a, b);
}
// a·b as the scalar code writes it: (ax·bx + ay·by) + az·bz.
LCTS_AVX2 inline __m256 dot(__m256 ax, __m256 ay, __m256 az, __m256 bx, __m256 by,
                            __m256 bz) {
    return add(add(mul(ax, bx), mul(ay, by)), mul(az, bz));
}
// Ordered comparisons: false for NaN, as the scalar `>=`, `<=`, `>`, `<`.
LCTS_AVX2 inline __m256 ge(__m256 a, __m256 b) {
    return _mm256_cmp_ps(a, b, _CMP_GE_OQ);
}
LCTS_AVX2 inline __m256 le(__m256 a, __m256 b) {
    return _mm256_cmp_ps(a, b, _CMP_LE_OQ);
}
LCTS_AVX2 inline __m256 gt(__m256 a, __m256 b) {
    return _mm256_cmp_ps(a, b, _CMP_GT_OQ);
}
LCTS_AVX2 inline __m256 lt(__m256 a, __m256 b) {
    return _mm256_cmp_ps(a, b, _CMP_LT_OQ);
}
// The scalar `!(x == 0)`: true for NaN.
LCTS_AVX2 inline __m256 nonzero(__m256 a) {
    return _mm256_cmp_ps(a, _mm256_setzero_ps(), _CMP_NEQ_UQ);
}
LCTS_AVX2 inline __m256 both(__m256 a, __m256 b) {
    return _mm256_and_ps(a, b);
}
LCTS_AVX2 inline std::uint32_t mask_of(__m256 m) {
    return static_cast<std::uint32_t>(_mm256_movemask_ps(m));
}
// `num / den` in the lanes of `ok`, 1 elsewhere (no division by zero).
LCTS_AVX2 inline __m256 divide(__m256 num, __m256 den, __m256 ok) {
    return _mm256_div_ps(num, _mm256_blendv_ps(splat(1.0f), den, ok));
}

LCTS_AVX2 std::uint32_t triangle_lanes(const Triangle& tri, const SegmentPacket& p,
                                       std::uint32_t active) {
    const __m256 dx = _mm256_load_ps(p.dx), dy = _mm256_load_ps(p.dy),
                 dz = _mm256_load_ps(p.dz);
    const __m256 ax = splat(tri.e1.x()), ay = splat(tri.e1.y()), az = splat(tri.e1.z());
    const __m256 bx = splat(tri.e2.x()), by = splat(tri.e2.y()), bz = splat(tri.e2.z());
    const __m256 px = sub(mul(dy, bz), mul(dz, by));
    const __m256 py = sub(mul(dz, bx), mul(dx, bz));
    const __m256 pz = sub(mul(dx, by), mul(dy, bx));
    const __m256 det = dot(ax, ay, az, px, py, pz);
    __m256 ok = nonzero(det);
    const __m256 inv = divide(splat(1.0f), det, ok);
    const __m256 tx = sub(_mm256_load_ps(p.ox), splat(tri.v0.x()));
    const __m256 ty = sub(_mm256_load_ps(p.oy), splat(tri.v0.y()));
    const __m256 tz = sub(_mm256_load_ps(p.oz), splat(tri.v0.z()));
    const __m256 u = mul(dot(tx, ty, tz, px, py, pz), inv);
    ok = both(ok, both(ge(u, splat(0.0f)), le(u, splat(1.0f))));
    if ((mask_of(ok) & active) == 0) return 0;
    const __m256 qx = sub(mul(ty, az), mul(tz, ay));
    const __m256 qy = sub(mul(tz, ax), mul(tx, az));
    const __m256 qz = sub(mul(tx, ay), mul(ty, ax));
    const __m256 v = mul(dot(dx, dy, dz, qx, qy, qz), inv);
    ok = both(ok, both(ge(v, splat(0.0f)), le(add(u, v), splat(1.0f))));
    const __m256 t = mul(dot(bx, by, bz, qx, qy, qz), inv);
    ok = both(ok, both(ge(t, _mm256_load_ps(p.tmin)), le(t, _mm256_load_ps(p.tmax))));
    return mask_of(ok) & active;
}

LCTS_AVX2 std::uint32_t polygon_lanes(const Polygon& poly, std::span<const Vec3> pool,
                                      const SegmentPacket& p, std::uint32_t active) {
    const __m256 o[3] = {_mm256_load_ps(p.ox), _mm256_load_ps(p.oy),
                         _mm256_load_ps(p.oz)};
    const __m256 d[3] = {_mm256_load_ps(p.dx), _mm256_load_ps(p.dy),
                         _mm256_load_ps(p.dz)};
    const __m256 nx = splat(poly.normal.x()), ny = splat(poly.normal.y()),
                 nz = splat(poly.normal.z());
    const __m256 denom = dot(nx, ny, nz, d[0], d[1], d[2]);
    __m256 ok = nonzero(denom);
    const __m256 t =
        divide(sub(splat(poly.d), dot(nx, ny, nz, o[0], o[1], o[2])), denom, ok);
    ok = both(ok, both(ge(t, _mm256_load_ps(p.tmin)), le(t, _mm256_load_ps(p.tmax))));
    if ((mask_of(ok) & active) == 0) return 0;
    const __m256 pu = add(o[poly.axis_u], mul(t, d[poly.axis_u]));
    const __m256 pv = add(o[poly.axis_v], mul(t, d[poly.axis_v]));
    // Crossing-number test (even–odd rule); an edge with vi == vj never
    // crosses (the scalar condition (vi > pv) != (vj > pv) is false).
    __m256 inside = _mm256_setzero_ps();
    const Vec3* v = pool.data() + poly.first;
    for (std::uint32_t i = 0, j = poly.count - 1; i < poly.count; j = i++) {
        const float ui = v[i][poly.axis_u], vi = v[i][poly.axis_v];
        const float uj = v[j][poly.axis_u], vj = v[j][poly.axis_v];
        if (vi == vj) continue;
        const __m256 crosses = _mm256_xor_ps(gt(splat(vi), pv), gt(splat(vj), pv));
        const __m256 x =
            add(_mm256_div_ps(mul(splat(uj - ui), sub(pv, splat(vi))), splat(vj - vi)),
                splat(ui));
        inside = _mm256_xor_ps(inside, both(crosses, lt(pu, x)));
    }
    return mask_of(both(ok, inside)) & active;
}

bool cpu_has_avx2() {
    static const bool has = __builtin_cpu_supports("avx2");
    return has;
}
#endif

}  // namespace

void SegmentPacket::load(std::span<const Ray> segments) {
    count = static_cast<int>(std::min<std::size_t>(segments.size(), kWidth));
    for (int i = 0; i < kWidth; ++i) {
        const Ray& r = segments[i < count ? i : 0];
        ox[i] = r.org.x();
        oy[i] = r.org.y();
        oz[i] = r.org.z();
        dx[i] = r.dir.x();
        dy[i] = r.dir.y();
        dz[i] = r.dir.z();
        tmin[i] = r.tmin;
        tmax[i] = r.tmax;
    }
}

std::uint32_t packet_hits_scalar(const Geometry& geometry, std::uint32_t prim,
                                 const SegmentPacket& packet, std::uint32_t active) {
    std::uint32_t hits = 0;
    float t = 0.0f;
    for (int i = 0; i < packet.count; ++i)
        if ((active >> i & 1u) != 0 && geometry.intersect(prim, lane_ray(packet, i), t))
            hits |= 1u << i;
    return hits;
}

std::uint32_t packet_hits(const Geometry& geometry, std::uint32_t prim,
                          const SegmentPacket& packet, std::uint32_t active) {
#ifdef LCTS_PACKET_AVX2
    if (cpu_has_avx2()) {
        switch (geometry.type(prim)) {
            case PrimType::Triangle:
                return triangle_lanes(geometry.triangle(prim), packet, active);
            case PrimType::Polygon:
            case PrimType::Patch:
                return polygon_lanes(geometry.polygon(prim), geometry.vertex_pool(),
                                     packet, active);
            default:
                break;
        }
    }
#endif
    return packet_hits_scalar(geometry, prim, packet, active);
}

bool packet_kernel_uses_simd() {
#ifdef LCTS_PACKET_AVX2
    return cpu_has_avx2();
#else
    return false;
#endif
}

}  // namespace lcts

#pragma once
// Scene primitives and their intersection routines. Every traversal (brute
// force, kd-tree, ropes, LCTS) and the Embree user geometry call exactly these
// routines, so all kd-based methods agree bit for bit.

#include <cstdint>
#include <span>
#include <vector>

#include "lcts/geometry/vec.h"

namespace lcts {

enum class PrimType : std::uint8_t { Triangle, Polygon, Patch, Sphere, Cone };

/// Triangle stored in Möller–Trumbore form: v0, e1 = v1 − v0, e2 = v2 − v0.
struct Triangle {
    Vec3 v0, e1, e2;
};

/// Planar polygon (possibly concave, up to thousands of vertices) whose
/// vertices are `count` consecutive entries of the geometry's vertex pool,
/// starting at `first`. `normal` is unit length (Newell), the plane is
/// normal·x = d; the point-in-polygon test projects onto axes (u, v).
/// A patch (NFF `pp`) is a polygon with per-vertex shading normals stored at the
/// same indices of the normal pool.
struct Polygon {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
    Vec3 normal = Vec3::UnitZ();
    float d = 0.0f;
    std::uint8_t axis_u = 0, axis_v = 1;
};

struct Sphere {
    Vec3 center;
    float radius;
};

/// Open truncated cone (or cylinder when the radii are equal) without caps,
/// as NFF `c`: base centre and radius, apex centre and radius.
struct Cone {
    Vec3 base;
    float base_radius;
    Vec3 apex;
    float apex_radius;
};

/// Reference from the global primitive id to the typed array.
struct PrimRef {
    PrimType type;
    std::uint32_t index;
};

inline constexpr std::uint32_t kNoPrimitive = 0xffffffffu;

/// A closest hit: parameter t along the ray and the primitive id.
struct Hit {
    float t = kInfinity;
    std::uint32_t prim = kNoPrimitive;
    bool valid() const { return prim != kNoPrimitive; }
};

// Per-type routines. Each returns true when the ray meets the primitive at a
// parameter t with ray.tmin <= t <= ray.tmax and writes the smallest such t.
bool intersect(const Triangle& tri, const Ray& ray, float& t);
bool intersect(const Polygon& poly, std::span<const Vec3> pool, const Ray& ray, float& t);
bool intersect(const Sphere& sphere, const Ray& ray, float& t);
bool intersect(const Cone& cone, const Ray& ray, float& t);

/// Newell normal of a closed polygon (not normalised; its length is twice the
/// area for planar polygons). Zero for degenerate input.
Vec3d newell_normal(std::span<const Vec3> verts);

/// Flat primitive store shared by the scene and all acceleration structures.
/// Primitive ids are indices into `refs`.
class Geometry {
  public:
    std::uint32_t add_triangle(const Vec3& a, const Vec3& b, const Vec3& c);
    /// Adds a planar polygon of at least three vertices. `normals`, when not
    /// empty, has one shading normal per vertex and makes the polygon a patch.
    /// The caller has validated planarity and non-degeneracy.
    std::uint32_t add_polygon(std::span<const Vec3> verts,
                              std::span<const Vec3> normals = {});
    std::uint32_t add_sphere(const Vec3& center, float radius);
    std::uint32_t add_cone(const Vec3& base, float base_radius, const Vec3& apex,
                           float apex_radius);

    std::uint32_t size() const { return static_cast<std::uint32_t>(m_refs.size()); }
    PrimRef ref(std::uint32_t prim) const { return m_refs[prim]; }
    PrimType type(std::uint32_t prim) const { return m_refs[prim].type; }

    const Triangle& triangle(std::uint32_t prim) const {
        return m_triangles[m_refs[prim].index];
    }
    const Polygon& polygon(std::uint32_t prim) const {
        return m_polygons[m_refs[prim].index];
    }
    const Sphere& sphere(std::uint32_t prim) const {
        return m_spheres[m_refs[prim].index];
    }
    const Cone& cone(std::uint32_t prim) const { return m_cones[m_refs[prim].index]; }
    /// Vertices of a polygon or patch primitive.
    std::span<const Vec3> polygon_vertices(std::uint32_t prim) const;
    std::span<const Vec3> vertex_pool() const { return m_vertices; }
    /// Unit shading normals of a patch primitive's vertices (for a polygon:
    /// its plane normal, once per vertex).
    std::span<const Vec3> polygon_normals(std::uint32_t prim) const {
        const Polygon& p = polygon(prim);
        return std::span<const Vec3>(m_normals).subspan(p.first, p.count);
    }

    /// Closest intersection of `ray` with primitive `prim` in [tmin, tmax].
    bool intersect(std::uint32_t prim, const Ray& ray, float& t) const {
        const PrimRef r = m_refs[prim];
        switch (r.type) {
            case PrimType::Triangle:
                return lcts::intersect(m_triangles[r.index], ray, t);
            case PrimType::Polygon:
            case PrimType::Patch:
                return lcts::intersect(m_polygons[r.index], m_vertices, ray, t);
            case PrimType::Sphere:
                return lcts::intersect(m_spheres[r.index], ray, t);
            case PrimType::Cone:
                return lcts::intersect(m_cones[r.index], ray, t);
        }
        return false;
    }

    /// Bounding box of a primitive (finite for finite input).
    Aabb bounds(std::uint32_t prim) const;
    /// Conservative bounds of the part of the primitive inside `box` (empty if
    /// none): exact clipping for triangles and polygons, box ∩ bounds for
    /// spheres and cones; rounded outward so no point of the primitive inside
    /// `box` is lost to rounding.
    Aabb clipped_bounds(std::uint32_t prim, const Aabb& box) const;
    /// Geometric unit normal at a point on the primitive (for patches: the
    /// interpolated shading normal).
    Vec3 normal(std::uint32_t prim, const Vec3& p) const;
    /// Bounds of all primitives.
    Aabb bounds() const;

  private:
    std::vector<PrimRef> m_refs;
    std::vector<Triangle> m_triangles;
    std::vector<Polygon> m_polygons;
    std::vector<Sphere> m_spheres;
    std::vector<Cone> m_cones;
    std::vector<Vec3> m_vertices;
    std::vector<Vec3> m_normals;  // parallel to m_vertices; used for patches only
};

}  // namespace lcts

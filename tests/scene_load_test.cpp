// Scene loaders: NFF, OBJ/MTL, PLY — counts, bounds, materials, cameras, and
// every class of malformed input (InputError with the right line).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "lcts/scene/load.h"
#include "test_util.h"

namespace lcts {
namespace {

namespace fs = std::filesystem;

fs::path data_dir() {
    return test::source_dir() / "tests" / "data";
}

Scene nff(const std::string& text) {
    std::istringstream in(text);
    return load_nff(in, "test.nff");
}
Scene obj(const std::string& text) {
    std::istringstream in(text);
    return load_obj(in, "test.obj", data_dir());
}
Scene ply(const std::string& text) {
    std::istringstream in(text);
    return load_ply(in, "test.ply");
}

// Runs `load` and checks it throws InputError at `line` with `needle` in the
// message.
template <typename Load>
void expect_error(Load&& load, int line, const std::string& needle) {
    try {
        load();
        ADD_FAILURE() << "no InputError (expected line " << line << ", '" << needle
                      << "')";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
}

struct Counts {
    int sphere = 0, polygon = 0, patch = 0, cylinder = 0, cone = 0, triangle = 0;
    int total() const { return sphere + polygon + patch + cylinder + cone + triangle; }
};

Counts count(const Scene& s) {
    Counts c;
    for (std::uint32_t p = 0; p < s.primitive_count(); ++p) {
        switch (s.geometry.type(p)) {
            case PrimType::Sphere:
                ++c.sphere;
                break;
            case PrimType::Polygon:
                ++c.polygon;
                break;
            case PrimType::Patch:
                ++c.patch;
                break;
            case PrimType::Triangle:
                ++c.triangle;
                break;
            case PrimType::Cone: {
                const Cone& k = s.geometry.cone(p);
                ++(k.base_radius == k.apex_radius ? c.cylinder : c.cone);
                break;
            }
        }
    }
    return c;
}

void expect_consistent(const Scene& s) {
    ASSERT_EQ(s.prim_material.size(), s.primitive_count());
    ASSERT_EQ(s.prim_line.size(), s.primitive_count());
    for (std::uint32_t p = 0; p < s.primitive_count(); ++p) {
        ASSERT_LT(s.prim_material[p], s.materials.size());
        ASSERT_TRUE(s.geometry.bounds(p).finite());
    }
}

// ---------------------------------------------------------------- NFF

TEST(NffLoader, SmallSceneEveryRecord) {
    const Scene s = load_scene(data_dir() / "small.nff");
    expect_consistent(s);
    const Counts c = count(s);
    EXPECT_EQ(c.sphere, 1);
    EXPECT_EQ(c.polygon, 2);
    EXPECT_EQ(c.patch, 1);
    EXPECT_EQ(c.cylinder, 1);
    EXPECT_EQ(c.cone, 1);
    EXPECT_EQ(c.total(), 6);

    ASSERT_TRUE(s.camera.has_value());
    EXPECT_EQ(s.camera->from, Vec3(0, -5, 1));
    EXPECT_EQ(s.camera->at, Vec3(0, 0, 0.5f));
    EXPECT_EQ(s.camera->up, Vec3(0, 0, 1));
    EXPECT_FLOAT_EQ(s.camera->angle, 40.0f);
    EXPECT_FLOAT_EQ(s.camera->hither, 0.1f);
    EXPECT_EQ(s.camera->resolution, 64);
    EXPECT_EQ(s.background, Vec3(0.1f, 0.2f, 0.3f));
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].color, Vec3::Ones());
    EXPECT_EQ(s.lights[1].color, Vec3::Constant(0.5f));
    EXPECT_EQ(s.lights[1].position, Vec3(-3, -3, 4));

    // Primitive order and lines follow the file.
    EXPECT_EQ(s.geometry.type(0), PrimType::Polygon);
    EXPECT_EQ(s.prim_line[0], 13u);
    EXPECT_EQ(s.geometry.type(1), PrimType::Sphere);
    EXPECT_EQ(s.prim_line[1], 19u);
    EXPECT_EQ(s.prim_line[2], 21u);
    EXPECT_EQ(s.prim_line[4], 33u);  // `c` written on three lines
    EXPECT_EQ(s.prim_line[5], 36u);

    // Materials: reflectance = colour × Kd, display colour = colour.
    const Material& m = s.material_of(1);
    EXPECT_EQ(m.color, Vec3(1, 0.5f, 0.25f));
    EXPECT_TRUE(m.reflectance.isApprox(Vec3(0.5f, 0.25f, 0.125f)));
    EXPECT_EQ(m.emission, Vec3::Zero());
    EXPECT_EQ(s.prim_material[1], s.prim_material[2]);
    EXPECT_NE(s.prim_material[0], s.prim_material[1]);
    EXPECT_TRUE(s.material_of(3).reflectance.isApprox(Vec3(0.18f, 0.81f, 0.18f)));

    // The concave hexagon stays one polygon of six vertices.
    EXPECT_EQ(s.geometry.polygon_vertices(2).size(), 6u);
    // The cone record on three lines.
    const Cone& k = s.geometry.cone(4);
    EXPECT_EQ(k.base, Vec3(1, 1, 0));
    EXPECT_EQ(k.apex, Vec3(1, 1, 1));
    EXPECT_FLOAT_EQ(k.base_radius, 0.2f);

    const Aabb b = s.geometry.bounds();
    EXPECT_FLOAT_EQ(b.lo.x(), -2.0f);
    EXPECT_FLOAT_EQ(b.hi.y(), 2.0f);
    EXPECT_FLOAT_EQ(b.lo.z(), 0.0f);
    EXPECT_GE(b.hi.z(), 1.5f);
}

TEST(NffLoader, DefaultMaterialAndDuplicateVertices) {
    // No `f`: the default material. Repeated vertices (consecutive and the
    // closing one) are dropped.
    const Scene s = nff("p 6\n0 0 0\n1 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 0\n");
    ASSERT_EQ(s.primitive_count(), 1u);
    EXPECT_EQ(s.geometry.polygon_vertices(0).size(), 4u);
    EXPECT_EQ(s.material_of(0).name, "default");
    EXPECT_EQ(s.material_of(0).reflectance, Vec3::Constant(0.75f));
    EXPECT_FALSE(s.camera.has_value());
}

TEST(NffLoader, IdenticalMaterialsShared) {
    const Scene s =
        nff("f 1 0 0 0.5 0 0 0 1\ns 0 0 0 1\nf 0 1 0 0.5 0 0 0 1\ns 3 0 0 1\n"
            "f 1 0 0 0.5 0 0 0 1\ns 6 0 0 1\n");
    EXPECT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.prim_material[0], s.prim_material[2]);
}

TEST(NffLoader, MalformedInput) {
    auto bad = [](const std::string& text, int line, const std::string& needle) {
        SCOPED_TRACE(text);
        expect_error([&] { nff(text); }, line, needle);
    };
    bad("s 0 0 0 1\nq 1 2 3\n", 2, "unknown NFF keyword 'q'");
    bad("s 0 0 0 1\ns 0 0\n", 2, "unexpected end of file in 's' record of line 2");
    bad("p 4\n0 0 0\n1 0 0\n1 1 0\n", 4, "unexpected end of file in 'p'");
    bad("\ns 0 0 x 1\n", 2, "expected sphere centre, got 'x'");
    bad("s 0 0 0 nan\n", 1, "non-finite sphere radius");
    bad("s 0 0 0 1\ns 0 inf 0 1\n", 2, "non-finite");
    bad("s 0 0 0 1e39\n", 1, "non-finite");
    bad("s 0 0 0 -1\n", 1, "sphere radius must be positive");
    bad("c 0 0 0 -0.5\n0 0 1 0.5\n", 1, "negative cone radius");
    bad("c 0 0 0 0 0 0 1 0\n", 1, "both radii zero");
    bad("c 1 2 3 0.5 1 2 3 0.5\n", 1, "base and apex coincide");
    bad("#\np 2\n0 0 0\n1 0 0\n", 2, "at least 3 vertices");
    bad("p 3\n0 0 0\n1 1 1\n2 2 2\n", 1, "degenerate");
    bad("p 4\n0 0 0\n1 0 0\n1 0 0\n0 0 0\n", 1, "fewer than 3 distinct");
    bad("p 4\n0 0 0\n1 0 0\n1 1 0.01\n0 1 0\n", 1, "not planar");
    bad("pp 3\n0 0 0 0 0 1\n1 0 0 0 0 0\n0 1 0 0 0 1\n", 1, "normal of zero length");
    bad("p 3.5\n", 1, "expected vertex count");
    bad("v\nfrom 0 0 0\nat 0 0 1\nup 0 1 0\nangle 45\nresolution 8 8\n", 6,
        "expected 'hither'");
    bad("v\nfrom 0 0 0\nat 0 0 0\nup 0 1 0\nangle 45\nhither 0\nresolution 8 8\n", 1,
        "coincide");
    bad("v\nfrom 0 0 0\nat 0 0 1\nup 0 0 1\nangle 45\nhither 0\nresolution 8 8\n", 1,
        "parallel");
    bad("f 2 0 0 1 0 0 0 1\n", 1, "colour outside [0, 1]");
    bad("b -1 0 0\n", 1, "negative background colour");
    bad("l 0 0 0 1 1\ns 0 0 0 1\n", 2, "expected light colour, got 's'");
}

TEST(NffLoader, SpdScenesHaveThePaperCounts) {
    LCTS_REQUIRE_SHARED();
    struct Expected {
        const char* name;
        Counts counts;
    };
    // REFERENCES §7: sphere/polygon/patch/cylinder/cone.
    const Expected table[] = {
        {"balls", {7381, 1, 0, 0, 0, 0}},      {"gears", {0, 9345, 0, 0, 0, 0}},
        {"lattice", {2197, 0, 0, 6084, 0, 0}}, {"mount", {4, 8192, 0, 0, 0, 0}},
        {"rings", {4200, 1, 0, 4200, 0, 0}},   {"teapot", {0, 144, 9120, 0, 0, 0}},
        {"tetra", {0, 4096, 0, 0, 0, 0}},      {"tree", {4095, 1, 0, 0, 4095, 0}},
    };
    for (const Expected& e : table) {
        SCOPED_TRACE(e.name);
        const fs::path path =
            test::shared_dir() / "data" / "spd" / (std::string(e.name) + ".nff");
        const auto start = std::chrono::steady_clock::now();
        const Scene s = load_scene(path);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                .count();
        std::printf("%-8s %6u primitives, loaded in %.3f s\n", e.name,
                    s.primitive_count(), seconds);
        expect_consistent(s);
        const Counts c = count(s);
        EXPECT_EQ(c.sphere, e.counts.sphere);
        EXPECT_EQ(c.polygon, e.counts.polygon);
        EXPECT_EQ(c.patch, e.counts.patch);
        EXPECT_EQ(c.cylinder, e.counts.cylinder);
        EXPECT_EQ(c.cone, e.counts.cone);
        EXPECT_EQ(c.triangle, 0);
        EXPECT_TRUE(s.camera.has_value());
        EXPECT_FALSE(s.lights.empty());
    }
}

TEST(NffLoader, GearsKeepsConcave144Gons) {
    LCTS_REQUIRE_SHARED();
    const Scene s = load_scene(test::shared_dir() / "data" / "spd" / "gears.nff");
    std::size_t max_count = 0;
    for (std::uint32_t p = 0; p < s.primitive_count(); ++p)
        max_count = std::max(max_count, s.geometry.polygon_vertices(p).size());
    EXPECT_EQ(max_count, 144u);
}

// ---------------------------------------------------------------- OBJ / MTL

// Is `p` strictly inside the prism over the convex quad `top` (x, z) of height h?
bool in_block(const Vec3& p, const std::vector<Vec2>& top, float h) {
    if (p.y() <= 0.0f || p.y() >= h) return false;
    int sign = 0;
    for (std::size_t i = 0; i < top.size(); ++i) {
        const Vec2 a = top[i], b = top[(i + 1) % top.size()];
        const float cross =
            (b.x() - a.x()) * (p.z() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
        const int s = cross > 0 ? 1 : -1;
        if (sign == 0) sign = s;
        if (s != sign) return false;
    }
    return true;
}

TEST(ObjLoader, CornellBox) {
    const Scene s = load_scene(test::source_dir() / "scenes" / "cornell-box.obj");
    expect_consistent(s);
    const Counts c = count(s);
    // floor, 8 ceiling quads, light, back, green wall, 2 × 5 block faces: quads;
    // the red wall (not planar as published) as two triangles.
    EXPECT_EQ(c.polygon, 22);
    EXPECT_EQ(c.triangle, 2);
    EXPECT_EQ(c.total(), 24);
    ASSERT_EQ(s.materials.size(), 4u);

    const Aabb b = s.geometry.bounds();
    EXPECT_FLOAT_EQ(b.lo.x(), 0.0f);
    EXPECT_FLOAT_EQ(b.hi.x(), 556.0f);
    EXPECT_FLOAT_EQ(b.hi.y(), 548.8f);
    EXPECT_FLOAT_EQ(b.hi.z(), 559.2f);

    ASSERT_TRUE(s.camera.has_value());
    EXPECT_EQ(s.camera->from, Vec3(278, 273, -800));
    EXPECT_EQ(s.camera->at, Vec3(278, 273, 0));
    EXPECT_EQ(s.camera->up, Vec3(0, 1, 0));
    EXPECT_NEAR(s.camera->angle, 2.0 * std::atan(0.0125 / 0.035) * 180.0 / M_PI, 0.01);
    EXPECT_EQ(s.camera->resolution, 512);

    int lights = 0;
    double light_area = 0.0;
    const std::vector<Vec2> short_top = {{130, 65}, {82, 225}, {240, 272}, {290, 114}};
    const std::vector<Vec2> tall_top = {{423, 247}, {265, 296}, {314, 456}, {472, 406}};
    for (std::uint32_t p = 0; p < s.primitive_count(); ++p) {
        const Material& m = s.material_of(p);
        Vec3 centroid = Vec3::Zero();
        std::vector<Vec3> verts;
        if (s.geometry.type(p) == PrimType::Triangle) {
            const Triangle& t = s.geometry.triangle(p);
            verts = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        } else {
            const auto span = s.geometry.polygon_vertices(p);
            verts.assign(span.begin(), span.end());
        }
        for (const Vec3& v : verts) centroid += v / float(verts.size());
        const Vec3 n = s.geometry.normal(p, centroid);
        // Every normal points into the free space of the box.
        const Vec3 q = centroid + 1.0f * n;
        EXPECT_TRUE(q.x() > 0 && q.x() < 556 && q.y() > 0 && q.y() < 548.8f &&
                    q.z() > 0 && q.z() < 559.2f)
            << "primitive " << p << " (line " << s.prim_line[p]
            << ") faces out of the box";
        EXPECT_FALSE(in_block(q, short_top, 165) || in_block(q, tall_top, 330))
            << "primitive " << p << " (line " << s.prim_line[p] << ") faces into a block";
        if (m.name == "light") {
            ++lights;
            EXPECT_TRUE(n.isApprox(Vec3(0, -1, 0)));
            // A rectangle: twice the triangle (v0, v1, v2).
            light_area += double((verts[1] - verts[0]).cross(verts[2] - verts[0]).norm());
        }
    }
    EXPECT_EQ(lights, 1);
    EXPECT_NEAR(light_area, 130.0 * 105.0, 1e-3);

    for (const Material& m : s.materials) {
        if (m.name == "light") {
            EXPECT_TRUE(m.emission.isApprox(float(M_PI) * Vec3(17, 12, 4), 1e-4f));
        } else if (m.name == "red") {
            EXPECT_EQ(m.reflectance, Vec3(0.63f, 0.065f, 0.05f));
            EXPECT_EQ(m.color, m.reflectance);
            EXPECT_EQ(m.emission, Vec3::Zero());
        } else if (m.name == "white") {
            EXPECT_EQ(m.reflectance, Vec3(0.725f, 0.71f, 0.68f));
        } else {
            EXPECT_EQ(m.name, "green");
            EXPECT_EQ(m.reflectance, Vec3(0.14f, 0.45f, 0.091f));
        }
    }

    // The camera looks at the back wall through the open front: the centre ray
    // goes +z, and +x is on the left of the image.
    const Ray centre = s.camera->primary_ray(256, 256, 513);
    EXPECT_TRUE(centre.dir.isApprox(Vec3(0, 0, 1)));
    const Ray left = s.camera->primary_ray(0, 256, 513);
    EXPECT_GT(left.dir.x(), 0.0f);
}

TEST(ObjLoader, FacesMaterialsAndIndices) {
    const Scene s =
        obj("mtllib simple.mtl\n"
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
            "f 1 2 3\n"  // before usemtl: default material
            "usemtl lamp\n"
            "f 1/1 2/1 3/1 4/1\n"  // quad stays one polygon
            "usemtl grey\n"
            "f -4//1 -3//1 -1//1\n"
            "g group\no object\ns off\n");
    expect_consistent(s);
    ASSERT_EQ(s.primitive_count(), 3u);
    EXPECT_EQ(s.geometry.type(0), PrimType::Triangle);
    EXPECT_EQ(s.geometry.type(1), PrimType::Polygon);
    EXPECT_EQ(s.geometry.polygon_vertices(1).size(), 4u);
    EXPECT_EQ(s.geometry.type(2), PrimType::Triangle);
    EXPECT_EQ(s.material_of(0).name, "default");
    EXPECT_EQ(s.material_of(1).name, "lamp");
    EXPECT_EQ(s.material_of(1).emission, Vec3(10, 9, 8));
    EXPECT_EQ(s.material_of(1).reflectance, Vec3(0.8f, 0.7f, 0.6f));
    EXPECT_EQ(s.material_of(2).name, "grey");
    EXPECT_EQ(s.material_of(2).reflectance, Vec3::Constant(0.5f));
    EXPECT_EQ(s.material_of(2).emission, Vec3::Zero());
    EXPECT_EQ(s.prim_line[0], 8u);
    EXPECT_EQ(s.prim_line[1], 10u);
    const Triangle& t = s.geometry.triangle(2);
    EXPECT_EQ(t.v0, Vec3(0, 0, 0));
    EXPECT_EQ(t.v0 + t.e2, Vec3(0, 1, 0));
}

TEST(ObjLoader, MalformedInput) {
    auto bad = [](const std::string& text, int line, const std::string& needle) {
        SCOPED_TRACE(text);
        expect_error([&] { obj(text); }, line, needle);
    };
    const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    bad("# c\nmtllib missing.mtl\n", 2, "cannot open material library 'missing.mtl'");
    bad("mtllib simple.mtl\nusemtl nothing\n", 2, "unknown material 'nothing'");
    bad(quad + "f 1 2 5\n", 5, "vertex index '5' out of range");
    bad(quad + "f 1 2 0\n", 5, "out of range");
    bad(quad + "f 1 2 -5\n", 5, "out of range");
    bad(quad + "f 1 2 x\n", 5, "bad vertex index");
    bad(quad + "f 1/2 2 3\n", 5, "texture coordinate index '2' out of range");
    bad(quad + "f 1 2\n", 5, "at least 3 vertices");
    bad(quad + "v 2 0 0\nf 1 2 5\n", 6, "degenerate");
    bad(quad + "f 1 2 2 1\n", 5, "fewer than 3 distinct");
    bad("v 0 0 0\nv 1 0 0\nv 1 1 0.1\nv 0 1 0\nf 1 2 3 4\n", 5, "not planar");
    bad("v 0 0 0\nv nan 0 0\n", 2, "non-finite vertex coordinate");
    bad("v 0 0\n", 1, "needs 3 coordinates");
    bad("v 0 0 0\nbogus 1\n", 2, "unknown OBJ statement 'bogus'");
    bad("\n\ncstype bspline\n", 3, "free-form");
    bad("# camera from 0 0 0 at 0 0 1 up 0 1 0\n", 1, "expected 'angle'");
    bad("#camera from 0 0 0 at 0 0 1 up 0 1 0 angle 200\n", 1, "view angle");
    bad("# camera from 0 0 0 at 0 0 1 up 0 1 0 angle 40 zoom 2\n", 1, "unknown field");
    // Comments that merely mention a camera are comments.
    EXPECT_NO_THROW(obj("# camera: none\n# the camera from above\n"));
}

TEST(MtlLoader, MalformedInput) {
    auto bad = [](const std::string& text, int line, const std::string& needle) {
        SCOPED_TRACE(text);
        std::istringstream in(text);
        expect_error([&] { load_mtl(in, "test.mtl"); }, line, needle);
    };
    bad("Kd 1 1 1\n", 1, "before any newmtl");
    bad("newmtl a\nKd 1 1\n", 2, "1 or 3 values");
    bad("newmtl a\nKd 1.5 0 0\n", 2, "Kd outside [0, 1]");
    bad("newmtl a\nKe -1 0 0\n", 2, "negative Ke");
    bad("newmtl a\nKe 1 nan 0\n", 2, "non-finite Ke");
    bad("newmtl a\nKd 0.5 0.5 z\n", 2, "expected a number in Kd");
    bad("newmtl a\nnewmtl a\n", 2, "defined twice");
    bad("newmtl a\nKd spectral file.rfl\n", 2, "not supported");
    bad("newmtl\n", 1, "without a name");
}

TEST(ObjLoader, MtlErrorsNameTheMtlFile) {
    const fs::path dir = test::binary_dir() / "scene_load_test_data";
    fs::create_directories(dir);
    std::ofstream(dir / "bad.mtl") << "newmtl a\nKd 0.5 0.5 0.5\nKe 1 2\n";
    std::istringstream in("mtllib bad.mtl\n");
    try {
        load_obj(in, "x.obj", dir);
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 3) << e.what();
        EXPECT_NE(e.file().find("bad.mtl"), std::string::npos) << e.what();
    }
}

// ---------------------------------------------------------------- PLY

std::string binary_cube_ply(bool big_endian) {
    const float verts[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                               {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                             {2, 3, 7, 6}, {1, 2, 6, 5}, {3, 0, 4, 7}};
    std::string out = std::string("ply\nformat ") +
                      (big_endian ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 6\n"
                      "property list uchar int vertex_indices\nend_header\n";
    auto put = [&](const void* p, std::size_t n) {
        std::string bytes(static_cast<const char*>(p), n);
        if (big_endian) std::reverse(bytes.begin(), bytes.end());
        out += bytes;
    };
    for (const auto& v : verts)
        for (float x : v) put(&x, 4);
    for (const auto& f : faces) {
        const unsigned char n = 4;
        put(&n, 1);
        for (int i : f) put(&i, 4);
    }
    return out;
}

void expect_cube(const Scene& s) {
    expect_consistent(s);
    ASSERT_EQ(s.primitive_count(), 6u);
    for (std::uint32_t p = 0; p < 6; ++p) {
        EXPECT_EQ(s.geometry.type(p), PrimType::Polygon);
        EXPECT_EQ(s.geometry.polygon_vertices(p).size(), 4u);
        // Outward normals.
        const Vec3 c = Vec3::Constant(0.5f);
        const Vec3 v = s.geometry.polygon_vertices(p)[0];
        EXPECT_GT(s.geometry.normal(p, v).dot(v - c), 0.0f) << "face " << p;
    }
    const Aabb b = s.geometry.bounds();
    EXPECT_EQ(b.lo, Vec3::Zero());
    EXPECT_EQ(b.hi, Vec3::Ones());
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].reflectance, Vec3::Constant(0.75f));
    EXPECT_EQ(s.materials[0].emission, Vec3::Zero());
    EXPECT_FALSE(s.camera.has_value());
}

TEST(PlyLoader, AsciiCube) {
    const Scene s = load_scene(data_dir() / "cube.ply");
    expect_cube(s);
    EXPECT_EQ(s.prim_line[0], 19u);
    EXPECT_EQ(s.prim_line[5], 24u);
}

TEST(PlyLoader, BinaryCubeBothEndians) {
    expect_cube(ply(binary_cube_ply(false)));
    expect_cube(ply(binary_cube_ply(true)));
}

TEST(PlyLoader, TrianglesAndNonManifoldFaces) {
    // Three triangles on one edge (non-manifold): all three faces must survive.
    const Scene s = ply(
        "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
        "property float z\nelement face 3\nproperty list uchar uint vertex_indices\n"
        "end_header\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 0 1 4\n");
    ASSERT_EQ(s.primitive_count(), 3u);
    for (std::uint32_t p = 0; p < 3; ++p)
        EXPECT_EQ(s.geometry.type(p), PrimType::Triangle);
}

TEST(PlyLoader, MalformedInput) {
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
        "end_header\n";
    const std::string verts = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    auto bad = [](const std::string& text, int line, const std::string& needle) {
        SCOPED_TRACE(text);
        expect_error([&] { ply(text); }, line, needle);
    };
    bad("plx\n", 1, "not a PLY file");
    bad("ply\nformat ascii 1.0\nelement vertex 1\n", 3, "without end_header");
    bad("ply\nformat ascii 2.0\n", 2, "bad PLY format");
    bad("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", 4,
        "unknown property type");
    bad(head + verts + "4 0 1 2\n", 14, "unexpected end of PLY data");
    bad(head + verts + "4 0 1 2 7\n", 14, "vertex index 7 out of range");
    bad(head + verts + "4 0 1 2 1\n", 14, "repeated vertex index");
    bad(head + verts + "2 0 1\n", 14, "fewer than 3 vertices");
    bad(head + "0 0 0\n1 nan 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", 11, "non-finite");
    bad(head + "0 0 0\n1 0 0\n1 1 0.5\n0 1 0\n4 0 1 2 3\n", 14, "not planar");
    bad(head + "0 0 0\n1 0 0\n2 0 0\n3 0 0\n4 0 1 2 3\n", 14, "degenerate");
    bad("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n0 0 0\n",
        7, "no faces");
    bad("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "end_header\n0 0\n",
        6, "needs properties x, y and z");
    // Binary: truncated, and a list length that points past the data.
    std::string bin = binary_cube_ply(false);
    bad(bin.substr(0, bin.size() - 3), 0, "unexpected end of binary PLY data");
    bin[bin.find("end_header\n") + 11 + 8 * 12] = char(200);
    bad(bin, 0, "unexpected end of binary PLY data");
}

// A PLY body written as ASCII or binary from the same typed values, so that one
// scene can be checked in all three formats.
enum class PlyT { U8, I32, U32, F32, F64 };
struct PlyValue {
    PlyT type;
    double value;
};
using PlyRow = std::vector<PlyValue>;

struct PlyFile {
    std::string bytes;
    std::vector<std::size_t> row_offsets;  // byte offset of every row
};

PlyFile make_ply(const std::string& format, const std::string& header,
                 const std::vector<PlyRow>& rows) {
    PlyFile f;
    f.bytes = "ply\nformat " + format + " 1.0\n" + header + "end_header\n";
    const bool ascii = format == "ascii", big = format == "binary_big_endian";
    for (const PlyRow& row : rows) {
        f.row_offsets.push_back(f.bytes.size());
        for (std::size_t i = 0; i < row.size(); ++i) {
            const PlyValue& v = row[i];
            if (ascii) {
                std::ostringstream s;
                s.precision(9);
                s << (i ? " " : "") << v.value;
                f.bytes += s.str();
                continue;
            }
            std::string b;
            auto put = [&](auto x) {
                b.assign(reinterpret_cast<const char*>(&x), sizeof x);
            };
            switch (v.type) {
                case PlyT::U8:
                    put(static_cast<std::uint8_t>(v.value));
                    break;
                case PlyT::I32:
                    put(static_cast<std::int32_t>(v.value));
                    break;
                case PlyT::U32:
                    put(static_cast<std::uint32_t>(v.value));
                    break;
                case PlyT::F32:
                    put(static_cast<float>(v.value));
                    break;
                case PlyT::F64:
                    put(v.value);
                    break;
            }
            if (big) std::reverse(b.begin(), b.end());
            f.bytes += b;
        }
        if (ascii) f.bytes += '\n';
    }
    return f;
}

// A square (0,0,0)-(1,1,0) facing −z and a triangle up to an apex, with the
// face element first, extra scalar and list properties around the index list,
// x, y, z out of order among normals and a vertex list, and two elements the
// reader does not know (before and after).
const std::string kRichHeader =
    "comment faces before vertices, extra elements and properties\n"
    "element edge 1\nproperty int vertex1\nproperty int vertex2\nproperty uchar red\n"
    "element face 2\nproperty uchar flags\nproperty list uchar float texcoord\n"
    "property list uchar int vertex_indices\nproperty float quality\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
    "element vertex 5\nproperty double z\nproperty float nx\nproperty float x\n"
    "property list uchar uint extra\nproperty float y\n"
    "element material 1\nproperty float ambient\nproperty list uint uchar name\n";

std::vector<PlyRow> rich_rows() {
    using T = PlyT;
    std::vector<PlyRow> rows;
    rows.push_back({{T::I32, 0}, {T::I32, 1}, {T::U8, 7}});  // edge
    PlyRow quad{{T::U8, 1}, {T::U8, 8}};
    for (int i = 0; i < 8; ++i) quad.push_back({T::F32, 0.125 * i});
    quad.insert(quad.end(),
                {{T::U8, 4}, {T::I32, 0}, {T::I32, 3}, {T::I32, 2}, {T::I32, 1}});
    quad.insert(quad.end(), {{T::F32, 0.5}, {T::U8, 255}, {T::U8, 0}, {T::U8, 0}});
    rows.push_back(quad);
    PlyRow tri{{T::U8, 0}, {T::U8, 6}};
    for (int i = 0; i < 6; ++i) tri.push_back({T::F32, 1.0 - 0.1 * i});
    tri.insert(tri.end(), {{T::U8, 3}, {T::I32, 0}, {T::I32, 1}, {T::I32, 4}});
    tri.insert(tri.end(), {{T::F32, 2.0}, {T::U8, 0}, {T::U8, 51}, {T::U8, 255}});
    rows.push_back(tri);
    const double xyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}};
    for (int v = 0; v < 5; ++v) {
        PlyRow row{{T::F64, xyz[v][2]}, {T::F32, -1}, {T::F32, xyz[v][0]}};
        row.push_back({T::U8, static_cast<double>(v % 3)});
        for (int i = 0; i < v % 3; ++i) row.push_back({T::U32, 100.0 + i});
        row.push_back({T::F32, xyz[v][1]});
        rows.push_back(row);
    }
    PlyRow material{
        {T::F32, 0.25}, {T::U32, 3}, {T::U8, 'a'}, {T::U8, 'b'}, {T::U8, 'c'}};
    rows.push_back(material);
    return rows;
}

TEST(PlyLoader, AnyValidFaceElementInEveryFormat) {
    for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
        SCOPED_TRACE(format);
        const PlyFile f = make_ply(format, kRichHeader, rich_rows());
        const Scene s = ply(f.bytes);
        expect_consistent(s);
        ASSERT_EQ(s.primitive_count(), 2u);
        ASSERT_EQ(s.geometry.type(0), PrimType::Polygon);
        const auto quad = s.geometry.polygon_vertices(0);
        ASSERT_EQ(quad.size(), 4u);
        EXPECT_EQ(quad[0], Vec3(0, 0, 0));
        EXPECT_EQ(quad[1], Vec3(0, 1, 0));
        EXPECT_EQ(quad[2], Vec3(1, 1, 0));
        EXPECT_EQ(quad[3], Vec3(1, 0, 0));
        EXPECT_TRUE(s.geometry.normal(0, quad[0]).isApprox(Vec3(0, 0, -1)));
        ASSERT_EQ(s.geometry.type(1), PrimType::Triangle);
        const Triangle& t = s.geometry.triangle(1);
        EXPECT_EQ(t.v0, Vec3(0, 0, 0));
        EXPECT_EQ(t.v0 + t.e1, Vec3(1, 0, 0));
        EXPECT_EQ(t.v0 + t.e2, Vec3(0.5f, 0.5f, 1));
        // Face colours become materials: uchar / 255, reflecting at most
        // kMaxColourReflectance.
        ASSERT_EQ(s.materials.size(), 2u);
        EXPECT_EQ(s.material_of(0).name, "ply-colour-0");
        EXPECT_EQ(s.material_of(0).color, Vec3(1, 0, 0));
        EXPECT_EQ(s.material_of(1).color, Vec3(0, 0.2f, 1));
        EXPECT_EQ(s.material_of(0).reflectance, Vec3(lcts::kMaxColourReflectance, 0, 0));
        EXPECT_EQ(s.material_of(1).reflectance, Vec3(0, 0.2f, lcts::kMaxColourReflectance));
        EXPECT_EQ(s.material_of(1).emission, Vec3::Zero());
        // Lines of the face rows in ASCII (after 25 header lines and the edge).
        const bool ascii = std::string(format) == "ascii";
        EXPECT_EQ(s.prim_line[0], ascii ? 27u : 0u);
        EXPECT_EQ(s.prim_line[1], ascii ? 28u : 0u);
    }
}

// Faces with an incomplete colour (red and green only) take their vertices'
// colour, here the same for all: one material.
TEST(PlyLoader, FacesWithoutColourShareTheirVerticesColour) {
    const std::string text =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nproperty float red\nproperty float green\n"
        "property float blue\nelement face 2\nproperty list uchar int vertex_indices\n"
        "property float red\nproperty float green\nend_header\n"
        "0 0 0 1 0 0\n1 0 0 1 0 0\n1 1 0 1 0 0\n0 1 0 1 0 0\n"
        "3 0 1 2 0.5 0.5\n3 0 2 3 0.5 0.5\n";
    const Scene s = ply(text);
    ASSERT_EQ(s.primitive_count(), 2u);
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].name, "ply-colour-0");
    EXPECT_EQ(s.materials[0].color, Vec3(1, 0, 0));
    // A channel at full colour reflects at most kMaxColourReflectance.
    EXPECT_EQ(s.materials[0].reflectance, Vec3(lcts::kMaxColourReflectance, 0, 0));
    EXPECT_EQ(s.prim_material[0], 0u);
    EXPECT_EQ(s.prim_material[1], 0u);
}

TEST(PlyLoader, ValuesThatAreNotUsedMayBeAnything) {
    // A NaN normal and an infinite texture coordinate are stepped over.
    const std::string text =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nproperty float nx\nelement face 1\n"
        "property list uchar int vertex_indices\nproperty list uchar double uv\n"
        "end_header\n0 0 0 nan\n1 0 0 0\n0 1 0 inf\n3 0 1 2 2 1e300 -inf\n";
    EXPECT_EQ(ply(text).primitive_count(), 1u);
}

TEST(PlyLoader, BinaryErrorsNameTheRowAndItsByteOffset) {
    auto bad = [](const std::string& bytes, const std::string& needle) {
        SCOPED_TRACE(needle);
        expect_error([&] { ply(bytes); }, 0, needle);
    };
    for (const char* format : {"binary_little_endian", "binary_big_endian"}) {
        SCOPED_TRACE(format);
        // The triangle's index 4 made 9: the second face row (row 2 of the file).
        std::vector<PlyRow> rows = rich_rows();
        rows[2][10].value = 9;
        PlyFile f = make_ply(format, kRichHeader, rows);
        bad(f.bytes, "face 1 (byte offset " + std::to_string(f.row_offsets[2]) +
                         "): vertex index 9 out of range (5 vertices)");
        // A NaN y coordinate of vertex 3 (row 6).
        rows = rich_rows();
        rows[6].back().value = std::nan("");
        f = make_ply(format, kRichHeader, rows);
        bad(f.bytes, "vertex 3 (byte offset " + std::to_string(f.row_offsets[6]) +
                         "): non-finite value");
        // A double z beyond float range.
        rows = rich_rows();
        rows[3][0].value = 1e39;
        f = make_ply(format, kRichHeader, rows);
        bad(f.bytes, "vertex 0 (byte offset " + std::to_string(f.row_offsets[3]) +
                         "): non-finite value");
        // Truncated inside the material element, and one byte too many.
        f = make_ply(format, kRichHeader, rich_rows());
        bad(f.bytes.substr(0, f.bytes.size() - 1),
            "material 0 (byte offset " + std::to_string(f.row_offsets[8]) +
                "): unexpected end of binary PLY data");
        bad(f.bytes + "xy", "data after the last element: 2 bytes from byte offset " +
                                std::to_string(f.bytes.size()));
        // The triangle made degenerate: its apex (vertex 4) moved onto the x axis.
        rows = rich_rows();
        rows[7][0].value = 0;
        rows[7].back().value = 0;
        f = make_ply(format, kRichHeader, rows);
        bad(f.bytes, "face 1 (byte offset " + std::to_string(f.row_offsets[2]) +
                         ") is degenerate");
    }
}

TEST(PlyLoader, MalformedBodiesAndHeaders) {
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
        "end_header\n";
    const std::string verts = "0 0 0\n1 0 0\n0 1 0\n";
    auto bad = [](const std::string& text, int line, const std::string& needle) {
        SCOPED_TRACE(text);
        expect_error([&] { ply(text); }, line, needle);
    };
    bad(head + verts + "3 0 1 2\n7\n", 14, "data after the last element");
    bad(head + verts + "300 0 1 2\n", 13, "face 0: value 300 out of range");
    bad(head + "0 0 0\n1 0.5x 0\n0 1 0\n3 0 1 2\n", 11, "vertex 1: expected a number");
    bad(head + verts + "3 0 1.5 2\n", 13, "expected an integer");
    bad("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uint int vertex_indices\n"
        "end_header\n" +
            verts + "70000 0 1 2\n",
        13, "bad list length 70000");
    bad("ply\nformat ascii 1.0\nformat ascii 1.0\n", 3, "two format lines");
    bad("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float x\n",
        5, "property 'x' defined twice");
    bad("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property list uchar float z\nend_header\n",
        7, "vertex property z is a list");
    bad("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
        "property list uchar int vertex_index\nend_header\n",
        10, "face element needs one vertex_indices list");
    bad("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar float vertex_indices\n"
        "end_header\n",
        9, "vertex indices must be integers");
}

// ---------------------------------------------------------------- load guards

// The Cornell box with every vertex coordinate multiplied by `scale`.
std::string scaled_cornell(double scale) {
    std::ifstream in(test::source_dir() / "scenes" / "cornell-box.obj");
    std::string out, line;
    while (std::getline(in, line)) {
        if (line.rfind("v ", 0) == 0) {
            std::istringstream s(line.substr(2));
            double x, y, z;
            s >> x >> y >> z;
            std::ostringstream v;
            v.precision(9);
            v << "v " << x * scale << ' ' << y * scale << ' ' << z * scale;
            line = v.str();
        }
        out += line + '\n';
    }
    return out;
}

TEST(LoadGuards, CoordinatesWhoseAreasOverflowAreRefused) {
    auto load = [](double scale) {
        std::istringstream in(scaled_cornell(scale));
        return load_obj(in, "scaled.obj", test::source_dir() / "scenes");
    };
    // ×1e12: the largest coordinate is 5.6e14, inside ±1e15.
    EXPECT_EQ(load(1e12).primitive_count(), load(1.0).primitive_count());
    // ×1e17: float areas would overflow; the first face (line 64) names it.
    expect_error([&] { load(1e17); }, 64, "coordinate 5.53e+19 beyond ±1e15");
    expect_error([&] { load(1e13); }, 64, "beyond ±1e15");
    expect_error([] { nff("s 0 0 0 2e15\n"); }, 1, "sphere has a coordinate");
    expect_error([] { nff("s 9e14 0 0 2e14\n"); }, 1, "sphere has a coordinate");
    expect_error([] { nff("c\n0 0 0 1\n0 0 1e16 1\n"); }, 1, "cone has a coordinate");
    expect_error([] { nff("p 3\n0 0 0\n-2e15 0 0\n0 1 0\n"); }, 1,
                 "polygon has a coordinate");
    // PLY binary: the face and its byte offset.
    std::vector<PlyRow> rows = rich_rows();
    rows[4][2].value = 3e15;  // x of vertex 1, used by both faces
    const PlyFile f = make_ply("binary_little_endian", kRichHeader, rows);
    expect_error([&] { ply(f.bytes); }, 0,
                 "face 0 (byte offset " + std::to_string(f.row_offsets[1]) +
                     ") has a coordinate 3e+15");
}

TEST(LoadGuards, EmissionAndEmittedPowerThatOverflowAreRefused) {
    auto mtl = [](const std::string& text) {
        std::istringstream in(text);
        return load_mtl(in, "test.mtl");
    };
    EXPECT_EQ(mtl("newmtl a\nKe 1e15\n")[0].emission, Vec3::Constant(1e15f));
    expect_error([&] { mtl("newmtl a\nKd 0.5\nKe 3.4e38 1 1\n"); }, 3, "Ke above 1e15");
    expect_error([&] { mtl("newmtl a\nKe 1 1 2e15\n"); }, 2, "Ke above 1e15");
    // simple.mtl's lamp has Ke 10 9 8: a 4.5e14 square emits 2.0e30.
    const std::string square =
        "mtllib simple.mtl\nv 0 0 0\nv 4.5e14 0 0\nv 4.5e14 4.5e14 0\nv 0 4.5e14 0\n"
        "v 0 0 1\nv 3e14 0 1\nv 3e14 3e14 1\nv 0 3e14 1\n";
    EXPECT_EQ(obj(square + "usemtl grey\nf 1 2 3 4\n").primitive_count(), 1u);
    expect_error(
        [&] { obj(square + "usemtl lamp\nf 1 2 3 4\n"); }, 11,
        "emitted power (emission × area, summed up to this face) reaches 2.02e+30");
    // 9e29 each: the sum passes 1e30 at the second face.
    EXPECT_EQ(obj(square + "usemtl lamp\nf 5 6 7 8\n").primitive_count(), 1u);
    expect_error([&] { obj(square + "usemtl lamp\nf 5 6 7 8\nf 8 7 6 5\n"); }, 12,
                 "reaches 1.8e+30");
}

TEST(LoadGuards, CoincidentFacesAreRefusedWithBothLines) {
    const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    // Same vertices, same order from another start: refused at the second.
    expect_error([&] { obj(quad + "f 1 2 3 4\nf 3 4 1 2\n"); }, 6,
                 "face coincides with the face of line 5 (same vertices, same side)");
    expect_error([&] { obj(quad + "f 1 2 3\ng x\nf 2 3 1\n"); }, 7, "face of line 5");
    // -0 is the same position as 0; other indices, same positions.
    expect_error([&] { obj(quad + "v -0 0 0\nv 1 -0 0\nv 1 1 0\nf 1 2 3\nf 5 6 7\n"); },
                 9, "face of line 8");
    // The two sides of a thin panel, and a face sharing three of four
    // vertices, are not coincident.
    EXPECT_EQ(obj(quad + "f 1 2 3 4\nf 4 3 2 1\nf 1 2 3\n").primitive_count(), 3u);
    EXPECT_EQ(obj(quad + "v 0 2 0\nf 1 2 3 4\nf 1 2 3 5\n").primitive_count(), 2u);
    // NFF polygons and patches.
    const std::string tri = "p 3\n0 0 0\n1 0 0\n0 1 0\n";
    expect_error([&] { nff(tri + "s 5 5 5 1\n" + tri); }, 6,
                 "polygon coincides with the polygon of line 1");
    EXPECT_EQ(nff(tri + "p 3\n0 0 0\n0 1 0\n1 0 0\n").primitive_count(), 2u);
    // PLY: ASCII by line, binary by face and byte offset.
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
        "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
    expect_error([&] { ply(head + "4 0 1 2 3\n4 2 3 0 1\n"); }, 15,
                 "face 1 coincides with face 0 of line 14");
    std::vector<PlyRow> rows = rich_rows();
    rows[2] = rows[1];  // the second face row repeats the first
    const PlyFile f = make_ply("binary_big_endian", kRichHeader, rows);
    expect_error([&] { ply(f.bytes); }, 0,
                 "face 1 (byte offset " + std::to_string(f.row_offsets[2]) +
                     ") coincides with face 0 (byte offset " +
                     std::to_string(f.row_offsets[1]) + ")");
}

// ---------------------------------------------------------------- dispatch

TEST(LoadScene, DispatchAndFileErrors) {
    expect_error([] { load_scene("scene.xyz"); }, 0, "unknown scene format '.xyz'");
    expect_error([] { load_scene(data_dir() / "does-not-exist.nff"); }, 0,
                 "no such file");
    expect_error([] { load_scene(data_dir()); }, 0, "unknown scene format");
    // Extensions are case-insensitive.
    const fs::path dir = test::binary_dir() / "scene_load_test_data";
    fs::create_directories(dir);
    fs::copy_file(data_dir() / "cube.ply", dir / "CUBE.PLY",
                  fs::copy_options::overwrite_existing);
    EXPECT_EQ(load_scene(dir / "CUBE.PLY").primitive_count(), 6u);
    fs::create_directories(dir / "folder.obj");
    expect_error([&] { load_scene(dir / "folder.obj"); }, 0, "not a regular file");
    EXPECT_EQ(load_scene(dir / "CUBE.PLY").source, (dir / "CUBE.PLY").string());
}

}  // namespace
}  // namespace lcts

// Loading users' scenes: tolerant loading and its report, `mtllib` names with
// blanks, PLY vertex colours, the built-in Cornell box, several files in one
// scene, lights by name and which way faces face the lights.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lcts/scene/emission.h"
#include "lcts/scene/load.h"
#include "lcts/scene/orientation.h"
#include "temp_dir_test.h"
#include "test_util.h"

namespace lcts {
namespace {

namespace fs = std::filesystem;

const LoadOptions kRepair{true};

Scene obj(const std::string& text, const LoadOptions& options = {}) {
    std::istringstream in(text);
    return load_obj(in, "test.obj", fs::path("."), options);
}

double total_area(const Scene& s) {
    double a = 0.0;
    for (std::uint32_t p = 0; p < s.primitive_count(); ++p) {
        if (s.geometry.type(p) == PrimType::Triangle) {
            const Triangle& t = s.geometry.triangle(p);
            a += 0.5 * t.e1.cast<double>().cross(t.e2.cast<double>()).norm();
        } else {
            a += 0.5 * newell_normal(s.geometry.polygon_vertices(p)).norm();
        }
    }
    return a;
}

using TempDir = lcts::test::TempDirTest;

// A 4 m quad with one corner 5 cm off the plane of the other three.
const char* kOffPlane = R"(v 0 0 0
v 4 0 0
v 4 4 0.05
v 0 4 0
f 1 2 3 4
)";

TEST(SceneRepair, NonPlanarFaceIsCutIntoTrianglesOrRefused) {
    EXPECT_THROW(obj(kOffPlane), InputError);
    try {
        obj(kOffPlane);
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 5) << e.what();
        EXPECT_NE(std::string(e.what()).find("not planar"), std::string::npos);
    }
    const Scene s = obj(kOffPlane, kRepair);
    ASSERT_EQ(s.primitive_count(), 2u);
    for (std::uint32_t p = 0; p < 2; ++p) {
        EXPECT_EQ(s.geometry.type(p), PrimType::Triangle);
        EXPECT_EQ(s.prim_line[p], 5u);
    }
    EXPECT_EQ(s.repairs.nonplanar_faces, 1u);
    EXPECT_EQ(s.repairs.degenerate_faces, 0u);
    // The two triangles cover the quad: area close to 16 m².
    EXPECT_NEAR(total_area(s), 16.0, 1e-2);
}

TEST(SceneRepair, LargeNonPlanarFacesStayRefused) {
    // A 300-gon zig-zagging 0.1 off its plane: too many vertices to cut.
    std::string text;
    for (int i = 0; i < 300; ++i) {
        const double a = 2.0 * M_PI * i / 300.0;
        text += "v " + std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) +
                " " + (i % 2 ? "0.1" : "0") + "\n";
    }
    text += "f";
    for (int i = 1; i <= 300; ++i) text += " " + std::to_string(i);
    text += "\n";
    try {
        obj(text, kRepair);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 301);
        EXPECT_NE(std::string(e.what()).find("more than 256 vertices"), std::string::npos)
            << e.what();
    }
}

TEST(SceneRepair, ZeroAreaFacesAreDroppedOrRefused) {
    const std::string text = R"(v 0 0 0
v 1 0 0
v 2 0 0
v 0 1 0
f 1 2 3
f 1 2 4
f 1 1 2
)";
    try {
        obj(text);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 5) << e.what();
        EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos);
    }
    const Scene s = obj(text, kRepair);
    EXPECT_EQ(s.primitive_count(), 1u);
    EXPECT_EQ(s.prim_line[0], 6u);
    EXPECT_EQ(s.repairs.degenerate_faces, 2u);  // collinear, and 2 distinct vertices
    EXPECT_EQ(s.repairs.merged_vertices, 1u);   // `1 1`
}

TEST(SceneRepair, DuplicateVerticesMergeAndDuplicateFacesDrop) {
    const std::string text = R"(v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 0
f 1 2 2 3 4 5
f 2 3 4 1
f 4 3 2 1
)";
    // Strict: the second face repeats the first (same side): refused at its line.
    try {
        obj(text);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 7) << e.what();
        EXPECT_NE(std::string(e.what()).find("line 6"), std::string::npos);
    }
    const Scene s = obj(text, kRepair);
    ASSERT_EQ(s.primitive_count(), 2u);  // the face and its back (opposite order)
    EXPECT_EQ(s.geometry.polygon_vertices(0).size(), 4u);
    EXPECT_EQ(s.repairs.merged_vertices, 2u);  // `2 2`, and 5 == 1 closing the loop
    EXPECT_EQ(s.repairs.duplicate_faces, 1u);
    EXPECT_EQ(s.prim_line[1], 8u);
}

TEST(SceneRepair, NffAndPlyRepairToo) {
    const std::string nff = "p 4\n0 0 0\n4 0 0\n4 4 0.05\n0 4 0\np 3\n0 0 0\n1 0 0\n2 0 0\n";
    std::istringstream strict_in(nff);
    EXPECT_THROW(load_nff(strict_in, "t.nff"), InputError);
    std::istringstream in(nff);
    const Scene n = load_nff(in, "t.nff", kRepair);
    EXPECT_EQ(n.primitive_count(), 2u);
    EXPECT_EQ(n.repairs.nonplanar_faces, 1u);
    EXPECT_EQ(n.repairs.degenerate_faces, 1u);

    const std::string ply = R"(ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 3
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
1 1 0
0 1 0
3 0 1 2
3 0 0 1
3 0 1 2
)";
    std::istringstream strict_ply(ply);
    try {
        load_ply(strict_ply, "t.ply");
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 15) << e.what();
    }
    std::istringstream ply_in(ply);
    const Scene p = load_ply(ply_in, "t.ply", kRepair);
    EXPECT_EQ(p.primitive_count(), 1u);
    EXPECT_EQ(p.repairs.degenerate_faces, 1u);
    EXPECT_EQ(p.repairs.duplicate_faces, 1u);
    EXPECT_EQ(p.repairs.merged_vertices, 1u);
}

TEST_F(TempDir, MtllibNamesWithBlanks) {
    write("my room.mtl", "newmtl wall\nKd 0.5 0.5 0.5\n");
    write("a.mtl", "newmtl a\nKd 0.1 0.1 0.1\n");
    write("b.mtl", "newmtl b\nKe 1 1 1\n");
    const std::string faces = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    {
        std::istringstream in("mtllib my room.mtl\n" + faces + "usemtl wall\nf 1 2 3\n");
        const Scene s = load_obj(in, "x.obj", dir());
        ASSERT_EQ(s.materials.size(), 1u);
        EXPECT_EQ(s.materials[0].name, "wall");
        EXPECT_FLOAT_EQ(s.materials[0].reflectance.x(), 0.5f);
    }
    {  // Several libraries on one line still work.
        std::istringstream in("mtllib a.mtl b.mtl\n" + faces + "usemtl b\nf 1 2 3\n");
        const Scene s = load_obj(in, "x.obj", dir());
        EXPECT_EQ(s.materials.size(), 2u);
        EXPECT_FLOAT_EQ(s.material_of(0).emission.x(), 1.0f);
    }
    {  // A missing library is named, at its line.
        std::istringstream in("\nmtllib my hall.mtl\n");
        try {
            load_obj(in, "x.obj", dir());
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_EQ(e.line(), 2);
            EXPECT_NE(std::string(e.what()).find("'my hall.mtl'"), std::string::npos)
                << e.what();
        }
    }
}

TEST(SceneRepair, PlyVertexColoursBecomeReflectance) {
    const std::string ply = R"(ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
property uchar red
property uchar green
property uchar blue
element face 2
property list uchar int vertex_indices
end_header
0 0 0 255 0 0
1 0 0 255 0 0
1 1 0 0 0 255
0 1 0 255 0 0
3 0 1 3
3 1 2 3
)";
    std::istringstream in(ply);
    const Scene s = load_ply(in, "c.ply");
    ASSERT_EQ(s.primitive_count(), 2u);
    const Material& a = s.material_of(0);
    const Material& b = s.material_of(1);
    // Full red reflects at most kMaxColourReflectance.
    EXPECT_EQ(a.color, Vec3(1, 0, 0));
    EXPECT_EQ(a.reflectance, Vec3(lcts::kMaxColourReflectance, 0, 0));
    // Mean of red, blue, red, to 1/255.
    EXPECT_NEAR(b.reflectance.x(), 170.0f / 255.0f, 1e-6f);
    EXPECT_NEAR(b.reflectance.z(), 85.0f / 255.0f, 1e-6f);
    EXPECT_EQ(b.color, b.reflectance);
}

TEST(SceneRepair, BuiltinCornellBoxIsTheSceneFiles) {
    const Scene files = load_scene(test::source_dir() / "scenes" / "cornell-box.obj");
    const Scene built = builtin_cornell_box();
    EXPECT_EQ(built.source, "cornell-box");
    ASSERT_EQ(built.primitive_count(), files.primitive_count());
    for (std::uint32_t p = 0; p < files.primitive_count(); ++p) {
        ASSERT_EQ(built.geometry.type(p), files.geometry.type(p)) << p;
        if (files.geometry.type(p) == PrimType::Triangle) {
            const Triangle &a = built.geometry.triangle(p), &b = files.geometry.triangle(p);
            EXPECT_EQ(a.v0, b.v0);
            EXPECT_EQ(a.e1, b.e1);
            EXPECT_EQ(a.e2, b.e2);
        } else {
            const auto a = built.geometry.polygon_vertices(p);
            const auto b = files.geometry.polygon_vertices(p);
            ASSERT_EQ(a.size(), b.size());
            for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
        }
    }
    EXPECT_EQ(built.prim_material, files.prim_material);
    EXPECT_EQ(built.prim_line, files.prim_line);
    EXPECT_EQ(built.prim_object, files.prim_object);
    EXPECT_EQ(built.object_names, files.object_names);
    ASSERT_EQ(built.materials.size(), files.materials.size());
    for (std::size_t m = 0; m < files.materials.size(); ++m) {
        EXPECT_EQ(built.materials[m].name, files.materials[m].name);
        EXPECT_EQ(built.materials[m].color, files.materials[m].color);
        EXPECT_EQ(built.materials[m].reflectance, files.materials[m].reflectance);
        EXPECT_EQ(built.materials[m].emission, files.materials[m].emission);
    }
    ASSERT_TRUE(built.camera && files.camera);
    EXPECT_EQ(built.camera->from, files.camera->from);
    EXPECT_EQ(built.camera->angle, files.camera->angle);
}

TEST_F(TempDir, SeveralFilesLoadIntoOneSceneWithPrefixedNames) {
    write("a.mtl", "newmtl wall\nKd 0.5 0.5 0.5\n");
    const fs::path a = write("a.obj",
                             "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\no box\nusemtl "
                             "wall\nf 1 2 3\n");
    const fs::path b = write("b.ply", R"(ply
format ascii 1.0
element vertex 3
property float x
property float y
property float z
element face 1
property list uchar int vertex_indices
end_header
0 0 1
1 0 1
0 1 1
3 0 1 2
)");
    const Scene s = load_scenes({a, b});
    ASSERT_EQ(s.primitive_count(), 2u);
    EXPECT_EQ(s.material_of(0).name, "a:wall");
    EXPECT_EQ(s.material_of(1).name, "b:default");
    EXPECT_EQ(s.object_names, std::vector<std::string>{"a:box"});
    ASSERT_EQ(s.prim_object.size(), 2u);
    EXPECT_EQ(s.prim_object[1], kNoName);
    EXPECT_EQ(s.source_of(0), a.string());
    EXPECT_EQ(s.source_of(1), b.string());
    EXPECT_EQ(s.source, a.string() + " + " + b.string());
    // One file is exactly load_scene.
    const Scene one = load_scenes({a});
    EXPECT_EQ(one.material_of(0).name, "wall");
    EXPECT_TRUE(one.files.empty());

    // Lights by name: the bare name matches after the file prefix.
    Scene lit = s;
    EXPECT_EQ(set_emission(lit, "default", Vec3(1, 2, 3)), 1);
    EXPECT_EQ(lit.material_of(1).emission, Vec3(1, 2, 3));
    EXPECT_EQ(lit.material_of(0).emission, Vec3::Zero());
    EXPECT_EQ(set_emission(lit, "box", Vec3::Constant(5)), 1);
    EXPECT_EQ(lit.material_of(0).emission, Vec3::Constant(5));
    EXPECT_EQ(lit.material_of(0).name, "a:wall@box");
    EXPECT_EQ(s.materials.size() + 1, lit.materials.size());
    EXPECT_EQ(set_emission(lit, "lamp", Vec3::Ones()), 0);
}

TEST(SceneOrientation, InvertedBoxFacesAwayFromItsLight) {
    // A unit cube with outward normals (counter-clockwise seen from outside)
    // and a light quad inside facing down.
    std::string text = R"(v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 4 8 7 3
f 1 5 8 4
f 2 3 7 6
)";
    text += "v 0.4 0.9 0.4\nv 0.6 0.9 0.4\nv 0.6 0.9 0.6\nv 0.4 0.9 0.6\nf 9 10 11 12\n";
    Scene s = obj(text);
    // Only the light quad emits: give it its own material.
    s.materials.push_back(s.materials[0]);
    s.materials.back().emission = Vec3::Ones();
    s.prim_material[6] = 1;
    const std::vector<Facing> f = facing_lights(s);
    for (int p = 0; p < 6; ++p) EXPECT_EQ(f[static_cast<std::size_t>(p)], Facing::Away) << p;
    EXPECT_EQ(f[6], Facing::Light);
    // The Cornell box: the walls and the floor face its light, the ceiling
    // lies in its plane, and only faces of the blocks turn away from it.
    const Scene box = builtin_cornell_box();
    const std::vector<Facing> g = facing_lights(box);
    auto group = [&](std::uint32_t p) { return box.group_names[box.prim_group[p]]; };
    for (std::uint32_t p = 0; p < box.primitive_count(); ++p) {
        const std::string name = group(p);
        if (name == "floor" || name == "back_wall" || name == "red_wall" ||
            name == "green_wall") {
            EXPECT_EQ(g[p], Facing::Towards) << name;
        } else if (name == "ceiling") {
            EXPECT_EQ(g[p], Facing::Neither) << name;
        } else if (name == "light") {
            EXPECT_EQ(g[p], Facing::Light) << name;
        } else if (g[p] == Facing::Away) {
            EXPECT_TRUE(name == "short_block" || name == "tall_block") << name;
        }
    }
}

}  // namespace
}  // namespace lcts

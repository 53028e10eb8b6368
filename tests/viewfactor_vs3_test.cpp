// View3D .vs3 input: a unit cube enclosure and malformed files (file:line).
#include <gtest/gtest.h>

#include <sstream>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/error.h"
#include "lcts/viewfactor/polygon_form_factor.h"
#include "lcts/viewfactor/viewfactors.h"
#include "lcts/viewfactor/vs3.h"
#include "viewfactor_closed_forms.h"

namespace {

// The corners of the unit cube.
const std::string kCubeVertices = R"(V 1 0 0 0
V 2 1 0 0
V 3 1 1 0
V 4 0 1 0
V 5 0 0 1
V 6 1 0 1
V 7 1 1 1
V 8 0 1 1
)";

// Unit cube, surfaces counter-clockwise seen from inside; the top is made of
// two triangles combined into one surface; an obstruction-only sliver sits
// outside.
const std::string kCube = R"(T unit cube
C encl=1 list=0 eps=1.0e-4 maxU=8 maxO=8 minO=0 emit=1
F 3
! vertices
)" + kCubeVertices + R"(V 9 5 5 5
V 10 6 5 5
V 11 6 6 5
! surfaces: n v1 v2 v3 v4 base cmb emit name
S 1 1 2 3 4 0 0 0.9 floor
S 2 5 8 7 0 0 0 0.8 ceiling
S 3 5 7 6 0 0 2 0.8 ceiling_b
S 4 1 5 6 2 0 0 0.9 south
S 5 4 3 7 8 0 0 0.9 north
S 6 1 4 8 5 0 0 0.9 west
S 7 2 6 7 3 0 0 0.9 east
O 8 9 10 11 0 0 0 0.9 outside
End of data
)";

lcts::Vs3File parse(const std::string& text) {
    std::istringstream in(text);
    return lcts::load_vs3(in, "cube.vs3");
}

TEST(Vs3, UnitCube) {
    const lcts::Vs3File f = parse(kCube);
    EXPECT_EQ(f.title, "unit cube");
    EXPECT_TRUE(f.control.enclosure);
    EXPECT_TRUE(f.control.emit);
    EXPECT_DOUBLE_EQ(f.control.eps, 1e-4);
    EXPECT_EQ(f.control.maxu, 8);
    EXPECT_EQ(f.scene.primitive_count(), 8u);
    ASSERT_EQ(f.surfaces.surfaces.size(), 6u);
    EXPECT_EQ(f.surfaces.surfaces[1].name, "ceiling");
    EXPECT_EQ(f.surfaces.surfaces[1].pieces.size(), 2u);
    EXPECT_NEAR(f.surfaces.surfaces[1].area, 1.0, 1e-6);
    EXPECT_DOUBLE_EQ(f.surfaces.surfaces[1].emissivity, 0.8);

    const lcts::KdTree tree(f.scene.geometry, lcts::KdBuildParams::standard());
    lcts::ViewFactorMatrix m =
        lcts::compute_view_factors(f.surfaces, f.scene.geometry, &tree, {});
    EXPECT_NEAR(m.f(0, 1), lcts::test::parallel_rectangles(1, 1, 1), 1e-9);
    EXPECT_NEAR(m.f(0, 2), lcts::test::perpendicular_rectangles(1, 1, 1), 1e-9);
    EXPECT_NEAR(m.f(1, 0), lcts::test::parallel_rectangles(1, 1, 1), 1e-9);
    const lcts::ViewFactorReport r =
        lcts::enforce_view_factors(m, lcts::Enforcement::Closure);
    EXPECT_LT(r.max_row_sum_error_before, 1e-9);
    EXPECT_LT(r.max_row_sum_error_after, 1e-12);
}

// The error message for `text` (which must fail), as "file:line: message".
std::string error_of(const std::string& text) {
    try {
        parse(text);
    } catch (const lcts::InputError& e) {
        return e.what();
    }
    return "no error";
}

TEST(Vs3, ErrorsNameFileAndLine) {
    const std::string head = "T t\nC encl=0\nF 3\nV 1 0 0 0\nV 2 1 0 0\nV 3 1 1 0\n";
    EXPECT_EQ(error_of(head + "S 1 1 2 9 0 0 0 0.9 a\n"),
              "cube.vs3:7: vertex 9 is not defined");
    EXPECT_EQ(error_of(head + "S 2 1 2 3 0 0 0 0.9 a\n"),
              "cube.vs3:7: surface number 2 out of order (expected 1)");
    EXPECT_EQ(error_of(head + "S 1 1 2 3 0 0 0 1.5 a\n"),
              "cube.vs3:7: emittance must lie in (0, 1]");
    EXPECT_EQ(error_of(head + "S 1 1 2 3 0 0 0 nan a\n"),
              "cube.vs3:7: non-finite emittance 'nan'");
    EXPECT_EQ(error_of(head + "S 1 1 2 3 0 1 0 0.9 a\n"),
              "cube.vs3:7: base must be 0 or a lower-numbered surface");
    EXPECT_EQ(error_of(head + "S 1 1 2 3 0 0 1 0.9 a\n"),
              "cube.vs3:7: cmb must be 0 or a lower-numbered surface");
    EXPECT_EQ(error_of(head + "S 1 1 2 3\n"),
              "cube.vs3:7: surface needs: n v1 v2 v3 v4 base cmb emit [name]");
    EXPECT_EQ(error_of(head + "M 1 1 2 3 0 0 0 0.9 a\n"),
              "cube.vs3:7: a mask or null surface needs a base surface");
    EXPECT_EQ(error_of(head + "X 1\n"), "cube.vs3:7: unknown View3D record 'X'");
    EXPECT_EQ(error_of(head + "S 1 1 2 1 0 0 0 0.9 a\n").substr(0, 11), "cube.vs3:7:");
    EXPECT_EQ(error_of("T t\nC encl=2\n"), "cube.vs3:2: encl must be 0 or 1");
    EXPECT_EQ(error_of("T t\nC foo=1\n"), "cube.vs3:2: unknown control key 'foo'");
    EXPECT_EQ(error_of("T t\nF 2\n"), "cube.vs3:2: 2-D geometry (F 2) is not supported");
    EXPECT_EQ(error_of("T t\nV 1 0 0 0\n"), "cube.vs3:2: 'V' before 'F 3'");
    EXPECT_EQ(error_of("T t\nF 3\nV 2 0 0 0\n"),
              "cube.vs3:3: vertex number 2 out of order (expected 1)");
    EXPECT_EQ(error_of("T t\nF 3\n"), "cube.vs3: no surfaces");
    EXPECT_EQ(error_of("T t\n"), "cube.vs3: missing 'F 3' geometry line");
    // A concave quad is rejected; records after End of data are ignored.
    EXPECT_EQ(error_of("F 3\nV 1 0 0 0\nV 2 2 0 0\nV 3 0.5 0.5 0\nV 4 0 2 0\n"
                       "S 1 1 2 3 4 0 0 0.9 a\n"),
              "cube.vs3:6: surface 1 is not convex");
    EXPECT_NO_THROW(parse(head + "S 1 1 2 3 0 0 0 0.9 a\nEnd of data\ngarbage here\n"));
}

// Embedded surfaces: a unit square base (S 1) and squares that break a rule.
TEST(Vs3, EmbeddedSurfaceErrorsNameFileAndLine) {
    const std::string head =
        "F 3\nV 1 0 0 0\nV 2 1 0 0\nV 3 1 1 0\nV 4 0 1 0\n"
        "V 5 0.2 0.2 0\nV 6 0.4 0.2 0\nV 7 0.4 0.4 0\nV 8 0.2 0.4 0\n"
        "V 9 0.3 0.3 0\nV 10 0.5 0.3 0\nV 11 0.5 0.5 0\nV 12 0.3 0.5 0\n"
        "V 13 0.9 0.9 0\nV 14 1.1 0.9 0\nV 15 1.1 1.1 0\nV 16 0.9 1.1 0\n"
        "V 17 0.2 0.4 0.1\nV 18 0.4 0.4 0.1\n"
        "S 1 1 2 3 4 0 0 0.9 base\n";
    EXPECT_EQ(error_of(head + "S 2 13 14 15 16 1 0 0.9 out\n"),
              "cube.vs3:21: a subsurface must lie inside its base");
    EXPECT_EQ(error_of(head + "S 2 5 6 18 17 1 0 0.9 tilted\n"),
              "cube.vs3:21: a subsurface must lie in the plane of its base");
    EXPECT_EQ(error_of(head + "S 2 8 7 6 5 1 0 0.9 back\n"),
              "cube.vs3:21: a subsurface must face the same way as its base");
    EXPECT_EQ(error_of(head + "M 2 5 6 7 8 1 0 0.9 mask\n"),
              "cube.vs3:21: a mask or null surface must face its base (opposite normals)");
    EXPECT_EQ(error_of(head + "N 2 8 7 6 5 1 0 0.9 hole\nS 3 9 10 11 12 2 0 0.9 a\n"),
              "cube.vs3:22: the base of a surface cannot be a mask or null surface");
    EXPECT_EQ(error_of(head + "S 2 5 6 7 8 1 0 0.9 a\nS 3 9 10 11 12 1 0 0.9 b\n"),
              "cube.vs3:20: the surfaces embedded in surface 1 overlap");
    EXPECT_EQ(error_of(head + "O 2 5 6 7 8 0 0 0.9 o\nN 3 8 7 6 5 2 0 0.9 hole\n"),
              "cube.vs3:22: a mask or null surface needs an S surface as its base");
}

// A unit cube with a window in the floor under a skylight of the same size,
// and a mask on the north wall: with nothing in the cube every F is exact, the
// window sees the skylight as directly opposed squares, and the mask sees only
// its base.
const std::string kEmbedded = R"(T embedded surfaces
C encl=1
F 3
)" + kCubeVertices + R"(V 9 0.25 0.25 0
V 10 0.75 0.25 0
V 11 0.75 0.75 0
V 12 0.25 0.75 0
V 13 0.25 0.25 1
V 14 0.75 0.25 1
V 15 0.75 0.75 1
V 16 0.25 0.75 1
V 17 0.4 1 0.4
V 18 0.4 1 0.6
V 19 0.6 1 0.6
V 20 0.6 1 0.4
S 1 1 2 3 4 0 0 0.9 floor
S 2 9 10 11 12 1 0 0.9 window
S 3 5 8 7 6 0 0 0.9 ceiling
S 4 13 16 15 14 3 0 0.9 skylight
S 5 1 5 6 2 0 0 0.9 south
S 6 4 3 7 8 0 0 0.9 north
M 7 17 18 19 20 6 0 0.9 mask
S 8 1 4 8 5 0 0 0.9 west
S 9 2 6 7 3 0 0 0.9 east
End of data
)";

TEST(Vs3, SubsurfacesAndMasksAreCutFromTheirBase) {
    const lcts::Vs3File f = parse(kEmbedded);
    const lcts::SurfaceSet& set = f.surfaces;
    ASSERT_EQ(set.surfaces.size(), 9u);
    EXPECT_EQ(set.surfaces[1].name, "window");
    EXPECT_NEAR(set.surfaces[0].area, 0.75, 1e-6);  // floor less the window
    EXPECT_NEAR(set.surfaces[1].area, 0.25, 1e-6);
    EXPECT_NEAR(set.surfaces[5].area, 1.0, 1e-6);  // north keeps the masked area
    EXPECT_NEAR(set.surfaces[6].area, 0.04, 1e-6);
    EXPECT_GT(set.surfaces[0].pieces.size(), 1u);

    const lcts::KdTree tree(f.scene.geometry, lcts::KdBuildParams::standard());
    lcts::ViewFactorMatrix m = lcts::compute_view_factors(set, f.scene.geometry, &tree, {});
    EXPECT_NEAR(m.f(1, 3), lcts::test::parallel_rectangles(0.5, 0.5, 1), 1e-9);
    EXPECT_EQ(m.f(1, 0), 0.0);
    EXPECT_NEAR(m.f(6, 5), 1.0, 1e-12);
    EXPECT_NEAR(m.f(5, 6), 0.04, 1e-7);  // float vertices
    const lcts::ViewFactorReport r =
        lcts::enforce_view_factors(m, lcts::Enforcement::Reciprocity);
    // The mask's back faces the room and is no surface (as in View3D): what
    // the other surfaces send to the masked area is lost from their rows.
    const std::vector<lcts::Vec3d> masked = {
        {0.4, 1, 0.4}, {0.6, 1, 0.4}, {0.6, 1, 0.6}, {0.4, 1, 0.6}};
    for (std::size_t i = 0; i < m.size(); ++i) {
        double lost = 0.0;
        for (const std::uint32_t p : set.surfaces[i].pieces) {
            std::vector<lcts::Vec3d> piece;
            for (const lcts::Vec3& v : set.pieces[p].vertices) piece.push_back(v.cast<double>());
            lost += lcts::polygon_exchange_area(piece, masked);
        }
        EXPECT_NEAR(r.row_sum_before[i], 1.0 - lost / m.area[i], 1e-7)
            << set.surfaces[i].name;
    }
    EXPECT_LT(r.max_reciprocity_error_before, 1e-8);
}

// A null surface cuts a hole: the base loses its area, light leaves through it.
TEST(Vs3, NullSurfacesCutHoles) {
    std::string text = kEmbedded;
    const std::string mask = "M 7 17 18 19 20 6 0 0.9 mask";
    text.replace(text.find(mask), mask.size(), "N 7 17 18 19 20 6 0 0.9 hole");
    const lcts::Vs3File f = parse(text);
    const lcts::SurfaceSet& set = f.surfaces;
    ASSERT_EQ(set.surfaces.size(), 8u);
    EXPECT_NEAR(set.surfaces[5].area, 0.96, 1e-6);
    EXPECT_TRUE(set.contacts.empty());
    const lcts::KdTree tree(f.scene.geometry, lcts::KdBuildParams::standard());
    lcts::ViewFactorMatrix m = lcts::compute_view_factors(set, f.scene.geometry, &tree, {});
    const std::vector<lcts::Vec3d> hole = {  // facing into the room
        {0.4, 1, 0.4}, {0.6, 1, 0.4}, {0.6, 1, 0.6}, {0.4, 1, 0.6}};
    const std::vector<lcts::Vec3d> floor = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    double floor_row = 0.0;
    for (std::size_t j = 0; j < m.size(); ++j) floor_row += m.f(0, j) * 0.75 + m.f(1, j) * 0.25;
    // The whole floor (floor and window rows) misses what leaves through the hole.
    EXPECT_NEAR(floor_row, 1.0 - lcts::polygon_exchange_area(floor, hole), 1e-8);
}

}  // namespace

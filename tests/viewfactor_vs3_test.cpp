// View3D .vs3 input: a unit cube enclosure and malformed files (file:line).
#include <gtest/gtest.h>

#include <sstream>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/error.h"
#include "lcts/viewfactor/viewfactors.h"
#include "lcts/viewfactor/vs3.h"
#include "viewfactor_closed_forms.h"

namespace {

// Unit cube, surfaces counter-clockwise seen from inside; the top is made of
// two triangles combined into one surface; an obstruction-only sliver sits
// outside.
const char* kCube = R"(T unit cube
C encl=1 list=0 eps=1.0e-4 maxU=8 maxO=8 minO=0 emit=1
F 3
! vertices
V 1 0 0 0
V 2 1 0 0
V 3 1 1 0
V 4 0 1 0
V 5 0 0 1
V 6 1 0 1
V 7 1 1 1
V 8 0 1 1
V 9 5 5 5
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
              "cube.vs3:7: subsurfaces (base != 0) are not supported");
    EXPECT_EQ(error_of(head + "S 1 1 2 3 0 0 1 0.9 a\n"),
              "cube.vs3:7: cmb must be 0 or a lower-numbered surface");
    EXPECT_EQ(error_of(head + "S 1 1 2 3\n"),
              "cube.vs3:7: surface needs: n v1 v2 v3 v4 base cmb emit [name]");
    EXPECT_EQ(error_of(head + "M 1 1 2 3 0 0 0 0.9 a\n"),
              "cube.vs3:7: subsurfaces ('M') are not supported");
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

}  // namespace

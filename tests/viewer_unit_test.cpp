// radiosity-view's parts without the executable: the shaft hull against
// closed forms; the links a picked leaf shows (its own and its ancestors')
// against the solver's hierarchy; tone mapping and the automatic exposure;
// camera parsing; reading solutions and links files, good and bad.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkActor.h>
#include <vtkMapper.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>

#include "lcts/util/memory.h"
#include "lcts/util/numbers.h"
#include "viewer/camera.h"
#include "viewer/convex_hull.h"
#include "viewer/input.h"
#include "viewer/link_selection.h"
#include "viewer/options.h"
#include "viewer/oracle_detail.h"
#include "viewer/tone_map.h"
#include "viewer_test_util.h"

using lcts::view::convex_hull;
using lcts::view::HullFace;
using namespace viewer_test;

namespace {

// ---------------------------------------------------------------- hull ---

Point3 sub(const Point3& a, const Point3& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const Point3& a, const Point3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Point3 cross(const Point3& a, const Point3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]};
}

/// Volume enclosed by the faces (divergence theorem, fan per face).
double hull_volume(const std::vector<Point3>& p, const std::vector<HullFace>& faces) {
    double v = 0.0;
    for (const HullFace& f : faces)
        for (std::size_t i = 1; i + 1 < f.vertices.size(); ++i)
            v += dot(p[f.vertices[0]], cross(p[f.vertices[i]], p[f.vertices[i + 1]])) /
                 6.0;
    return v;
}

/// Every point on the inner side of every face; every face's winding agrees
/// with its normal; V − E + F = 2.
void expect_valid_hull(const std::vector<Point3>& p, const std::vector<HullFace>& faces,
                       double eps) {
    std::size_t edges = 0;
    std::vector<bool> used(p.size(), false);
    for (const HullFace& f : faces) {
        ASSERT_GE(f.vertices.size(), 3u);
        edges += f.vertices.size();
        const double d = dot(f.normal, p[f.vertices[0]]);
        for (const Point3& q : p) EXPECT_LE(dot(f.normal, q) - d, eps);
        const Point3 n = cross(sub(p[f.vertices[1]], p[f.vertices[0]]),
                               sub(p[f.vertices[2]], p[f.vertices[0]]));
        EXPECT_GT(dot(n, f.normal), 0.0);
        for (const int v : f.vertices) used[v] = true;
    }
    std::size_t vertices = 0;
    for (const bool u : used) vertices += u;
    EXPECT_EQ(static_cast<long>(vertices) - static_cast<long>(edges / 2) +
                  static_cast<long>(faces.size()),
              2);
}

TEST(ConvexHull, CubeCornersGiveSixQuads) {
    std::vector<Point3> p;
    for (int i = 0; i < 8; ++i)
        p.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
    const auto faces = convex_hull(p);
    ASSERT_EQ(faces.size(), 6u);
    for (const HullFace& f : faces) EXPECT_EQ(f.vertices.size(), 4u);
    expect_valid_hull(p, faces, 1e-12);
    EXPECT_NEAR(hull_volume(p, faces), 1.0, 1e-12);
}

// The hull of a convex polygon P and its translate P + t is an oblique prism
// of volume area(P)·|t·n| with n + 2 faces — the shaft between two parallel
// equal elements.
TEST(ConvexHull, TranslatedPolygonIsPrism) {
    for (unsigned seed = 1; seed <= 300; ++seed) {
        SCOPED_TRACE("seed " + std::to_string(seed));
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        const int n = 3 + static_cast<int>(seed % 5);
        Point3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
        Point3 nrm = cross(a, b);
        const double nl = std::sqrt(dot(nrm, nrm));
        if (nl < 0.05) continue;
        nrm = {nrm[0] / nl, nrm[1] / nl, nrm[2] / nl};
        const double al = std::sqrt(dot(a, a));
        const Point3 e{a[0] / al, a[1] / al, a[2] / al}, f = cross(nrm, e);
        const double r = 0.2 + std::abs(u(rng)) * 100.0, phase = u(rng);
        const Point3 c{u(rng) * 500, u(rng) * 500, u(rng) * 500};
        Point3 t{u(rng) * 300, u(rng) * 300, u(rng) * 300};
        if (std::abs(dot(t, nrm)) < 1.0) continue;
        std::vector<Point3> p;
        for (int s = 0; s < 2; ++s)
            for (int i = 0; i < n; ++i) {
                const double ang = phase + 2.0 * M_PI * i / n;
                Point3 q;
                for (int k = 0; k < 3; ++k)
                    q[k] = c[k] + r * (std::cos(ang) * e[k] + std::sin(ang) * f[k]) +
                           s * t[k];
                p.push_back(q);
            }
        const auto faces = convex_hull(p);
        EXPECT_EQ(faces.size(), static_cast<std::size_t>(n + 2));
        const double area = 0.5 * n * r * r * std::sin(2.0 * M_PI / n);
        const double expected = area * std::abs(dot(t, nrm));
        EXPECT_NEAR(hull_volume(p, faces), expected, 1e-9 * expected + 1e-6);
        expect_valid_hull(p, faces, 1e-6);
    }
}

TEST(ConvexHull, DegenerateInput) {
    // Coplanar: one face, the 2D hull (the inner point is dropped)
    const std::vector<Point3> flat = {
        {0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 1, 0}};
    const auto faces = convex_hull(flat);
    ASSERT_EQ(faces.size(), 1u);
    EXPECT_EQ(faces[0].vertices.size(), 4u);
    EXPECT_NEAR(std::abs(faces[0].normal[2]), 1.0, 1e-12);
    // Collinear, coincident, too few
    EXPECT_TRUE(convex_hull({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}).empty());
    EXPECT_TRUE(convex_hull({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}).empty());
    EXPECT_TRUE(convex_hull({{0, 0, 0}, {1, 0, 0}}).empty());
}

// ------------------------------------------------------ link selection ---

constexpr auto npos = std::string::npos;

TEST(LinkSelection, HierarchyProblems) {
    using lcts::view::hierarchy_problem;
    EXPECT_EQ(hierarchy_problem({}), "");
    EXPECT_EQ(hierarchy_problem({-1, 0, 0, 1, 1, -1, 5}), "");
    EXPECT_NE(hierarchy_problem({-1, 7}).find("element 1 has parent 7"), npos);
    EXPECT_NE(hierarchy_problem({-1, -2}).find("element 1 has parent -2"), npos);
    EXPECT_NE(hierarchy_problem({0}).find("element 0 is its own ancestor"), npos);
    EXPECT_NE(hierarchy_problem({-1, 2, 3, 1, 0}).find("is its own ancestor"), npos);
}

// Root 0 → 1 → 2 (the leaf picked), 3 a sibling of 2; 4–7 other roots.
TEST(LinkSelection, OwnLinksAndTheAncestorsReceivedOnes) {
    // Links (source → receiver): 0: 5 → 2 and 1: 2 → 4 the leaf's own; 2:
    // 5 → 1 the parent's; 3: 6 → 0, 4: 7 → 0 the root's; 5: 2 → 1 received
    // by the parent from the leaf itself (own, not repeated); 6: 5 → 3 the
    // sibling's and 7: 1 → 5 sent by the parent (neither light the leaf)
    const LinkIndex index({5, 2, 5, 6, 7, 2, 5, 1}, {2, 4, 1, 0, 0, 1, 3, 5},
                          {-1, 0, 1, 1, -1, -1, -1, -1});
    ASSERT_TRUE(index.has_hierarchy());
    const LinkSelection s = index.select(2);
    EXPECT_EQ(s.own, (std::vector<std::size_t>{0, 1, 5}));
    ASSERT_EQ(s.ancestors.size(), 2u);
    EXPECT_EQ(s.ancestors[0], (std::vector<std::size_t>{2}));     // the parent
    EXPECT_EQ(s.ancestors[1], (std::vector<std::size_t>{3, 4}));  // the root
    EXPECT_EQ(describe(s, true), "6 links: 3 own, 3 from 2 ancestors (level 0: 2, 1: 1)");
    EXPECT_EQ(describe(s, false), "3 own links (l adds 3 from 2 ancestors)");
    EXPECT_EQ(describe(index.select(0), true), "2 links: 2 own, no ancestors (a patch)");
    EXPECT_TRUE(index.select(99).own.empty());
    EXPECT_TRUE(index.select(99).ancestors.empty());
    // Without a hierarchy: the own links only, and the text says why
    const LinkIndex flat({5, 2, 5}, {2, 4, 1}, {});
    const LinkSelection f = flat.select(2);
    EXPECT_EQ(f.own, (std::vector<std::size_t>{0, 1}));
    EXPECT_TRUE(f.ancestors.empty());
    EXPECT_NE(describe(f, true).find("no element_parent"), npos) << describe(f, true);
}

/// From the solution itself: the links (as links-file cells, in
/// write_links_vtp's order: by receiver, then the receiver's list) that
/// `element` receives or sends (`own`), and that its ancestors receive.
struct ExpectedLinks {
    std::vector<std::size_t> own, all;
    std::size_t ancestors = 0;
};

ExpectedLinks expected_links(const radiosity::Solution& sol, std::uint32_t element) {
    std::vector<std::uint32_t> chain;  // the element and its ancestors
    for (std::int64_t e = element; e >= 0; e = sol.elements[e].parent)
        chain.push_back(static_cast<std::uint32_t>(e));
    ExpectedLinks out;
    out.ancestors = chain.size() - 1;
    std::size_t cell = 0;
    for (std::uint32_t r = 0; r < sol.links.size(); ++r)
        for (const radiosity::Link& link : sol.links[r]) {
            const bool own = r == element || link.source == element;
            const bool inherited =
                std::find(chain.begin(), chain.end(), r) != chain.end();
            if (own) out.own.push_back(cell);
            if (own || inherited) out.all.push_back(cell);
            ++cell;
        }
    return out;
}

/// Own and ancestors' links together, ascending.
std::vector<std::size_t> all_links(const LinkSelection& s) {
    std::vector<std::size_t> all = s.own;
    for (const auto& a : s.ancestors) all.insert(all.end(), a.begin(), a.end());
    std::sort(all.begin(), all.end());
    return all;
}

// Every leaf of the solved Cornell box: the viewer's selection from the links
// file is exactly what the solver's hierarchy and links say.
TEST(LinkSelection, EveryLeafOfASolvedSceneGetsItsAncestorsLinks) {
    const SolvedCornell& c = solved_cornell();
    const LinkIndex index = index_of_file(c.links);
    ASSERT_TRUE(index.has_hierarchy());
    std::size_t own = 0, inherited = 0, leaves = 0;
    for (const std::uint32_t leaf : c.sol.leaves()) {
        SCOPED_TRACE("leaf " + std::to_string(leaf));
        const LinkSelection s = index.select(leaf);
        const ExpectedLinks e = expected_links(c.sol, leaf);
        EXPECT_EQ(s.own, e.own);
        EXPECT_EQ(all_links(s), e.all);
        EXPECT_EQ(s.ancestors.size(), e.ancestors);
        EXPECT_EQ(s.ancestors.size(), c.sol.elements[leaf].level);
        own += s.own.size();
        inherited += s.ancestor_links();
        ++leaves;
    }
    EXPECT_GT(leaves, 100u);
    EXPECT_GT(inherited, own / 4) << "the ancestors deliver almost nothing?";
}

// ------------------------------------------------------------ tone map ---

TEST(ToneMap, BytesOfLinearValues) {
    using lcts::view::tone_map;
    using lcts::view::ToneMap;
    const double half[3] = {0.5, 0.25, 2.0};
    EXPECT_EQ(tone_map(half, ToneMap{1.0, 1.0}),
              (std::array<unsigned char, 3>{128, 64, 255}));
    // Exposure scales before the gamma: (2 · 0.25)^(1/2) = 0.7071
    const double quarter[3] = {0.25, 0.0, -1.0};
    EXPECT_EQ(tone_map(quarter, ToneMap{2.0, 2.0}),
              (std::array<unsigned char, 3>{180, 0, 0}));
    // A non-finite component shows as magenta
    const double bad[3] = {0.5, std::nan(""), 0.5};
    EXPECT_EQ(tone_map(bad, ToneMap{}), (std::array<unsigned char, 3>{255, 0, 255}));
    const double inf[3] = {0.5, 0.5, HUGE_VAL};
    EXPECT_EQ(tone_map(inf, ToneMap{}), (std::array<unsigned char, 3>{255, 0, 255}));
}

/// Three axis-aligned squares in z = 0 of the given sides, grey radiosity
/// `value[i]`, the last one emitting when `emitter`.
vtkSmartPointer<vtkPolyData> squares(const std::array<double, 3>& side,
                                     const std::array<double, 3>& value, bool emission) {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> polys;
    std::vector<float> rad, em;
    for (int i = 0; i < 3; ++i) {
        const double x0 = 10.0 * i, s = side[i];
        const vtkIdType ids[4] = {
            points->InsertNextPoint(x0, 0, 0), points->InsertNextPoint(x0 + s, 0, 0),
            points->InsertNextPoint(x0 + s, s, 0), points->InsertNextPoint(x0, s, 0)};
        polys->InsertNextCell(4, ids);
        for (int k = 0; k < 3; ++k) {
            rad.push_back(static_cast<float>(value[i]));
            em.push_back(i == 2 ? 1.0f : 0.0f);
        }
    }
    data->SetPoints(points);
    data->SetPolys(polys);
    data->GetCellData()->AddArray(named_array<vtkFloatArray>(schema::kRadiosity, 3, rad));
    if (emission)
        data->GetCellData()->AddArray(
            named_array<vtkFloatArray>(schema::kEmission, 3, em));
    return data;
}

// The area-weighted 95th percentile of the non-emitting cells maps to 0.9;
// without an emission array every cell counts.
TEST(ToneMap, AutoExposureIsTheSharedRule) {
    using lcts::view::auto_exposure;
    // Areas 1 and 3 at luminance 1 and 2, an emitter of luminance 100
    const double side3 = std::sqrt(3.0);
    EXPECT_NEAR(auto_exposure(squares({1.0, side3, 1.0}, {1.0, 2.0, 100.0}, true)),
                0.9 / 2.0, 1e-6);
    EXPECT_NEAR(auto_exposure(squares({1.0, side3, 1.0}, {1.0, 2.0, 100.0}, false)),
                0.9 / 100.0, 1e-6);
    // Black everywhere: exposure 1
    EXPECT_EQ(auto_exposure(squares({1.0, 1.0, 1.0}, {0.0, 0.0, 0.0}, true)), 1.0);
    EXPECT_EQ(radiosity::auto_exposure({}), 1.0);
}

TEST(ToneMap, LuminanceArray) {
    const auto data = squares({1.0, 1.0, 1.0}, {1.0, 2.0, 4.0}, false);
    const auto lum =
        lcts::view::luminance_array(data->GetCellData()->GetArray(schema::kRadiosity));
    ASSERT_EQ(lum->GetNumberOfTuples(), 3);
    EXPECT_STREQ(lum->GetName(), "luminance");
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(lum->GetComponent(i, 0), double(1 << i), 1e-6);
}

// -------------------------------------------------------------- cameras ---

TEST(ViewerCamera, ParseAndRefuse) {
    using lcts::view::parse_camera;
    const auto c = parse_camera("1,2,3,4,5,6,0,1,0,45");
    EXPECT_EQ(c.from, (std::array<double, 3>{1, 2, 3}));
    EXPECT_EQ(c.at, (std::array<double, 3>{4, 5, 6}));
    EXPECT_EQ(c.up, (std::array<double, 3>{0, 1, 0}));
    EXPECT_EQ(c.fov_degrees, 45.0);
    auto problem = [&](const std::string& text) {
        try {
            parse_camera(text);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(problem("1,2,3").find("expected 10"), npos) << problem("1,2,3");
    EXPECT_NE(problem("nan,2,3,4,5,6,0,1,0,45").find("finite"), npos);
    EXPECT_NE(problem("1,2,3,4,5,6,0,1,0,inf").find("finite"), npos);
    EXPECT_NE(problem("1,2,3,1,2,3,0,1,0,45").find("same point"), npos);
    EXPECT_NE(problem("0,0,0,0,1,0,0,1,0,45").find("parallel"), npos);
    EXPECT_NE(problem("0,0,0,0,0,1,0,1,0,180").find("angle"), npos);
    EXPECT_NE(problem("0,0,0,0,0,1,0,1,0,x").find("'x'"), npos);
}

TEST(ViewerCamera, FromTheFileElseTheCornellBox) {
    using lcts::view::camera_from_field_data;
    using lcts::view::scene_camera;
    const Mesh m = synthetic_cornell_box();
    const auto with = mesh_polydata(m, true, {100, 420, 300, 554, 420, 300, 0, 1, 0, 20});
    const auto c = camera_from_field_data(with);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->from, (std::array<double, 3>{100, 420, 300}));
    EXPECT_EQ(c->fov_degrees, 20.0);
    EXPECT_EQ(scene_camera(with)->at, c->at);
    // No camera in the file: the Cornell box camera for data like it
    const auto without = mesh_polydata(m);
    EXPECT_FALSE(camera_from_field_data(without));
    const auto cornell = scene_camera(without);
    ASSERT_TRUE(cornell);
    EXPECT_EQ(cornell->from, (std::array<double, 3>{278, 273, -800}));
    EXPECT_NEAR(cornell->fov_degrees, 39.3, 0.05);
    // A malformed file camera (from == at) counts as none
    EXPECT_FALSE(
        camera_from_field_data(mesh_polydata(m, true, {1, 2, 3, 1, 2, 3, 0, 1, 0, 20})));
    // Data unlike the Cornell box: fit the view
    EXPECT_FALSE(scene_camera(squares({1, 1, 1}, {1, 1, 1}, false)));
}

// -------------------------------------------------------- reading input ---

/// `read` throws ViewerInputError: one line naming `file`, no VTK trace.
template <class Read>
void expect_input_error(const fs::path& file, Read read) {
    try {
        read();
        ADD_FAILURE() << file << " was accepted";
    } catch (const lcts::view::ViewerInputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.find('\n'), npos) << what;
        EXPECT_NE(what.find(file.filename().string()), npos) << what;
        for (const char* trace : {"ERROR: In", "vtkXML", "0x"})
            EXPECT_EQ(what.find(trace), npos) << what;
    }
}

TEST(ViewerInput, ThreeFormatsReadAlike) {
    lcts::view::capture_vtk_messages();
    const Mesh m = synthetic_cornell_box();
    std::vector<vtkSmartPointer<vtkPolyData>> read;
    for (const auto& [format, ext] :
         {std::pair{Format::vtp, ".vtp"}, std::pair{Format::vtu, ".vtu"},
          std::pair{Format::legacy, ".vtk"}}) {
        SCOPED_TRACE(ext);
        const fs::path f = temp_dir() / (std::string("unit-formats") + ext);
        write_mesh(f, m, format);
        read.push_back(lcts::view::read_solution(f));
        const auto& d = read.back();
        ASSERT_EQ(d->GetNumberOfPolys(), static_cast<vtkIdType>(m.cells.size()));
        ASSERT_TRUE(d->GetPointData()->GetArray(schema::kRadiosity));
        ASSERT_TRUE(d->GetCellData()->GetArray(schema::kElementId));
    }
    // The same values (to the precision of the ASCII files)
    for (std::size_t i = 1; i < read.size(); ++i) {
        vtkDataArray* a = read[i]->GetCellData()->GetArray(schema::kRadiosity);
        vtkDataArray* b = read[0]->GetCellData()->GetArray(schema::kRadiosity);
        for (vtkIdType c = 0; c < b->GetNumberOfTuples(); ++c)
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(a->GetComponent(c, k), b->GetComponent(c, k),
                            1e-5 * std::abs(b->GetComponent(c, k)));
    }
}

TEST(ViewerInput, BadSolutionsAreOneLine) {
    lcts::view::capture_vtk_messages();
    const fs::path d = temp_dir() / "unit-bad";
    fs::create_directories(d);
    for (const fs::path& f : write_bad_solutions(d, synthetic_cornell_box())) {
        SCOPED_TRACE(f.filename().string());
        expect_input_error(f, [&] { lcts::view::read_solution(f); });
    }
}

// Two cell arrays of one name (on which VTK 9.1's XML reader itself crashes)
// are refused before VTK reads the file, with the byte offset of the second.
TEST(ViewerInput, RepeatedArrayNamesAreOneLine) {
    lcts::view::capture_vtk_messages();
    const fs::path f = temp_dir() / "unit-repeated-names.vtp";
    std::ofstream(f) << R"(<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">
  <PolyData>
    <Piece NumberOfPoints="3" NumberOfVerts="0" NumberOfLines="0" NumberOfStrips="0" NumberOfPolys="1">
      <Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0</DataArray></Points>
      <CellData>
        <DataArray type="Float32" Name="radiosity" NumberOfComponents="3" format="ascii">1 1 1</DataArray>
        <DataArray type="Float32" Name="radiosity" NumberOfComponents="3" format="ascii">1 1 1</DataArray>
      </CellData>
      <Polys>
        <DataArray type="Int64" Name="connectivity" format="ascii">0 1 2</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">3</DataArray>
      </Polys>
    </Piece>
  </PolyData>
</VTKFile>
)";
    expect_input_error(f, [&] { lcts::view::read_solution(f); });
    try {
        lcts::view::read_solution(f);
    } catch (const lcts::view::ViewerInputError& e) {
        EXPECT_NE(std::string(e.what()).find("two arrays named 'radiosity'"), std::string::npos)
            << e.what();
    }
}

// A polygon of two points and a line of one (which VTK takes for empty cells,
// crashing its cell queries) are refused in one line naming the cell.
TEST(ViewerInput, CellsTooShortAreOneLine) {
    lcts::view::capture_vtk_messages();
    auto write = [](const std::string& name, const char* block, const char* ids,
                    const char* offsets, const char* arrays) {
        const fs::path f = temp_dir() / ("unit-short-" + name + ".vtp");
        const bool lines = std::string(block) == "Lines";
        std::ofstream(f) << "<?xml version=\"1.0\"?>\n"
                            "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">"
                            "<PolyData><Piece NumberOfPoints=\"3\" NumberOfLines=\""
                         << (lines ? 2 : 0) << "\" NumberOfPolys=\"" << (lines ? 0 : 2)
                         << "\"><Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" "
                            "format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points><CellData>"
                         << arrays << "</CellData><" << block
                         << "><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
                         << ids
                         << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" "
                            "format=\"ascii\">"
                         << offsets << "</DataArray></" << block
                         << "></Piece></PolyData></VTKFile>\n";
        return f;
    };
    const fs::path polygon =
        write("polygon", "Polys", "0 1 2 0 1", "3 5",
              "<DataArray type=\"Float32\" Name=\"radiosity\" NumberOfComponents=\"3\" "
              "format=\"ascii\">1 1 1 1 1 1</DataArray>");
    const fs::path line = write(
        "line", "Lines", "0 1 2", "2 3",
        "<DataArray type=\"Float32\" Name=\"form_factor\" format=\"ascii\">0.5 0.5</DataArray>"
        "<DataArray type=\"Int32\" Name=\"source_element\" format=\"ascii\">0 0</DataArray>"
        "<DataArray type=\"Int32\" Name=\"receiver_element\" format=\"ascii\">0 0</DataArray>");
    for (const auto& [f, read] :
         {std::pair{polygon, &lcts::view::read_solution},
          std::pair{line, &lcts::view::read_links}}) {
        SCOPED_TRACE(f.filename().string());
        expect_input_error(f, [&] { read(f); });
        try {
            read(f);
        } catch (const lcts::view::ViewerInputError& e) {
            EXPECT_NE(std::string(e.what()).find("cell 1 has"), npos) << e.what();
        }
    }
}

// Version 1 (no version key) to the current version read alike; a newer
// version and name-table ids outside their tables are refused in one line.
TEST(ViewerInput, SchemaVersionsAndNameTables) {
    lcts::view::capture_vtk_messages();
    const fs::path d = temp_dir() / "unit-versions";
    fs::create_directories(d);
    auto write = [&](const std::string& name, int version, int surface_id) {
        auto data = mesh_polydata(synthetic_cornell_box());
        if (version > 0) {
            vtkNew<vtkIntArray> v;
            v->SetName(schema::kVersionKey);
            v->InsertNextValue(version);
            data->GetFieldData()->AddArray(v);
        }
        if (surface_id != -2) {
            std::vector<int> ids(static_cast<std::size_t>(data->GetNumberOfCells()), -1);
            ids[0] = surface_id;
            data->GetCellData()->AddArray(
                named_array<vtkIntArray>(schema::kSurfaceId, 1, ids));
            vtkNew<vtkStringArray> names;
            names->SetName(schema::kSurfaceNames);
            names->InsertNextValue("floor");
            data->GetFieldData()->AddArray(names);
        }
        const fs::path f = d / (name + ".vtp");
        EXPECT_TRUE(write_polydata(f, data, Format::vtp));
        return f;
    };
    EXPECT_NO_THROW(lcts::view::read_solution(write("v1", 0, -2)));
    EXPECT_NO_THROW(lcts::view::read_solution(write("v1-key", 1, -2)));
    EXPECT_NO_THROW(lcts::view::read_solution(write("current", schema::kVersion, 0)));
    const fs::path newer = write("newer", schema::kVersion + 1, 0);
    expect_input_error(newer, [&] { lcts::view::read_solution(newer); });
    try {
        lcts::view::read_solution(newer);
    } catch (const lcts::view::ViewerInputError& e) {
        EXPECT_NE(std::string(e.what()).find("newer than this viewer reads"), npos)
            << e.what();
    }
    const fs::path bad_id = write("bad-surface-id", schema::kVersion, 1);
    expect_input_error(bad_id, [&] { lcts::view::read_solution(bad_id); });
}

TEST(ViewerInput, BadLinksAreOneLine) {
    lcts::view::capture_vtk_messages();
    const fs::path d = temp_dir() / "unit-links";
    fs::create_directories(d);
    const Mesh m = synthetic_cornell_box();
    const fs::path vtp = d / "ok.vtp";
    write_mesh(vtp, m, Format::vtp);
    const auto solution = lcts::view::read_solution(vtp);
    // Polygons, no form factors
    expect_input_error(vtp, [&] { lcts::view::read_links(vtp); });
    for (const LinksCase& c : bad_links(m.cells.size())) {
        SCOPED_TRACE(c.name);
        const fs::path f = d / (c.name + ".links.vtp");
        write_links(f, m, c.extra);
        if (c.only_against_solution) {
            const auto links = lcts::view::read_links(f);
            expect_input_error(
                f, [&] { lcts::view::check_links_match(f, links, solution); });
        } else {
            expect_input_error(f, [&] { lcts::view::read_links(f); });
        }
    }
    for (const LinksCase& c : good_links(m.cells.size())) {
        SCOPED_TRACE(c.name);
        const fs::path f = d / (c.name + ".links.vtp");
        write_links(f, m, c.extra);
        const auto links = lcts::view::read_links(f);
        EXPECT_EQ(links->GetNumberOfLines(), 4);
        EXPECT_NO_THROW(lcts::view::check_links_match(f, links, solution));
    }
    // The hierarchy as written
    std::vector<long long> expected(m.cells.size(), -1);
    expected[1] = 0;
    expected[2] = 0;
    expected[3] = 1;
    expected[4] = 3;
    EXPECT_EQ(
        lcts::view::element_parents(lcts::view::read_links(d / "parents-good.links.vtp")),
        expected);
}

// ------------------------------------------------------ oracle details ---

/// The cells of the polydata an actor draws.
vtkIdType drawn_cells(vtkActor* actor) {
    auto* data = vtkPolyData::SafeDownCast(actor->GetMapper()->GetInputDataObject(0, 0));
    return data ? data->GetNumberOfCells() : -1;
}

/// Adds field data `visibility_method` = `name` to a links file.
void add_method(vtkPolyData* links, const char* name) {
    vtkNew<vtkStringArray> method;
    method->SetName(schema::kVisibilityMethod);
    method->InsertNextValue(name);
    links->GetFieldData()->AddArray(method);
}

// Details are drawn by kind, whatever the oracle's name: cells as 12 edges a
// box, primitives as their leaf elements, each counted by kind or role.
TEST(ViewerOracleDetail, CellsAsBoxesByKind) {
    const Mesh m = synthetic_cornell_box();
    const auto solution = mesh_polydata(m);
    const auto links = links_polydata(m, [](vtkPolyData* l) {
        add_method(l, "some-oracle");
        // Link l has l + 1 cells: entries [l(l+1)/2, (l+1)(l+2)/2)
        l->GetCellData()->AddArray(named_array<vtkTypeInt64Array>(
            schema::kDetailFirst, 1, std::vector<std::int64_t>{0, 1, 3, 6}));
        l->GetCellData()->AddArray(named_array<vtkIntArray>(
            schema::kDetailCount, 1, std::vector<int>{1, 2, 3, 4}));
        std::vector<float> boxes;
        std::vector<unsigned char> kinds;
        for (int i = 0; i < 10; ++i) {
            for (const float v : {0.f, 0.f, 0.f, 1.f + i, 2.f, 3.f}) boxes.push_back(v);
            kinds.push_back(static_cast<unsigned char>(i % 3));
        }
        l->GetFieldData()->AddArray(
            named_array<vtkFloatArray>(schema::kDetailCellBoxes, 6, boxes));
        l->GetFieldData()->AddArray(
            named_array<vtkUnsignedCharArray>(schema::kDetailCellKinds, 1, kinds));
    });
    lcts::view::OracleDetailView view(links, solution);
    EXPECT_EQ(view.kind(), lcts::view::DetailKind::cells);
    EXPECT_FALSE(view.actor()->GetVisibility());
    EXPECT_EQ(view.show(0), "some-oracle: 1 cell (1 interior node, 0 leaves, 0 empty)");
    EXPECT_TRUE(view.actor()->GetVisibility());
    EXPECT_EQ(drawn_cells(view.actor()), 12);
    // Entries 6..9: kinds 0, 1, 2, 0
    EXPECT_EQ(view.show(3), "some-oracle: 4 cells (2 interior nodes, 1 leaf, 1 empty)");
    EXPECT_EQ(drawn_cells(view.actor()), 48);
    view.hide();
    EXPECT_FALSE(view.actor()->GetVisibility());
}

TEST(ViewerOracleDetail, PrimitivesAsTintedElementsByRole) {
    const Mesh m = synthetic_cornell_box();
    auto solution = mesh_polydata(m);
    // Primitive ids: the patch ids (4 elements a patch, 1 for the light)
    vtkNew<vtkIntArray> prims;
    prims->DeepCopy(solution->GetCellData()->GetArray(schema::kPatchId));
    prims->SetName(schema::kPrimitiveId);
    solution->GetCellData()->AddArray(prims);
    const auto links = links_polydata(m, [](vtkPolyData* l) {
        add_detail_ranges(l);  // one entry a link
        l->GetCellData()->RemoveArray(schema::kDetailCount);
        l->GetCellData()->AddArray(named_array<vtkIntArray>(
            schema::kDetailCount, 1, std::vector<int>{1, 1, 2, 0}));
        l->GetFieldData()->AddArray(named_array<vtkIntArray>(
            schema::kDetailPrimitives, 1, std::vector<int>{0, 3, 5, 999}));
        l->GetFieldData()->AddArray(named_array<vtkUnsignedCharArray>(
            schema::kDetailPrimitiveRoles, 1, std::vector<unsigned char>{0, 1, 0, 1}));
    });
    lcts::view::OracleDetailView view(links, solution);
    EXPECT_EQ(view.kind(), lcts::view::DetailKind::primitives);
    EXPECT_EQ(view.show(0), "1 primitive (1 blocker, 0 boundary), 1 element");
    EXPECT_EQ(drawn_cells(view.actor()), 1);
    EXPECT_EQ(view.show(1), "1 primitive (0 blockers, 1 boundary), 4 elements");
    EXPECT_EQ(drawn_cells(view.actor()), 4);
    // Primitive 999 has no element
    EXPECT_EQ(view.show(2), "2 primitives (1 blocker, 1 boundary), 4 elements");
    EXPECT_EQ(view.show(3), "0 primitives (0 blockers, 0 boundary), 0 elements");
    EXPECT_FALSE(view.actor()->GetVisibility());
    // Without primitive_id the text says why nothing is tinted
    lcts::view::OracleDetailView bare(links, mesh_polydata(m));
    EXPECT_EQ(bare.show(1),
              "1 primitive (0 blockers, 1 boundary), 0 elements (no primitive_id in the "
              "solution)");
}

TEST(ViewerOracleDetail, NoDetails) {
    const Mesh m = synthetic_cornell_box();
    const auto solution = mesh_polydata(m);
    lcts::view::OracleDetailView none(links_polydata(m), solution);
    EXPECT_EQ(none.kind(), lcts::view::DetailKind::none);
    EXPECT_EQ(none.show(0), "");
    const auto kd = links_polydata(m, [](vtkPolyData* l) { add_method(l, "kd"); });
    lcts::view::OracleDetailView named(kd, solution);
    EXPECT_EQ(named.show(0), "visibility: kd (no per-link details)");
    EXPECT_FALSE(named.actor()->GetVisibility());
    lcts::view::OracleDetailView no_links(nullptr, solution);
    EXPECT_EQ(no_links.kind(), lcts::view::DetailKind::none);
}

// -------------------------------------------------------------- options ---

/// The message parse_finite() throws for `text`, or "" when it accepts it.
std::string finite_problem(const std::string& text, double lo, double hi,
                           lcts::Bound low = lcts::Bound::inclusive) {
    try {
        lcts::parse_finite(text, lo, hi, low);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(ViewerOptions, FiniteNumbersOnly) {
    using lcts::Bound;
    using lcts::parse_finite;
    constexpr double big = std::numeric_limits<double>::max();
    EXPECT_EQ(parse_finite("2.2", 0.2, 10.0), 2.2);
    EXPECT_EQ(parse_finite("0.2", 0.2, 10.0), 0.2);
    EXPECT_EQ(parse_finite("10", 0.2, 10.0), 10.0);
    EXPECT_EQ(parse_finite("1e-3", 0.0, big, Bound::exclusive), 1e-3);
    for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999",
                            "-1e999", "", " ", "abc", "2x", "1,5", "0x"}) {
        SCOPED_TRACE(bad);
        const std::string p = finite_problem(bad, 0.2, 10.0);
        EXPECT_NE(p.find("expected a finite number"), npos) << p;
        EXPECT_EQ(p.find('\n'), npos) << p;
    }
    // Range errors name the value and the range in a few digits
    EXPECT_EQ(finite_problem("0.1", 0.2, 10.0), "0.1 is outside [0.2, 10]");
    EXPECT_EQ(finite_problem("1e300", 0.2, 10.0), "1e+300 is outside [0.2, 10]");
    EXPECT_EQ(finite_problem("0", 0.0, big, Bound::exclusive), "0 is not above 0");
    EXPECT_EQ(finite_problem("-1e308", 0.0, big, Bound::exclusive),
              "-1e+308 is not above 0");
    EXPECT_EQ(finite_problem("0", 0.0, 1.0, Bound::exclusive), "0 is outside (0, 1]");
    // A long text is shortened, never echoed in full
    const std::string p = finite_problem(std::string(400, '9'), 0.2, 10.0);
    EXPECT_LT(p.size(), 80u) << p;
    EXPECT_LT(finite_problem("1" + std::string(300, '0'), 0.2, 10.0).size(), 80u);
    EXPECT_EQ(lcts::readable_number(big), "1.79769e+308");
}

TEST(ViewerOptions, MemorySizes) {
    using lcts::parse_memory_size;
    using lcts::readable_bytes;
    EXPECT_EQ(parse_memory_size("100000"), 100000u);
    EXPECT_EQ(parse_memory_size("512M"), 512ull << 20);
    EXPECT_EQ(parse_memory_size("2G"), 2ull << 30);
    EXPECT_EQ(parse_memory_size("2g"), 2ull << 30);
    EXPECT_EQ(parse_memory_size("1.5GiB"), 3ull << 29);
    EXPECT_EQ(parse_memory_size("1TB"), 1ull << 40);
    EXPECT_EQ(parse_memory_size("64K"), 64ull << 10);
    for (const char* bad :
         {"", "0", "-5G", "abc", "5X", "nan", "inf", "1e400G", "G", "0.5", "2GG"}) {
        SCOPED_TRACE(bad);
        EXPECT_THROW(parse_memory_size(bad), std::invalid_argument);
    }
    EXPECT_EQ(readable_bytes(512), "512 B");
    EXPECT_EQ(readable_bytes(1ull << 30), "1 GB");
    EXPECT_EQ(readable_bytes(3ull << 29), "1.5 GB");
    EXPECT_EQ(readable_bytes(5'435'817'984ull), "5.06 GB");
}

// The estimate grows with the pixels and the multisamples, and puts the
// 8192 × 8192 screenshot that once died at 5.2 GB near there
TEST(ViewerOptions, ScreenshotMemoryEstimate) {
    using lcts::view::screenshot_bytes;
    EXPECT_EQ(screenshot_bytes(100, 100, 8), 100u * 100u * (8u * 8u + 17u));
    EXPECT_EQ(screenshot_bytes(100, 100, 1), 100u * 100u * 25u);
    EXPECT_EQ(screenshot_bytes(100, 100, 0), screenshot_bytes(100, 100, 1));
    EXPECT_EQ(screenshot_bytes(200, 100, 8), 2 * screenshot_bytes(100, 100, 8));
    const double big = static_cast<double>(screenshot_bytes(8192, 8192, 8));
    EXPECT_GT(big, 4.5e9);
    EXPECT_LT(big, 7e9);
    // 512 × 512, the default, is small
    EXPECT_LT(screenshot_bytes(512, 512, 8), 32u << 20);
}

TEST(ViewerOptions, DefaultBudgetIsAShareOfTheMemory) {
    const std::uint64_t budget = lcts::default_memory_budget();
    EXPECT_GT(budget, 0u);
    // At most half of MemTotal (the machine's memory)
    std::ifstream meminfo("/proc/meminfo");
    std::string line;
    unsigned long long total_kb = 0;
    while (std::getline(meminfo, line))
        if (std::sscanf(line.c_str(), "MemTotal: %llu kB", &total_kb) == 1) break;
    if (total_kb > 0) {
        EXPECT_LE(budget, total_kb * 1024ull / 2);
    }
}

}  // namespace

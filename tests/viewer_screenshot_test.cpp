// radiosity-view: the shaft hull against closed forms, and the executable
// driven end to end — screenshots of a Cornell box (synthetic, and solved by
// `radiosity solve` when that exists) checked pixel by pixel, the three input
// formats, the camera options, links, shafts and the oracles' per-link
// details, and bad input; the links a picked leaf shows (its own and its
// ancestors') against the solver's hierarchy.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

#include "viewer/convex_hull.h"
#include "viewer/link_selection.h"
#include "lcts/scene/load.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/vtp_writer.h"
#include "radiosity/solver.h"

namespace fs = std::filesystem;
using lcts::view::convex_hull;
using lcts::view::HullFace;
using lcts::view::Point3;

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

using lcts::view::LinkIndex;
using lcts::view::LinkSelection;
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

// ------------------------------------------------- synthetic solutions ---

struct Quad {
    std::array<Point3, 4> v;
    std::array<double, 3> radiosity, emission, reflectance;
};

/// The Cornell box (REFERENCES §6 geometry) with made-up radiosity values: a
/// bright light just under the ceiling, a red wall at x ≈ 553–556, a green
/// wall at x = 0, white elsewhere darkening towards the floor. Each surface is
/// split into 2 × 2 elements (level 1), the light into 1 (level 0).
struct Mesh {
    std::vector<Point3> points;  // 4 per element
    std::vector<Quad> cells;
    std::vector<int> level, patch;
};

Mesh synthetic_cornell_box() {
    const std::array<double, 3> white{0.73, 0.71, 0.68}, red{0.63, 0.065, 0.05},
        green{0.14, 0.45, 0.091}, none{0, 0, 0};
    std::vector<Quad> patches;
    auto add = [&](std::array<Point3, 4> v, std::array<double, 3> rho) {
        patches.push_back({v, none, none, rho});
    };
    add({{{552.8, 0, 0}, {0, 0, 0}, {0, 0, 559.2}, {549.6, 0, 559.2}}}, white);  // floor
    add({{{556, 548.8, 0}, {556, 548.8, 559.2}, {0, 548.8, 559.2}, {0, 548.8, 0}}},
        white);
    add({{{549.6, 0, 559.2}, {0, 0, 559.2}, {0, 548.8, 559.2}, {556, 548.8, 559.2}}},
        white);
    add({{{552.8, 0, 0}, {549.6, 0, 559.2}, {556, 548.8, 559.2}, {556, 548.8, 0}}}, red);
    add({{{0, 0, 559.2}, {0, 0, 0}, {0, 548.8, 0}, {0, 548.8, 559.2}}}, green);
    auto block = [&](std::array<std::array<double, 2>, 4> top, double h) {
        std::array<Point3, 4> t;
        for (int i = 0; i < 4; ++i) t[i] = {top[i][0], h, top[i][1]};
        add(t, white);
        for (int i = 0; i < 4; ++i) {
            const Point3 a = t[i], b = t[(i + 1) % 4];
            add({{a, {a[0], 0, a[2]}, {b[0], 0, b[2]}, b}}, white);
        }
    };
    block({{{130, 65}, {82, 225}, {240, 272}, {290, 114}}}, 165);
    block({{{423, 247}, {265, 296}, {314, 456}, {472, 406}}}, 330);

    Mesh m;
    auto emit = [&](const std::array<Point3, 4>& v, const Quad& q, int level, int patch) {
        for (const Point3& p : v) m.points.push_back(p);
        m.cells.push_back(q);
        m.cells.back().v = v;
        m.level.push_back(level);
        m.patch.push_back(patch);
    };
    // Light first, so that element 0 is the light
    Quad light{
        {{{343, 548.3, 227}, {343, 548.3, 332}, {213, 548.3, 332}, {213, 548.3, 227}}},
        {40, 28, 10},
        {17, 12, 4},
        {0.78, 0.78, 0.78}};
    emit(light.v, light, 0, 0);
    for (std::size_t pi = 0; pi < patches.size(); ++pi) {
        const Quad& q = patches[pi];
        auto lerp = [&](double s, double t) {
            Point3 r;
            for (int k = 0; k < 3; ++k)
                r[k] = (1 - s) * (1 - t) * q.v[0][k] + s * (1 - t) * q.v[1][k] +
                       s * t * q.v[2][k] + (1 - s) * t * q.v[3][k];
            return r;
        };
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) {
                const double s0 = i / 2.0, s1 = (i + 1) / 2.0, t0 = j / 2.0,
                             t1 = (j + 1) / 2.0;
                const std::array<Point3, 4> v = {lerp(s0, t0), lerp(s1, t0), lerp(s1, t1),
                                                 lerp(s0, t1)};
                const double y = (v[0][1] + v[1][1] + v[2][1] + v[3][1]) / 4.0;
                Quad e = q;
                for (int k = 0; k < 3; ++k)
                    e.radiosity[k] = q.reflectance[k] * (0.35 + 0.5 * y / 548.8);
                emit(v, e, 1, static_cast<int>(pi) + 1);
            }
    }
    return m;
}

enum class Format { vtp, vtu, legacy };

/// Writes `m` as ASCII VTK: XML PolyData, XML UnstructuredGrid or legacy
/// POLYDATA. `with_radiosity` false leaves the radiosity arrays out;
/// `camera` (10 values) adds the field-data camera.
void write_mesh(const fs::path& file, const Mesh& m, Format format,
                bool with_radiosity = true, const std::vector<double>& camera = {}) {
    std::ofstream o(file);
    const std::size_t n = m.cells.size();
    auto triples = [&](auto get) {
        for (std::size_t c = 0; c < n; ++c) {
            const auto v = get(m.cells[c]);
            o << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
        }
    };
    auto point_radiosity = [&] {
        for (std::size_t c = 0; c < n; ++c)
            for (int k = 0; k < 4; ++k)
                o << m.cells[c].radiosity[0] << ' ' << m.cells[c].radiosity[1] << ' '
                  << m.cells[c].radiosity[2] << '\n';
    };
    auto ints = [&](auto get) {
        for (std::size_t c = 0; c < n; ++c) o << get(c) << '\n';
    };
    if (format == Format::legacy) {
        o << "# vtk DataFile Version 3.0\nsynthetic Cornell box\nASCII\nDATASET "
             "POLYDATA\n";
        if (!camera.empty()) {
            o << "FIELD FieldData 1\ncamera 10 1 float\n";
            for (double c : camera) o << c << ' ';
            o << '\n';
        }
        o << "POINTS " << m.points.size() << " float\n";
        for (const Point3& p : m.points) o << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
        o << "POLYGONS " << n << ' ' << 5 * n << '\n';
        for (std::size_t c = 0; c < n; ++c)
            o << "4 " << 4 * c << ' ' << 4 * c + 1 << ' ' << 4 * c + 2 << ' ' << 4 * c + 3
              << '\n';
        o << "CELL_DATA " << n << "\nFIELD FieldData " << (with_radiosity ? 6 : 5)
          << '\n';
        if (with_radiosity) {
            o << "radiosity 3 " << n << " float\n";
            triples([](const Quad& q) { return q.radiosity; });
        }
        o << "emission 3 " << n << " float\n";
        triples([](const Quad& q) { return q.emission; });
        o << "reflectance 3 " << n << " float\n";
        triples([](const Quad& q) { return q.reflectance; });
        o << "level 1 " << n << " int\n";
        ints([&](std::size_t c) { return m.level[c]; });
        o << "patch_id 1 " << n << " int\n";
        ints([&](std::size_t c) { return m.patch[c]; });
        o << "element_id 1 " << n << " int\n";
        ints([&](std::size_t c) { return c; });
        if (with_radiosity) {
            o << "POINT_DATA " << m.points.size() << "\nFIELD FieldData 1\nradiosity 3 "
              << m.points.size() << " float\n";
            point_radiosity();
        }
        return;
    }
    const bool poly = format == Format::vtp;
    const char* type = poly ? "PolyData" : "UnstructuredGrid";
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"" << type
      << "\" version=\"0.1\" byte_order=\"LittleEndian\">\n<" << type << ">\n";
    if (!camera.empty()) {
        o << "<FieldData><DataArray type=\"Float32\" Name=\"camera\" "
             "NumberOfTuples=\"1\" "
             "NumberOfComponents=\"10\" format=\"ascii\">\n";
        for (double c : camera) o << c << ' ';
        o << "\n</DataArray></FieldData>\n";
    }
    o << "<Piece NumberOfPoints=\"" << m.points.size() << "\" "
      << (poly ? "NumberOfPolys" : "NumberOfCells") << "=\"" << n << "\">\n";
    auto array = [&](const char* t, const char* name, int comps) {
        o << "<DataArray type=\"" << t << "\" Name=\"" << name
          << "\" NumberOfComponents=\"" << comps << "\" format=\"ascii\">\n";
    };
    o << "<PointData>\n";
    if (with_radiosity) {
        array("Float32", "radiosity", 3);
        point_radiosity();
        o << "</DataArray>\n";
    }
    o << "</PointData>\n<CellData>\n";
    if (with_radiosity) {
        array("Float32", "radiosity", 3);
        triples([](const Quad& q) { return q.radiosity; });
        o << "</DataArray>\n";
    }
    array("Float32", "emission", 3);
    triples([](const Quad& q) { return q.emission; });
    o << "</DataArray>\n";
    array("Float32", "reflectance", 3);
    triples([](const Quad& q) { return q.reflectance; });
    o << "</DataArray>\n";
    array("Int32", "level", 1);
    ints([&](std::size_t c) { return m.level[c]; });
    o << "</DataArray>\n";
    array("Int32", "patch_id", 1);
    ints([&](std::size_t c) { return m.patch[c]; });
    o << "</DataArray>\n";
    array("Int32", "element_id", 1);
    ints([&](std::size_t c) { return c; });
    o << "</DataArray>\n</CellData>\n<Points>\n";
    array("Float32", "points", 3);
    for (const Point3& p : m.points) o << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    o << "</DataArray>\n</Points>\n<" << (poly ? "Polys" : "Cells") << ">\n";
    array("Int32", "connectivity", 1);
    for (std::size_t i = 0; i < 4 * n; ++i) o << i << ' ';
    o << "\n</DataArray>\n";
    array("Int32", "offsets", 1);
    for (std::size_t c = 1; c <= n; ++c) o << 4 * c << ' ';
    o << "\n</DataArray>\n";
    if (!poly) {
        array("UInt8", "types", 1);
        for (std::size_t c = 0; c < n; ++c) o << "9 ";
        o << "\n</DataArray>\n";
    }
    o << "</" << (poly ? "Polys" : "Cells") << ">\n</Piece>\n</" << type
      << ">\n</VTKFile>\n";
}

/// Links from the light (element 0) to every floor element (1–4), from
/// centre to centre, as XML PolyData lines; `cell_data` and `field_data`
/// (XML DataArray elements) are added to the file's cell and field data.
void write_links(const fs::path& file, const Mesh& m, const std::string& cell_data = "",
                 const std::string& field_data = "") {
    auto centre = [&](std::size_t c) {
        Point3 r{0, 0, 0};
        for (const Point3& p : m.cells[c].v)
            for (int k = 0; k < 3; ++k) r[k] += p[k] / 4.0;
        return r;
    };
    std::ofstream o(file);
    const int n = 4;
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<PolyData>\n";
    if (!field_data.empty()) o << "<FieldData>\n" << field_data << "</FieldData>\n";
    o << "<Piece NumberOfPoints=\"" << 2 * n << "\" NumberOfLines=\"" << n
      << "\">\n<CellData>\n"
      << cell_data;
    o << "<DataArray type=\"Float32\" Name=\"form_factor\" format=\"ascii\">0.02 0.04 "
         "0.01 "
         "0.03</DataArray>\n";
    o << "<DataArray type=\"Float32\" Name=\"visibility\" format=\"ascii\">1 0.5 1 "
         "0</DataArray>\n";
    o << "<DataArray type=\"Int32\" Name=\"source_element\" format=\"ascii\">0 0 0 "
         "0</DataArray>\n";
    o << "<DataArray type=\"Int32\" Name=\"receiver_element\" format=\"ascii\">1 2 3 "
         "4</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float32\" "
         "NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (int l = 0; l < n; ++l) {
        const Point3 a = centre(0), b = centre(1 + l);
        o << a[0] << ' ' << a[1] << ' ' << a[2] << ' ' << b[0] << ' ' << b[1] << ' '
          << b[2] << '\n';
    }
    o << "</DataArray>\n</Points>\n<Lines>\n<DataArray type=\"Int32\" "
         "Name=\"connectivity\" "
         "format=\"ascii\">0 1 2 3 4 5 6 7</DataArray>\n<DataArray type=\"Int32\" "
         "Name=\"offsets\" format=\"ascii\">2 4 6 8</DataArray>\n</Lines>\n</Piece>\n"
         "</PolyData>\n</VTKFile>\n";
}

// ------------------------------------------------------ running things ---

struct RunResult {
    int status = -1;
    std::string err;
};

std::string quote(const std::string& s) {
    std::string r = "'";
    for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return r + "'";
}

fs::path temp_dir() {
    static const fs::path dir = [] {
        fs::path d = fs::temp_directory_path() /
                     ("lcts-viewer-test-" + std::to_string(static_cast<long>(getpid())));
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

/// Removes the temporary files when every test passed; keeps them (and says
/// where) otherwise, so that failing screenshots can be looked at.
class TempCleanup : public ::testing::Environment {
  public:
    void TearDown() override {
        const fs::path d =
            fs::temp_directory_path() /
            ("lcts-viewer-test-" + std::to_string(static_cast<long>(getpid())));
        if (!fs::exists(d)) return;
        if (::testing::UnitTest::GetInstance()->Passed()) {
            std::error_code ec;
            fs::remove_all(d, ec);
        } else {
            std::printf("viewer test files kept in %s\n", d.string().c_str());
        }
    }
};
[[maybe_unused]] const auto* const g_cleanup =
    ::testing::AddGlobalTestEnvironment(new TempCleanup);

RunResult run(const std::string& command) {
    static int counter = 0;
    const fs::path err = temp_dir() / ("stderr-" + std::to_string(counter++) + ".txt");
    const int rc =
        std::system((command + " >/dev/null 2>" + quote(err.string())).c_str());
    RunResult r;
    r.status = rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
}

#ifdef LCTS_VIEWER_EXE
constexpr const char* k_viewer = LCTS_VIEWER_EXE;
constexpr const char* k_radiosity = LCTS_RADIOSITY_EXE;
#else
constexpr const char* k_viewer = "";
constexpr const char* k_radiosity = "";
#endif

#define LCTS_REQUIRE_VIEWER()                                                \
    do {                                                                     \
        if (*k_viewer == '\0' || !fs::exists(k_viewer))                      \
            GTEST_SKIP() << "radiosity-view is not built (LCTS_VIEWER=OFF)"; \
    } while (0)

#define LCTS_REQUIRE_XVFB()                                                    \
    do {                                                                       \
        LCTS_REQUIRE_VIEWER();                                                 \
        if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)           \
            GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb)"; \
    } while (0)

/// Runs the viewer under a virtual X server; retries when the server itself
/// failed to start (parallel xvfb-run -a instances race for display numbers).
RunResult run_viewer_x(const std::string& args) {
    RunResult r;
    for (int attempt = 0; attempt < 4; ++attempt) {
        r = run("xvfb-run -a -s '-screen 0 1280x1024x24' " + quote(k_viewer) + " " +
                args);
        if (r.err.find("Xvfb failed to start") == std::string::npos) break;
    }
    return r;
}

/// Runs the viewer without any X display: bad input must fail before a window.
RunResult run_viewer_no_x(const std::string& args) {
    return run("env -u DISPLAY " + quote(k_viewer) + " " + args);
}

struct Image {
    int w = 0, h = 0;
    std::vector<unsigned char> rgb;
    std::array<double, 3> mean(int cx, int cy, int r) const {
        std::array<double, 3> s{0, 0, 0};
        int n = 0;
        for (int y = std::max(0, cy - r); y <= std::min(h - 1, cy + r); ++y)
            for (int x = std::max(0, cx - r); x <= std::min(w - 1, cx + r); ++x, ++n)
                for (int k = 0; k < 3; ++k) s[k] += rgb[3 * (y * w + x) + k];
        for (double& v : s) v /= std::max(n, 1);
        return s;
    }
};

Image read_png(const fs::path& file) {
    Image img;
    int comps = 0;
    unsigned char* data = stbi_load(file.string().c_str(), &img.w, &img.h, &comps, 3);
    if (data == nullptr) return {};
    img.rgb.assign(data, data + 3 * img.w * img.h);
    stbi_image_free(data);
    return img;
}

double luma(const std::array<double, 3>& c) {
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

/// Pixel (column, row from top) of a world point seen by the Cornell box
/// camera: eye (278, 273, −800) looking +z, up +y, vertical angle
/// 2·atan(0.0125/0.035); +x points left on screen.
std::array<int, 2> cornell_pixel(const Point3& p, int w, int h) {
    const double t = 0.0125 / 0.035, dz = p[2] + 800.0;
    const double u = (278.0 - p[0]) / dz / t, v = (p[1] - 273.0) / dz / t;
    return {static_cast<int>((u * h / w + 1.0) * 0.5 * w),
            static_cast<int>((1.0 - v) * 0.5 * h)};
}

/// The checks of a Cornell box screenshot: size, not uniform, red on the
/// left, green on the right, the light brightest.
void check_cornell_screenshot(const fs::path& png, int w, int h) {
    const Image img = read_png(png);
    ASSERT_EQ(img.w, w) << png;
    ASSERT_EQ(img.h, h) << png;
    // Not uniform: a real spread of pixel luminance
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < img.rgb.size(); i += 3) {
        const double l =
            luma({double(img.rgb[i]), double(img.rgb[i + 1]), double(img.rgb[i + 2])});
        sum += l;
        sum2 += l * l;
    }
    const double npx = img.rgb.size() / 3.0,
                 sd = std::sqrt(sum2 / npx - (sum / npx) * (sum / npx));
    EXPECT_GT(sd, 20.0) << "image looks uniform";

    const int r = std::max(2, h / 64);
    auto at = [&](const Point3& p) {
        const auto px = cornell_pixel(p, w, h);
        return img.mean(px[0], px[1], r);
    };
    const auto left = at({554.0, 420.0, 300.0});   // red wall
    const auto right = at({0.0, 420.0, 300.0});    // green wall
    const auto light = at({278.0, 548.5, 279.5});  // ceiling light
    const auto back = at({278.0, 420.0, 559.2});   // back wall
    // Both side walls, all over (no block hides these points from the eye)
    for (const double y : {120.0, 275.0, 430.0})
        for (const double z : {100.0, 280.0, 460.0}) {
            const auto red = at({554.0 + 2.0 * y / 548.8, y, z});
            EXPECT_GT(red[0], 1.5 * red[1])
                << "left wall not red at y " << y << ", z " << z << ": " << red[0] << ","
                << red[1] << "," << red[2];
            EXPECT_GT(red[0], 1.5 * red[2]) << "y " << y << ", z " << z;
            const auto green = at({0.0, y, z});
            EXPECT_GT(green[1], 1.3 * green[0])
                << "right wall not green at y " << y << ", z " << z << ": " << green[0]
                << "," << green[1] << "," << green[2];
            EXPECT_GT(green[1], 1.3 * green[2]) << "y " << y << ", z " << z;
        }
    // The light: the brightest region of the image (walls near it may
    // saturate too at the automatic exposure; check_light_stands_out() looks
    // at a darker picture)
    const double light_l = luma(light);
    EXPECT_GT(light_l, 240.0);
    for (const auto& c : {left, right, back}) EXPECT_GE(light_l, luma(c) - 1.0);
    double brightest = 0;
    for (int y = r; y < h - r; y += r)
        for (int x = r; x < w - r; x += r)
            brightest = std::max(brightest, luma(img.mean(x, y, r)));
    EXPECT_GE(light_l, brightest - 1.0) << "something is brighter than the light";
}

/// With the exposure lowered (keys "----": a quarter), the light still
/// saturates while the walls do not: it is clearly the brightest.
void check_light_stands_out(const fs::path& png, int w, int h) {
    const Image img = read_png(png);
    ASSERT_EQ(img.w, w) << png;
    const int r = std::max(2, h / 64);
    auto at = [&](const Point3& p) {
        const auto px = cornell_pixel(p, w, h);
        return luma(img.mean(px[0], px[1], r));
    };
    const double light = at({278.0, 548.5, 279.5});
    EXPECT_GT(light, 240.0);
    for (const Point3& p : std::vector<Point3>{{554.0, 420.0, 300.0},
                                               {0.0, 420.0, 300.0},
                                               {278.0, 420.0, 559.2},
                                               {278.0, 540.0, 100.0},
                                               {150.0, 0.0, 400.0}})
        EXPECT_GT(light, at(p) + 30.0) << p[0] << "," << p[1] << "," << p[2];
}

double mean_abs_diff(const Image& a, const Image& b) {
    if (a.rgb.size() != b.rgb.size() || a.rgb.empty()) return 1e9;
    double s = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i)
        s += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
    return s / a.rgb.size();
}

// ------------------------------------------------ a solved hierarchy ---

/// The Cornell box solved coarsely in this process, written as solution and
/// links files in the test's directory.
struct SolvedCornell {
    radiosity::Solution sol;
    fs::path vtp, links;
};

const SolvedCornell& solved_cornell() {
    static const SolvedCornell c = [] {
        const lcts::Scene scene =
            lcts::load_scene(fs::path(LCTS_SOURCE_DIR) / "scenes" / "cornell-box.obj");
        radiosity::SolverParams p;
        p.eps = 1e-3;  // a few thousand links, at every level
        p.min_area = 1e-3;
        SolvedCornell out{radiosity::solve(scene, p), temp_dir() / "hierarchy.vtp",
                          temp_dir() / "hierarchy.links.vtp"};
        radiosity::write_vtp(out.vtp, out.sol, radiosity::build_leaf_mesh(out.sol));
        radiosity::write_links_vtp(out.links, out.sol);
        return out;
    }();
    return c;
}

vtkSmartPointer<vtkPolyData> read_polydata(const fs::path& file) {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(file.string().c_str());
    reader->Update();
    return reader->GetOutput();
}

/// The links file's index, as the viewer builds it from the file's arrays.
LinkIndex index_of_file(const fs::path& links) {
    const auto data = read_polydata(links);
    std::vector<long long> source, receiver, parent;
    vtkDataArray* s = data->GetCellData()->GetArray("source_element");
    vtkDataArray* r = data->GetCellData()->GetArray("receiver_element");
    for (vtkIdType l = 0; l < data->GetNumberOfCells(); ++l) {
        source.push_back(static_cast<long long>(s->GetComponent(l, 0)));
        receiver.push_back(static_cast<long long>(r->GetComponent(l, 0)));
    }
    if (vtkDataArray* p = data->GetFieldData()->GetArray("element_parent"))
        for (vtkIdType e = 0; e < p->GetNumberOfTuples(); ++e)
            parent.push_back(static_cast<long long>(p->GetComponent(e, 0)));
    return LinkIndex(source, receiver, parent);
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

// ---------------------------------------------------------- screenshots ---

TEST(ViewerScreenshot, SyntheticCornellBox) {
    LCTS_REQUIRE_XVFB();
    const fs::path vtp = temp_dir() / "synthetic.vtp", png = temp_dir() / "synthetic.png";
    write_mesh(vtp, synthetic_cornell_box(), Format::vtp);
    const RunResult r = run_viewer_x(quote(vtp.string()) + " --screenshot " +
                                     quote(png.string()) + " --size 320x256");
    ASSERT_EQ(r.status, 0) << r.err;
    check_cornell_screenshot(png, 320, 256);
    const fs::path dark = temp_dir() / "synthetic-dark.png";
    const RunResult d =
        run_viewer_x(quote(vtp.string()) + " --screenshot " + quote(dark.string()) +
                     " --size 320x256 --keys ----");
    ASSERT_EQ(d.status, 0) << d.err;
    check_light_stands_out(dark, 320, 256);
}

TEST(ViewerScreenshot, VtuAndLegacyVtkLookTheSame) {
    LCTS_REQUIRE_XVFB();
    const Mesh m = synthetic_cornell_box();
    std::vector<Image> images;
    for (const auto& [format, ext] :
         {std::pair{Format::vtp, ".vtp"}, std::pair{Format::vtu, ".vtu"},
          std::pair{Format::legacy, ".vtk"}}) {
        const fs::path in = temp_dir() / (std::string("formats") + ext),
                       png = temp_dir() / (std::string("formats") + ext + ".png");
        write_mesh(in, m, format);
        const RunResult r = run_viewer_x(quote(in.string()) + " --screenshot " +
                                         quote(png.string()) + " --size 200x200");
        ASSERT_EQ(r.status, 0) << ext << ": " << r.err;
        check_cornell_screenshot(png, 200, 200);
        images.push_back(read_png(png));
    }
    EXPECT_LT(mean_abs_diff(images[0], images[1]), 0.5);
    EXPECT_LT(mean_abs_diff(images[0], images[2]), 0.5);
}

TEST(ViewerScreenshot, CameraFromFileAndFromOption) {
    LCTS_REQUIRE_XVFB();
    // The file's camera looks straight at the red wall from inside the box
    const fs::path vtp = temp_dir() / "camera.vtp", png = temp_dir() / "camera.png";
    write_mesh(vtp, synthetic_cornell_box(), Format::vtp, true,
               {100, 420, 300, 554, 420, 300, 0, 1, 0, 20});
    RunResult r = run_viewer_x(quote(vtp.string()) + " --camera scene --screenshot " +
                               quote(png.string()) + " --size 64x64");
    ASSERT_EQ(r.status, 0) << r.err;
    Image img = read_png(png);
    auto c = img.mean(32, 32, 20);
    EXPECT_GT(c[0], 2.0 * c[1]) << "file camera does not see the red wall";
    // --camera overrides it: look at the green wall
    r = run_viewer_x(quote(vtp.string()) +
                     " --camera 450,420,300,0,420,300,0,1,0,20 --screenshot " +
                     quote(png.string()) + " --size 64x64");
    ASSERT_EQ(r.status, 0) << r.err;
    img = read_png(png);
    c = img.mean(32, 32, 20);
    EXPECT_GT(c[1], 1.5 * c[0]) << "--camera does not see the green wall";
    // A malformed camera is a usage error
    r = run_viewer_no_x(quote(vtp.string()) + " --camera 1,2,3 --screenshot " +
                        quote(png.string()));
    EXPECT_EQ(r.status, 2) << r.err;
}

TEST(ViewerScreenshot, ColourModesLinksAndShaft) {
    LCTS_REQUIRE_XVFB();
    const Mesh m = synthetic_cornell_box();
    const fs::path vtp = temp_dir() / "modes.vtp", links = temp_dir() / "modes.links.vtp";
    write_mesh(vtp, m, Format::vtp);
    write_links(links, m);
    auto shot = [&](const std::string& name, const std::string& extra) {
        const fs::path png = temp_dir() / (name + ".png");
        const RunResult r =
            run_viewer_x(quote(vtp.string()) + " --screenshot " + quote(png.string()) +
                         " --size 160x160 " + extra);
        EXPECT_EQ(r.status, 0) << name << ": " << r.err;
        return read_png(png);
    };
    const Image base = shot("base", "");
    const Image level = shot("level", "--colour level");
    const Image lum = shot("luminance", "--colour luminance --edges");
    const Image link =
        shot("link", "--links " + quote(links.string()) + " --select-link 1");
    const Image element =
        shot("element", "--links " + quote(links.string()) + " --select 0");
    ASSERT_EQ(base.w, 160);
    for (const Image* img : {&level, &lum, &link, &element}) {
        ASSERT_EQ(img->w, 160);
        EXPECT_GT(mean_abs_diff(base, *img), 0.2) << "option changed nothing";
    }
    // The shaft of link 1 (light → floor element 2) is drawn between them
    EXPECT_GT(mean_abs_diff(link, element), 0.2);
    // Keys do what the options do; '+' raises the exposure
    EXPECT_LT(mean_abs_diff(level, shot("keys-c", "--keys c")), 0.5);
    EXPECT_LT(mean_abs_diff(lum, shot("keys-cce", "--keys cce")), 0.5);
    const Image brighter = shot("keys-plus", "--keys ++");
    double base_sum = 0, brighter_sum = 0;
    for (std::size_t i = 0; i < base.rgb.size() && i < brighter.rgb.size(); ++i) {
        base_sum += base.rgb[i];
        brighter_sum += brighter.rgb[i];
    }
    EXPECT_GT(brighter_sum, base_sum * 1.05);
    // Selecting unknown things, or a link without links, is a usage error
    for (const std::string& bad : std::vector<std::string>{
             "--select 9999", "--select-link 0", "--keys cz",
             "--links " + quote(links.string()) + " --select-link 4"}) {
        const RunResult r =
            run_viewer_no_x(quote(vtp.string()) + " --screenshot " +
                            quote((temp_dir() / "bad.png").string()) + " " + bad);
        EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    }
}

// `radiosity solve` on the Cornell box, then the same checks on its picture.
TEST(ViewerScreenshot, SolvedCornellBox) {
    LCTS_REQUIRE_XVFB();
    if (run(quote(k_radiosity) + " solve --help").status != 0)
        GTEST_SKIP() << "`radiosity solve` is not available yet";
    const fs::path scene = fs::path(LCTS_SOURCE_DIR) / "scenes" / "cornell-box.obj";
    const fs::path vtp = temp_dir() / "solved.vtp", png = temp_dir() / "solved.png";
    const RunResult s = run(quote(k_radiosity) + " solve " +
                            (fs::exists(scene) ? quote(scene.string()) : std::string()) +
                            " -o " + quote(vtp.string()) + " --stats " +
                            quote((temp_dir() / "solved.json").string()) + " --image " +
                            quote((temp_dir() / "solved-render.png").string()) +
                            " --quiet --eps 1e-4 --min-area 1e-3");
    ASSERT_EQ(s.status, 0) << s.err;
    const RunResult r =
        run_viewer_x(quote(vtp.string()) + " --screenshot " + quote(png.string()) +
                     " --size 256x256 --camera scene");
    ASSERT_EQ(r.status, 0) << r.err;
    check_cornell_screenshot(png, 256, 256);
    const fs::path dark = temp_dir() / "solved-dark.png";
    const RunResult d =
        run_viewer_x(quote(vtp.string()) + " --screenshot " + quote(dark.string()) +
                     " --size 256x256 --camera scene --keys ----");
    ASSERT_EQ(d.status, 0) << d.err;
    check_light_stands_out(dark, 256, 256);
}

/// The link of a links file with the most entries `weight` counts in its
/// range of field-data array `flat` (e.g. leaf cells of its HLCTS), or -1.
template <class Weight>
vtkIdType richest_link(const fs::path& links, const char* flat, Weight weight) {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(links.string().c_str());
    reader->Update();
    vtkPolyData* data = reader->GetOutput();
    vtkDataArray* first = data->GetCellData()->GetArray("oracle_first");
    vtkDataArray* count = data->GetCellData()->GetArray("oracle_count");
    vtkFieldData* fd = data->GetFieldData();
    if (!first || !count || !fd->GetArray(flat)) return -1;
    vtkIdType best = -1;
    int best_weight = 0;
    for (vtkIdType l = 0; l < data->GetNumberOfCells(); ++l) {
        int w = 0;
        const auto f = static_cast<vtkIdType>(first->GetComponent(l, 0));
        for (vtkIdType i = f; i < f + static_cast<vtkIdType>(count->GetComponent(l, 0));
             ++i)
            w += weight(fd, i);
        if (w > best_weight) {
            best_weight = w;
            best = l;
        }
    }
    return best;
}

// The same solution solved with kd, hlcts and shaft (the solutions are
// identical, so are the links' order): a picked link shows its HLCTS cells or
// its shaft candidates on top of what the kd links file (no details) shows.
TEST(ViewerScreenshot, OracleDetailsOfAPickedLink) {
    LCTS_REQUIRE_XVFB();
    const fs::path scene = fs::path(LCTS_SOURCE_DIR) / "scenes" / "cornell-box.obj";
    ASSERT_TRUE(fs::exists(scene));
    auto solve = [&](const std::string& method) {
        const fs::path stem = temp_dir() / ("details-" + method);
        const RunResult s = run(
            quote(k_radiosity) + " solve " + quote(scene.string()) + " --visibility " +
            method + " --eps 1e-3 --min-area 1e-3 --quiet --resolution 16 -o " +
            quote(stem.string() + ".vtp") + " --stats " + quote(stem.string() + ".json") +
            " --image " + quote(stem.string() + ".png") + " --links " +
            quote(stem.string() + ".links.vtp"));
        EXPECT_EQ(s.status, 0) << method << ": " << s.err;
        return stem;
    };
    const fs::path kd = solve("kd"), hlcts = solve("hlcts"), shaft = solve("shaft");
    auto shot = [&](const fs::path& stem, const std::string& name,
                    const std::string& extra) {
        const fs::path png = temp_dir() / ("details-" + name + ".png");
        const RunResult r = run_viewer_x(
            quote(kd.string() + ".vtp") + " --links " +
            quote(stem.string() + ".links.vtp") + " --camera scene --screenshot " +
            quote(png.string()) + " --size 200x200 " + extra);
        EXPECT_EQ(r.status, 0) << name << ": " << r.err;
        return read_png(png);
    };
    // The link whose cut holds the most leaves with primitives, and the one
    // with the most shaft candidates
    const vtkIdType cut_link = richest_link(
        hlcts.string() + ".links.vtp", "hlcts_cells", [](vtkFieldData* fd, vtkIdType i) {
            return fd->GetArray("hlcts_kind")->GetComponent(i, 0) == 1.0;
        });
    const vtkIdType shaft_link =
        richest_link(shaft.string() + ".links.vtp", "shaft_candidates",
                     [](vtkFieldData*, vtkIdType) { return 1; });
    ASSERT_GE(cut_link, 0) << "no hlcts link with a non-empty leaf in its cut";
    ASSERT_GE(shaft_link, 0) << "no shaft link with candidates";

    // A kd links file has no details and still works: the shaft is drawn
    const Image none = shot(kd, "none", "");
    const std::string pick_cut = "--select-link " + std::to_string(cut_link);
    const std::string pick_shaft = "--select-link " + std::to_string(shaft_link);
    const Image kd_cut = shot(kd, "kd-cut", pick_cut);
    const Image kd_shaft = shot(kd, "kd-shaft", pick_shaft);
    ASSERT_EQ(none.w, 200);
    EXPECT_GT(mean_abs_diff(none, kd_cut), 0.2) << "selecting a kd link drew nothing";
    // The HLCTS cells and the candidates add to the kd picture
    const Image with_cells = shot(hlcts, "hlcts", pick_cut);
    const Image with_candidates = shot(shaft, "shaft", pick_shaft);
    EXPECT_GT(mean_abs_diff(kd_cut, with_cells), 0.2) << "no HLCTS cells drawn";
    EXPECT_GT(mean_abs_diff(kd_shaft, with_candidates), 0.2) << "no candidates drawn";
    // Candidates are tinted magenta or violet (blue well above green): where
    // the pictures differ, blue gains on green
    std::size_t changed = 0, tinted = 0;
    for (std::size_t i = 0;
         i + 2 < kd_shaft.rgb.size() && i + 2 < with_candidates.rgb.size(); i += 3) {
        const unsigned char* a = &kd_shaft.rgb[i];
        const unsigned char* b = &with_candidates.rgb[i];
        if (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) < 30)
            continue;
        ++changed;
        tinted += (b[2] - b[1]) > (a[2] - a[1]) + 20;
    }
    EXPECT_GT(changed, 100u);
    EXPECT_GT(tinted, changed * 3 / 4)
        << tinted << " of " << changed << " changed pixels";
}

// The leaf whose ancestors send it the most links: they are drawn by
// default, `l` hides them, and a links file without `element_parent` (an
// older one) still loads and shows the own links only.
TEST(ViewerScreenshot, PickedLeafShowsItsAncestorsLinks) {
    LCTS_REQUIRE_XVFB();
    const SolvedCornell& c = solved_cornell();
    const LinkIndex index = index_of_file(c.links);
    std::uint32_t leaf = 0;
    std::size_t most = 0;
    for (const std::uint32_t e : c.sol.leaves())
        if (const std::size_t n = index.select(e).ancestor_links(); n > most) {
            most = n;
            leaf = e;
        }
    ASSERT_GT(most, 5u);
    const fs::path old = temp_dir() / "hierarchy-old.links.vtp";
    {
        auto data = read_polydata(c.links);
        data->GetFieldData()->RemoveArray("element_parent");
        vtkNew<vtkXMLPolyDataWriter> writer;
        writer->SetFileName(old.string().c_str());
        writer->SetInputData(data);
        ASSERT_EQ(writer->Write(), 1);
    }
    auto shot = [&](const std::string& name, const fs::path& links,
                    const std::string& extra) {
        const fs::path png = temp_dir() / ("hierarchy-" + name + ".png");
        const RunResult r = run_viewer_x(
            quote(c.vtp.string()) + " --links " + quote(links.string()) +
            " --camera scene --size 200x200 --screenshot " + quote(png.string()) +
            " --select " + std::to_string(leaf) + " " + extra);
        EXPECT_EQ(r.status, 0) << name << ": " << r.err;
        return read_png(png);
    };
    const Image all = shot("all", c.links, "");
    const Image own = shot("own", c.links, "--keys l");
    const Image again = shot("again", c.links, "--keys ll");
    const Image old_own = shot("old", old, "");
    const Image old_toggled = shot("old-l", old, "--keys l");
    ASSERT_EQ(all.w, 200);
    EXPECT_GT(mean_abs_diff(all, own), 0.2) << "the ancestors' links are not drawn";
    EXPECT_LT(mean_abs_diff(all, again), 0.5) << "'l' twice is not the default";
    EXPECT_LT(mean_abs_diff(own, old_own), 0.5) << "an old links file draws more";
    EXPECT_LT(mean_abs_diff(own, old_toggled), 0.5);
}

// ------------------------------------------------------------ bad input ---

/// Exit status 2, one line on stderr naming the file, no VTK trace.
void expect_clean_failure(const RunResult& r, const fs::path& file) {
    EXPECT_EQ(r.status, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
    EXPECT_NE(r.err.find(file.filename().string()), std::string::npos) << r.err;
    for (const char* trace : {"ERROR: In", "ERR|", "vtkXML", "0x", "Warning"})
        EXPECT_EQ(r.err.find(trace), std::string::npos) << r.err;
}

TEST(ViewerBadInput, MissingEmptyCorruptOrNotASolution) {
    LCTS_REQUIRE_VIEWER();
    const fs::path d = temp_dir();
    const Mesh m = synthetic_cornell_box();
    const fs::path missing = d / "missing.vtp", empty = d / "empty.vtp",
                   garbage = d / "garbage.vtp", truncated = d / "truncated.vtp",
                   no_rad = d / "no-radiosity.vtu", no_rad_vtk = d / "no-radiosity.vtk",
                   wrong_ext = d / "solution.obj",
                   wrong_type = d / "grid-as-polydata.vtp",
                   garbage_vtk = d / "garbage.vtk";
    { std::ofstream{empty}; }
    std::ofstream(garbage) << "this is not VTK at all\n\x01\x02\x03";
    std::ofstream(garbage_vtk)
        << "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\n"
           "POINTS 1000 float\n1 2 3\n";
    write_mesh(truncated, m, Format::vtp);
    fs::resize_file(truncated, fs::file_size(truncated) / 2);
    write_mesh(no_rad, m, Format::vtu, false);
    write_mesh(no_rad_vtk, m, Format::legacy, false);
    write_mesh(wrong_ext, m, Format::vtp);
    write_mesh(wrong_type, m, Format::vtu);
    for (const fs::path& f : {missing, empty, garbage, garbage_vtk, truncated, no_rad,
                              no_rad_vtk, wrong_ext, wrong_type}) {
        SCOPED_TRACE(f.filename().string());
        expect_clean_failure(run_viewer_no_x(quote(f.string()) + " --screenshot " +
                                             quote((d / "never.png").string())),
                             f);
        EXPECT_FALSE(fs::exists(d / "never.png"));
    }
}

TEST(ViewerBadInput, BadLinksFile) {
    LCTS_REQUIRE_VIEWER();
    const fs::path d = temp_dir(), vtp = d / "ok.vtp", links = d / "not-links.vtp";
    const Mesh m = synthetic_cornell_box();
    write_mesh(vtp, m, Format::vtp);
    write_mesh(links, m, Format::vtp);  // polygons, no form factors
    expect_clean_failure(
        run_viewer_no_x(quote(vtp.string()) + " --links " + quote(links.string()) +
                        " --screenshot " + quote((d / "never.png").string())),
        links);
    // Oracle ranges must lie inside their flat array, and that array must exist
    const std::string ranges =
        "<DataArray type=\"Int64\" Name=\"oracle_first\" format=\"ascii\">0 1 2 "
        "3</DataArray>\n<DataArray type=\"Int32\" Name=\"oracle_count\" "
        "format=\"ascii\">1 1 1 1</DataArray>\n";
    auto candidates = [](int n) {
        std::string a =
            "<DataArray type=\"Int32\" Name=\"shaft_candidates\" "
            "NumberOfTuples=\"" +
            std::to_string(n) + "\" format=\"ascii\">";
        for (int i = 0; i < n; ++i) a += std::to_string(i) + " ";
        return a + "</DataArray>\n";
    };
    const fs::path short_flat = d / "short-candidates.links.vtp",
                   no_flat = d / "no-candidates.links.vtp",
                   good = d / "candidates.links.vtp";
    write_links(short_flat, m, ranges, candidates(3));
    write_links(no_flat, m, ranges);
    write_links(good, m, ranges, candidates(4));
    for (const fs::path& f : {short_flat, no_flat}) {
        SCOPED_TRACE(f.filename().string());
        expect_clean_failure(
            run_viewer_no_x(quote(vtp.string()) + " --links " + quote(f.string()) +
                            " --screenshot " + quote((d / "never.png").string())),
            f);
    }
    // The consistent one gets past reading (to the missing display)
    EXPECT_EQ(run_viewer_no_x(quote(vtp.string()) + " --links " + quote(good.string()) +
                              " --screenshot " + quote((d / "never.png").string()))
                  .status,
              1);
    // A good file without any display: one clear line, status 1, no crash
    const RunResult r = run_viewer_no_x(quote(vtp.string()) + " --screenshot " +
                                        quote((d / "never.png").string()));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
}

// Field data `element_parent` that is not the hierarchy of these elements:
// one clear line, status 2, before any window.
TEST(ViewerBadInput, BadElementParent) {
    LCTS_REQUIRE_VIEWER();
    const fs::path d = temp_dir(), vtp = d / "parents.vtp";
    const Mesh m = synthetic_cornell_box();
    write_mesh(vtp, m, Format::vtp);
    const std::size_t n = m.cells.size();
    auto parents = [](std::vector<std::string> v, const char* type = "Int32") {
        std::string a = std::string("<DataArray type=\"") + type +
                        "\" Name=\"element_parent\" NumberOfTuples=\"" +
                        std::to_string(v.size()) + "\" format=\"ascii\">";
        for (const std::string& p : v) a += p + " ";
        return a + "</DataArray>\n";
    };
    const std::vector<std::string> roots(n, "-1");
    auto with = [&](std::vector<std::pair<std::size_t, std::string>> changes) {
        std::vector<std::string> v = roots;
        for (const auto& [e, p] : changes) v[e] = p;
        return v;
    };
    const std::vector<std::pair<std::string, std::string>> bad = {
        {"short-for-links", parents({"-1", "-1", "-1"})},
        {"short-for-solution", parents({"-1", "-1", "-1", "-1", "-1"})},
        {"out-of-range", parents(with({{7, std::to_string(n + 5)}}))},
        {"below-minus-one", parents(with({{2, "-3"}}))},
        {"cycle", parents(with({{1, "2"}, {2, "3"}, {3, "1"}}))},
        {"not-an-id", parents(with({{3, "0.5"}}), "Float32")},
    };
    for (const auto& [name, field] : bad) {
        SCOPED_TRACE(name);
        const fs::path f = d / ("parents-" + name + ".links.vtp");
        write_links(f, m, "", field);
        expect_clean_failure(
            run_viewer_no_x(quote(vtp.string()) + " --links " + quote(f.string()) +
                            " --screenshot " + quote((d / "never.png").string())),
            f);
    }
    // A good one (the floor elements children of the light, say) gets past
    // reading, to the missing display
    const fs::path good = d / "parents-good.links.vtp";
    write_links(good, m, "", parents(with({{1, "0"}, {2, "0"}, {3, "1"}, {4, "3"}})));
    EXPECT_EQ(run_viewer_no_x(quote(vtp.string()) + " --links " + quote(good.string()) +
                              " --screenshot " + quote((d / "never.png").string()))
                  .status,
              1);
}

}  // namespace

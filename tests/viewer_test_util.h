#pragma once
// Shared by the viewer's unit and screenshot tests: a synthetic Cornell box
// written with VTK's own writers (XML PolyData, XML UnstructuredGrid, legacy
// POLYDATA), a links file over it with room for extra (possibly malformed)
// arrays, the Cornell box solved in-process with its links, and a temporary
// directory that is removed when every test passed.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "lcts/scene/load.h"
#include "radiosity/file_schema.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/solver.h"
#include "radiosity/vtp_writer.h"
#include "viewer/convex_hull.h"
#include "viewer/link_selection.h"

namespace viewer_test {

namespace fs = std::filesystem;
namespace schema = radiosity::schema;
using lcts::view::LinkIndex;
using lcts::view::LinkSelection;
using lcts::view::Point3;

// ------------------------------------------------------ temporary files ---

inline fs::path temp_dir_path() {
    return fs::temp_directory_path() /
           ("lcts-viewer-test-" + std::to_string(static_cast<long>(getpid())));
}

/// This process's directory for test files (created on first use).
inline fs::path temp_dir() {
    static const fs::path dir = [] {
        fs::create_directories(temp_dir_path());
        return temp_dir_path();
    }();
    return dir;
}

/// Removes the temporary files when every test passed; keeps them (and says
/// where) otherwise, so that failing screenshots can be looked at.
class TempCleanup : public ::testing::Environment {
  public:
    void TearDown() override {
        const fs::path d = temp_dir_path();
        if (!fs::exists(d)) return;
        if (::testing::UnitTest::GetInstance()->Passed()) {
            std::error_code ec;
            fs::remove_all(d, ec);
        } else {
            std::printf("viewer test files kept in %s\n", d.string().c_str());
        }
    }
};
inline const auto* const g_cleanup = ::testing::AddGlobalTestEnvironment(new TempCleanup);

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

inline Mesh synthetic_cornell_box() {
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

/// A named array of `components` components holding `values` (tuple-major).
template <class Array, class T>
vtkSmartPointer<Array> named_array(const char* name, int components,
                                   const std::vector<T>& values) {
    auto a = vtkSmartPointer<Array>::New();
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()) / components);
    for (std::size_t i = 0; i < values.size(); ++i)
        a->SetValue(static_cast<vtkIdType>(i), values[i]);
    return a;
}

/// One triple of every cell of `m`, as float32.
template <class Get>
vtkSmartPointer<vtkFloatArray> triples(const char* name, const Mesh& m, Get get) {
    std::vector<float> v;
    for (const Quad& q : m.cells)
        for (const double x : get(q)) v.push_back(static_cast<float>(x));
    return named_array<vtkFloatArray>(name, 3, v);
}

/// `m` as polydata with the arrays `radiosity solve` writes (see
/// radiosity/file_schema.h): cell data radiosity, emission, reflectance,
/// level, patch_id, element_id, point data radiosity. `with_radiosity`
/// false leaves both radiosity arrays out; `camera` (10 values) adds the
/// field-data camera.
inline vtkSmartPointer<vtkPolyData> mesh_polydata(
    const Mesh& m, bool with_radiosity = true, const std::vector<double>& camera = {}) {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    for (const Point3& p : m.points) points->InsertNextPoint(p.data());
    vtkNew<vtkCellArray> polys;
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
        const vtkIdType ids[4] = {
            static_cast<vtkIdType>(4 * c), static_cast<vtkIdType>(4 * c + 1),
            static_cast<vtkIdType>(4 * c + 2), static_cast<vtkIdType>(4 * c + 3)};
        polys->InsertNextCell(4, ids);
    }
    data->SetPoints(points);
    data->SetPolys(polys);
    vtkCellData* cd = data->GetCellData();
    if (with_radiosity) {
        cd->AddArray(
            triples(schema::kRadiosity, m, [](const Quad& q) { return q.radiosity; }));
        std::vector<float> per_point;
        for (const Quad& q : m.cells)
            for (int k = 0; k < 4; ++k)
                for (const double x : q.radiosity)
                    per_point.push_back(static_cast<float>(x));
        data->GetPointData()->AddArray(
            named_array<vtkFloatArray>(schema::kRadiosity, 3, per_point));
    }
    cd->AddArray(triples(schema::kEmission, m, [](const Quad& q) { return q.emission; }));
    cd->AddArray(
        triples(schema::kReflectance, m, [](const Quad& q) { return q.reflectance; }));
    cd->AddArray(named_array<vtkIntArray>(schema::kLevel, 1, m.level));
    cd->AddArray(named_array<vtkIntArray>(schema::kPatchId, 1, m.patch));
    std::vector<int> ids(m.cells.size());
    for (std::size_t c = 0; c < ids.size(); ++c) ids[c] = static_cast<int>(c);
    cd->AddArray(named_array<vtkIntArray>(schema::kElementId, 1, ids));
    if (!camera.empty()) {
        const std::vector<float> c(camera.begin(), camera.end());
        data->GetFieldData()->AddArray(
            named_array<vtkFloatArray>(schema::kCamera, static_cast<int>(c.size()), c));
    }
    return data;
}

/// The polygons of `poly` as an unstructured grid (quads) with its arrays.
inline vtkSmartPointer<vtkUnstructuredGrid> as_grid(vtkPolyData* poly) {
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    grid->SetPoints(poly->GetPoints());
    grid->Allocate(poly->GetNumberOfCells());
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < poly->GetNumberOfCells(); ++c) {
        poly->GetCellPoints(c, ids);
        grid->InsertNextCell(VTK_QUAD, ids);
    }
    grid->GetCellData()->ShallowCopy(poly->GetCellData());
    grid->GetPointData()->ShallowCopy(poly->GetPointData());
    grid->GetFieldData()->ShallowCopy(poly->GetFieldData());
    return grid;
}

enum class Format { vtp, vtu, legacy };

/// Writes `data` (ASCII, so that truncating the file breaks it mid-array) as
/// XML PolyData, XML UnstructuredGrid (of quads) or legacy POLYDATA,
/// whatever the file's extension says. False when VTK's writer failed.
inline bool write_polydata(const fs::path& file, vtkPolyData* data,
                           Format format = Format::vtp) {
    switch (format) {
        case Format::vtp: {
            vtkNew<vtkXMLPolyDataWriter> w;
            w->SetFileName(file.string().c_str());
            w->SetInputData(data);
            w->SetDataModeToAscii();
            return w->Write() == 1;
        }
        case Format::vtu: {
            vtkNew<vtkXMLUnstructuredGridWriter> w;
            w->SetFileName(file.string().c_str());
            w->SetInputData(as_grid(data));
            w->SetDataModeToAscii();
            return w->Write() == 1;
        }
        case Format::legacy: {
            vtkNew<vtkPolyDataWriter> w;
            w->SetFileName(file.string().c_str());
            w->SetInputData(data);
            w->SetFileTypeToASCII();
            return w->Write() == 1;
        }
    }
    return false;
}

/// Writes the synthetic mesh `m` (see mesh_polydata()) in `format`.
inline void write_mesh(const fs::path& file, const Mesh& m, Format format,
                       bool with_radiosity = true,
                       const std::vector<double>& camera = {}) {
    ASSERT_TRUE(write_polydata(file, mesh_polydata(m, with_radiosity, camera), format))
        << file;
}

/// Adds arrays to a links file before it is written (well-formed or not).
using LinksExtra = std::function<void(vtkPolyData*)>;

/// The links from the light (element 0) to every floor element (1–4), from
/// centre to centre, as polydata lines with form_factor, visibility,
/// source_element and receiver_element; `extra` adds more.
inline vtkSmartPointer<vtkPolyData> links_polydata(const Mesh& m,
                                                   const LinksExtra& extra = {}) {
    auto centre = [&](std::size_t c) {
        Point3 r{0, 0, 0};
        for (const Point3& p : m.cells[c].v)
            for (int k = 0; k < 3; ++k) r[k] += p[k] / 4.0;
        return r;
    };
    auto data = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    vtkNew<vtkCellArray> lines;
    for (int l = 0; l < 4; ++l) {
        const vtkIdType a = points->InsertNextPoint(centre(0).data());
        const vtkIdType b = points->InsertNextPoint(centre(1 + l).data());
        const vtkIdType seg[2] = {a, b};
        lines->InsertNextCell(2, seg);
    }
    data->SetPoints(points);
    data->SetLines(lines);
    vtkCellData* cd = data->GetCellData();
    cd->AddArray(named_array<vtkFloatArray>(
        schema::kFormFactor, 1, std::vector<float>{0.02f, 0.04f, 0.01f, 0.03f}));
    cd->AddArray(named_array<vtkFloatArray>(schema::kVisibility, 1,
                                            std::vector<float>{1.0f, 0.5f, 1.0f, 0.0f}));
    cd->AddArray(named_array<vtkIntArray>(schema::kSourceElement, 1,
                                          std::vector<int>{0, 0, 0, 0}));
    cd->AddArray(named_array<vtkIntArray>(schema::kReceiverElement, 1,
                                          std::vector<int>{1, 2, 3, 4}));
    if (extra) extra(data);
    return data;
}

/// Writes links_polydata(m, extra) as XML PolyData.
inline void write_links(const fs::path& file, const Mesh& m,
                        const LinksExtra& extra = {}) {
    ASSERT_TRUE(write_polydata(file, links_polydata(m, extra))) << file;
}

/// Extra links arrays: one oracle-detail entry per link (ranges 0..3).
inline void add_detail_ranges(vtkPolyData* links) {
    links->GetCellData()->AddArray(named_array<vtkTypeInt64Array>(
        schema::kDetailFirst, 1, std::vector<std::int64_t>{0, 1, 2, 3}));
    links->GetCellData()->AddArray(
        named_array<vtkIntArray>(schema::kDetailCount, 1, std::vector<int>{1, 1, 1, 1}));
}

/// Extra links arrays: field data `shaft_candidates` 0, 1, …, n − 1.
inline void add_detail_primitives(vtkPolyData* links, int n) {
    std::vector<int> v(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = i;
    links->GetFieldData()->AddArray(
        named_array<vtkIntArray>(schema::kDetailPrimitives, 1, v));
}

/// Extra links arrays: field data `element_parent` (int32 or, with
/// `as_float`, float32).
inline void add_element_parent(vtkPolyData* links, const std::vector<double>& parent,
                               bool as_float = false) {
    if (as_float)
        links->GetFieldData()->AddArray(named_array<vtkFloatArray>(
            schema::kElementParent, 1, std::vector<float>(parent.begin(), parent.end())));
    else
        links->GetFieldData()->AddArray(named_array<vtkIntArray>(
            schema::kElementParent, 1, std::vector<int>(parent.begin(), parent.end())));
}

// ------------------------------------------------ a solved hierarchy ---

/// The Cornell box solved coarsely in this process, written as solution and
/// links files in the test's directory.
struct SolvedCornell {
    radiosity::Solution sol;
    fs::path vtp, links;
};

inline const SolvedCornell& solved_cornell() {
    static const SolvedCornell c = [] {
        const lcts::Scene scene =
            lcts::load_scene(fs::path(LCTS_SOURCE_DIR) / "scenes" / "cornell-box.obj");
        radiosity::SolverParams p;
        p.eps = 1e-3;  // a few thousand links, at every level
        p.min_area = 1e-3;
        SolvedCornell out{radiosity::solve(scene, p), temp_dir() / "hierarchy.vtp",
                          temp_dir() / "hierarchy.links.vtp"};
        radiosity::write_vtp(out.vtp, scene, out.sol,
                             radiosity::build_leaf_mesh(out.sol));
        radiosity::write_links_vtp(out.links, out.sol);
        return out;
    }();
    return c;
}

inline vtkSmartPointer<vtkPolyData> read_polydata(const fs::path& file) {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(file.string().c_str());
    reader->Update();
    return reader->GetOutput();
}

/// The links file's index, as the viewer builds it from the file's arrays.
inline LinkIndex index_of_file(const fs::path& links) {
    const auto data = read_polydata(links);
    std::vector<long long> source, receiver, parent;
    vtkDataArray* s = data->GetCellData()->GetArray(schema::kSourceElement);
    vtkDataArray* r = data->GetCellData()->GetArray(schema::kReceiverElement);
    for (vtkIdType l = 0; l < data->GetNumberOfCells(); ++l) {
        source.push_back(static_cast<long long>(s->GetComponent(l, 0)));
        receiver.push_back(static_cast<long long>(r->GetComponent(l, 0)));
    }
    if (vtkDataArray* p = data->GetFieldData()->GetArray(schema::kElementParent))
        for (vtkIdType e = 0; e < p->GetNumberOfTuples(); ++e)
            parent.push_back(static_cast<long long>(p->GetComponent(e, 0)));
    return LinkIndex(source, receiver, parent);
}

// --------------------------------------------------------- bad input ---

/// Writes the bad solution files of the tests into `d`: missing, empty,
/// garbage, truncated XML and legacy files, no radiosity (.vtu and .vtk), an
/// unknown extension, an unstructured grid named .vtp.
inline std::vector<fs::path> write_bad_solutions(const fs::path& d, const Mesh& m) {
    const fs::path missing = d / "missing.vtp", empty = d / "empty.vtp",
                   garbage = d / "garbage.vtp", truncated = d / "truncated.vtp",
                   no_rad = d / "no-radiosity.vtu", no_rad_vtk = d / "no-radiosity.vtk",
                   wrong_ext = d / "solution.obj",
                   wrong_type = d / "grid-as-polydata.vtp",
                   truncated_vtk = d / "truncated.vtk";
    fs::remove(missing);
    {
        std::FILE* f = std::fopen(empty.c_str(), "wb");
        if (f) std::fclose(f);
    }
    if (std::FILE* f = std::fopen(garbage.c_str(), "wb")) {
        std::fputs("this is not VTK at all\n\x01\x02\x03", f);
        std::fclose(f);
    }
    write_mesh(truncated, m, Format::vtp);
    fs::resize_file(truncated, fs::file_size(truncated) / 2);
    // A legacy file cut short
    write_mesh(truncated_vtk, m, Format::legacy);
    fs::resize_file(truncated_vtk, fs::file_size(truncated_vtk) / 8);
    write_mesh(no_rad, m, Format::vtu, false);
    write_mesh(no_rad_vtk, m, Format::legacy, false);
    write_mesh(wrong_ext, m, Format::vtp);
    write_mesh(wrong_type, m, Format::vtu);
    return {missing, empty,      garbage,   truncated_vtk, truncated,
            no_rad,  no_rad_vtk, wrong_ext, wrong_type};
}

/// A links file over the synthetic mesh: its name and extra arrays; for a
/// bad one, whether the problem shows only against the solution
/// (check_links_match) rather than in the file alone.
struct LinksCase {
    std::string name;
    LinksExtra extra;
    bool only_against_solution = false;
};

/// Malformed oracle ranges (outside their flat array, or with no flat array)
/// and `element_parent` fields that are no hierarchy of the mesh's `n`
/// elements.
inline std::vector<LinksCase> bad_links(std::size_t n) {
    const std::vector<double> roots(n, -1.0);
    auto with = [roots](std::vector<std::pair<std::size_t, double>> changes) {
        std::vector<double> v = roots;
        for (const auto& [e, p] : changes) v[e] = p;
        return v;
    };
    auto parents = [](std::vector<double> v, bool as_float = false) -> LinksExtra {
        return [v, as_float](vtkPolyData* l) { add_element_parent(l, v, as_float); };
    };
    return {
        {"short-candidates",
         [](vtkPolyData* l) {
             add_detail_ranges(l);
             add_detail_primitives(l, 3);
         }},
        {"no-candidates", [](vtkPolyData* l) { add_detail_ranges(l); }},
        {"parents-short-for-links", parents({-1, -1, -1})},
        {"parents-short-for-solution", parents({-1, -1, -1, -1, -1}), true},
        {"parents-out-of-range", parents(with({{7, static_cast<double>(n + 5)}}))},
        {"parents-below-minus-one", parents(with({{2, -3}}))},
        {"parents-cycle", parents(with({{1, 2}, {2, 3}, {3, 1}}))},
        {"parents-not-an-id", parents(with({{3, 0.5}}), true)},
    };
}

/// Good links files with details or a hierarchy (the floor elements children
/// of the light, say).
inline std::vector<LinksCase> good_links(std::size_t n) {
    std::vector<double> v(n, -1.0);
    v[1] = 0;
    v[2] = 0;
    v[3] = 1;
    v[4] = 3;
    return {{"candidates",
             [](vtkPolyData* l) {
                 add_detail_ranges(l);
                 add_detail_primitives(l, 4);
             }},
            {"parents-good", [v](vtkPolyData* l) { add_element_parent(l, v); }}};
}

}  // namespace viewer_test

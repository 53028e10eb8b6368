// The solution file as VTK's own reader (and so ParaView) sees it: schema
// version, array names, components and their names, units, the active
// scalars, value ranges, name tables and the camera, checked against the
// solution they came from.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>

#include "lcts/scene/load.h"
#include "radiosity/exposure.h"
#include "radiosity/file_schema.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/vtp_writer.h"

namespace radiosity {
namespace {

namespace fs = std::filesystem;

struct Written {
    lcts::Scene scene;
    Solution sol;
    vtkSmartPointer<vtkPolyData> data;
};

const Written& cornell() {
    static const Written w = [] {
        Written out;
        out.scene =
            lcts::load_scene(fs::path(LCTS_SOURCE_DIR) / "scenes/cornell-box.obj");
        SolverParams p;
        p.eps = 1e-3;
        out.sol = solve(out.scene, p);
        const fs::path path = fs::temp_directory_path() /
                              ("vtp_writer_test_" + std::to_string(::getpid()) + ".vtp");
        write_vtp(path, out.scene, out.sol, build_leaf_mesh(out.sol));
        vtkNew<vtkXMLPolyDataReader> reader;
        reader->SetFileName(path.string().c_str());
        reader->Update();
        out.data = reader->GetOutput();
        fs::remove(path);
        return out;
    }();
    return w;
}

vtkDataArray* cell(const char* name) {
    return cornell().data->GetCellData()->GetArray(name);
}

TEST(SolutionFile, VersionArraysComponentsAndNames) {
    vtkPolyData* d = cornell().data;
    ASSERT_EQ(d->GetNumberOfCells(), static_cast<vtkIdType>(cornell().sol.stats.leaves));
    vtkDataArray* version = d->GetFieldData()->GetArray(schema::kVersionKey);
    ASSERT_TRUE(version);
    EXPECT_EQ(version->GetComponent(0, 0), schema::kVersion);

    for (const char* name : {schema::kRadiosity, schema::kEmission, schema::kReflectance,
                             schema::kIrradiance}) {
        vtkDataArray* a = cell(name);
        ASSERT_TRUE(a) << name;
        ASSERT_EQ(a->GetNumberOfComponents(), 3) << name;
        for (int k = 0; k < 3; ++k) {
            ASSERT_TRUE(a->GetComponentName(k)) << name;
            EXPECT_STREQ(a->GetComponentName(k), schema::kComponentNames[k]) << name;
        }
    }
    for (const char* name :
         {schema::kLuminance, schema::kDisplayLuminance, schema::kArea, schema::kLevel,
          schema::kPatchId, schema::kPrimitiveId, schema::kElementId, schema::kSurfaceId,
          schema::kMaterialId}) {
        ASSERT_TRUE(cell(name)) << name;
        EXPECT_EQ(cell(name)->GetNumberOfComponents(), 1) << name;
    }
    for (const char* name :
         {schema::kRadiosity, schema::kLuminance, schema::kDisplayLuminance})
        ASSERT_TRUE(d->GetPointData()->GetArray(name)) << name;

    // The first view of ParaView colours by the active scalars
    ASSERT_TRUE(d->GetCellData()->GetScalars());
    EXPECT_STREQ(d->GetCellData()->GetScalars()->GetName(), schema::kDisplayLuminance);
    ASSERT_TRUE(d->GetPointData()->GetScalars());
    EXPECT_STREQ(d->GetPointData()->GetScalars()->GetName(), schema::kDisplayLuminance);

    auto* units =
        vtkStringArray::SafeDownCast(d->GetFieldData()->GetAbstractArray(schema::kUnits));
    ASSERT_TRUE(units);
    ASSERT_EQ(units->GetNumberOfComponents(), 2);
    std::map<std::string, std::string> unit;
    for (vtkIdType t = 0; t < units->GetNumberOfTuples(); ++t)
        unit[units->GetValue(2 * t)] = units->GetValue(2 * t + 1);
    EXPECT_EQ(unit[schema::kRadiosity], "W/m^2");
    EXPECT_EQ(unit[schema::kIrradiance], "W/m^2");
    EXPECT_EQ(unit[schema::kLuminance], "W/m^2");
    EXPECT_EQ(unit[schema::kArea], "scene_unit^2");
    EXPECT_EQ(unit[schema::kDisplayLuminance], "1");

    vtkDataArray* camera = d->GetFieldData()->GetArray(schema::kCamera);
    ASSERT_TRUE(camera);
    ASSERT_EQ(camera->GetNumberOfComponents(), 10);
    const lcts::Camera& c = *cornell().scene.camera;
    for (int k = 0; k < 3; ++k) {
        EXPECT_FLOAT_EQ(camera->GetComponent(0, k), c.from[k]);
        EXPECT_FLOAT_EQ(camera->GetComponent(0, 3 + k), c.at[k]);
        EXPECT_FLOAT_EQ(camera->GetComponent(0, 6 + k), c.up[k]);
    }
    EXPECT_FLOAT_EQ(camera->GetComponent(0, 9), c.angle);
}

TEST(SolutionFile, SurfaceAndMaterialNamesOfEveryCell) {
    vtkPolyData* d = cornell().data;
    auto* surfaces = vtkStringArray::SafeDownCast(
        d->GetFieldData()->GetAbstractArray(schema::kSurfaceNames));
    auto* materials = vtkStringArray::SafeDownCast(
        d->GetFieldData()->GetAbstractArray(schema::kMaterialNames));
    ASSERT_TRUE(surfaces);
    ASSERT_TRUE(materials);
    const lcts::Scene& scene = cornell().scene;
    std::map<std::string, int> cells_of_surface;
    for (vtkIdType c = 0; c < d->GetNumberOfCells(); ++c) {
        const auto prim =
            static_cast<std::uint32_t>(cell(schema::kPrimitiveId)->GetComponent(c, 0));
        const auto s =
            static_cast<vtkIdType>(cell(schema::kSurfaceId)->GetComponent(c, 0));
        const auto m =
            static_cast<vtkIdType>(cell(schema::kMaterialId)->GetComponent(c, 0));
        ASSERT_GE(s, 0);
        ASSERT_LT(s, surfaces->GetNumberOfValues());
        ASSERT_LT(m, materials->GetNumberOfValues());
        EXPECT_EQ(surfaces->GetValue(s), scene.group_names[scene.prim_group[prim]]) << c;
        EXPECT_EQ(materials->GetValue(m), scene.material_of(prim).name) << c;
        ++cells_of_surface[surfaces->GetValue(s)];
    }
    for (const char* name : {"floor", "ceiling", "light", "back_wall", "red_wall",
                             "green_wall", "short_block", "tall_block"})
        EXPECT_GT(cells_of_surface[name], 0) << name;
}

TEST(SolutionFile, ValuesMatchTheSolution) {
    vtkPolyData* d = cornell().data;
    const Solution& sol = cornell().sol;
    double area = 0.0;
    std::vector<std::pair<double, double>> shown_area;  // non-emitting cells
    for (vtkIdType c = 0; c < d->GetNumberOfCells(); ++c) {
        const Element& e = sol.elements[static_cast<std::size_t>(
            cell(schema::kElementId)->GetComponent(c, 0))];
        double b[3], em[3], rho[3], h[3];
        cell(schema::kRadiosity)->GetTuple(c, b);
        cell(schema::kEmission)->GetTuple(c, em);
        cell(schema::kReflectance)->GetTuple(c, rho);
        cell(schema::kIrradiance)->GetTuple(c, h);
        for (int k = 0; k < 3; ++k) {
            EXPECT_FLOAT_EQ(b[k], e.radiosity[k]);
            EXPECT_FLOAT_EQ(h[k], e.irradiance[k]);
            // The radiosity equation of the leaf: B = E + ρ·H
            EXPECT_NEAR(b[k], em[k] + rho[k] * h[k], 1e-3 * b[k] + 1e-6) << c;
        }
        const double l = cell(schema::kLuminance)->GetComponent(c, 0);
        EXPECT_NEAR(l, luminance(b[0], b[1], b[2]), 1e-5 * l);
        const double shown = cell(schema::kDisplayLuminance)->GetComponent(c, 0);
        EXPECT_GE(shown, 0.0);
        EXPECT_LE(shown, 1.0);
        const double a = cell(schema::kArea)->GetComponent(c, 0);
        EXPECT_FLOAT_EQ(a, e.area);
        area += a;
        if (std::max({em[0], em[1], em[2]}) > 0.0)
            EXPECT_EQ(shown, 1.0) << "the light shows at full brightness";
        else
            shown_area.emplace_back(shown, a);
    }
    EXPECT_NEAR(area, sol.total_area, 1e-4 * sol.total_area);
    // Not swamped by the light: the exposure maps the area-weighted 95th
    // percentile of the lit surfaces to 0.9, and their median is well lit
    std::sort(shown_area.begin(), shown_area.end());
    double lit = 0.0;
    for (const auto& sa : shown_area) lit += sa.second;
    double acc = 0.0, median = -1.0, p95 = -1.0;
    for (const auto& [shown, a] : shown_area) {
        acc += a;
        if (median < 0.0 && acc >= 0.5 * lit) median = shown;
        if (p95 < 0.0 && acc >= 0.95 * lit) p95 = shown;
    }
    EXPECT_NEAR(p95, 0.9, 1e-3);
    EXPECT_GT(median, 0.2);
    vtkDataArray* point_shown = d->GetPointData()->GetArray(schema::kDisplayLuminance);
    double range[2];
    point_shown->GetRange(range);
    EXPECT_GE(range[0], 0.0);
    EXPECT_EQ(range[1], 1.0);
}

}  // namespace
}  // namespace radiosity

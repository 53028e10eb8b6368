#include "radiosity/vtp_writer.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <initializer_list>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lcts/util/output_files.h"
#include "lcts/visibility/oracle.h"
#include "radiosity/exposure.h"
#include "radiosity/file_schema.h"
#include "radiosity/picture.h"

namespace radiosity {
namespace {

using lcts::Vec3;

// The VTK XML PolyData file of `data`, made in memory (the caller writes it
// with every write checked).
std::string polydata_bytes(vtkPolyData* data) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetWriteToOutputString(true);
    writer->SetInputData(data);
    writer->SetDataModeToAppended();
    writer->SetCompressorTypeToZLib();
    if (writer->Write() != 1 || writer->GetErrorCode() != 0)
        throw std::runtime_error("cannot encode a VTK PolyData file");
    return writer->GetOutputString();
}

vtkNew<vtkFloatArray> float_array(const char* name, int components, vtkIdType n) {
    vtkNew<vtkFloatArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(n);
    return a;
}

// A 3-component float array with components named R, G, B.
vtkNew<vtkFloatArray> colour_array(const char* name, vtkIdType n) {
    auto a = float_array(name, 3, n);
    for (int k = 0; k < 3; ++k) a->SetComponentName(k, schema::kComponentNames[k]);
    return a;
}

vtkNew<vtkStringArray> string_array(const char* name,
                                    const std::vector<std::string>& values) {
    vtkNew<vtkStringArray> a;
    a->SetName(name);
    for (const std::string& v : values) a->InsertNextValue(v);
    return a;
}

// The surface of every primitive: its OBJ object name, else its group name,
// as an index into `names` (−1 for neither).
struct SurfaceNames {
    std::vector<std::string> names;
    std::vector<int> of_primitive;
};

SurfaceNames surface_names(const lcts::Scene& scene) {
    SurfaceNames s;
    s.of_primitive.assign(scene.primitive_count(), -1);
    std::map<std::string, int> index;
    for (std::uint32_t prim = 0; prim < scene.primitive_count(); ++prim) {
        const std::string* name = nullptr;
        if (prim < scene.prim_object.size() && scene.prim_object[prim] != lcts::kNoName)
            name = &scene.object_names[scene.prim_object[prim]];
        else if (prim < scene.prim_group.size() &&
                 scene.prim_group[prim] != lcts::kNoName)
            name = &scene.group_names[scene.prim_group[prim]];
        if (name == nullptr) continue;
        const auto [it, fresh] =
            index.try_emplace(*name, static_cast<int>(s.names.size()));
        if (fresh) s.names.push_back(*name);
        s.of_primitive[prim] = it->second;
    }
    return s;
}

vtkNew<vtkIntArray> int_array(const char* name, vtkIdType n) {
    vtkNew<vtkIntArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(1);
    a->SetNumberOfTuples(n);
    return a;
}

vtkNew<vtkUnsignedCharArray> byte_array(const char* name, vtkIdType n) {
    vtkNew<vtkUnsignedCharArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(n);
    return a;
}

// The links' details (Link::detail) as per-link ranges into flat field-data
// arrays (file_schema.h); nothing when no link has details.
void add_link_details(vtkPolyData* data, const Solution& sol) {
    std::size_t links = 0, with = 0, cells = 0, prims = 0;
    for (const auto& list : sol.links)
        for (const Link& l : list) {
            ++links;
            if (!l.detail) continue;
            ++with;
            cells += l.detail->cells.size();
            prims += l.detail->primitives.size();
        }
    if (with == 0) return;
    if (cells > 0 && prims > 0)
        throw std::logic_error("write_links_vtp: details with both cells and primitives");
    const bool by_cells = cells > 0 || prims == 0;
    vtkNew<vtkTypeInt64Array> first;
    first->SetName(schema::kDetailFirst);
    first->SetNumberOfTuples(static_cast<vtkIdType>(links));
    auto count = int_array(schema::kDetailCount, static_cast<vtkIdType>(links));
    const auto n_cells = static_cast<vtkIdType>(cells);
    auto boxes = float_array(schema::kDetailCellBoxes, 6, n_cells);
    vtkNew<vtkIntArray> nodes;
    nodes->SetName(schema::kDetailCellNodes);
    nodes->SetNumberOfComponents(2);
    nodes->SetNumberOfTuples(n_cells);
    auto kinds = byte_array(schema::kDetailCellKinds, n_cells);
    auto ids = int_array(schema::kDetailPrimitives, static_cast<vtkIdType>(prims));
    auto roles = byte_array(schema::kDetailPrimitiveRoles, static_cast<vtkIdType>(prims));
    vtkIdType link = 0, cell = 0, prim = 0;
    for (const auto& list : sol.links) {
        for (const Link& l : list) {
            const lcts::OracleDetail* d = l.detail.get();
            first->SetValue(link, by_cells ? cell : prim);
            count->SetValue(
                link, d ? static_cast<int>(d->cells.size() + d->primitives.size()) : 0);
            ++link;
            if (d == nullptr) continue;
            for (const lcts::DetailCell& c : d->cells) {
                for (int k = 0; k < 3; ++k) {
                    boxes->SetComponent(cell, k, c.box.lo[k]);
                    boxes->SetComponent(cell, 3 + k, c.box.hi[k]);
                }
                nodes->SetComponent(cell, 0, static_cast<double>(c.node));
                nodes->SetComponent(cell, 1, static_cast<double>(c.last));
                kinds->SetValue(cell, static_cast<unsigned char>(c.kind));
                ++cell;
            }
            for (const lcts::DetailPrimitive& p : d->primitives) {
                ids->SetValue(prim, static_cast<int>(p.prim));
                roles->SetValue(prim, static_cast<unsigned char>(p.role));
                ++prim;
            }
        }
    }
    data->GetCellData()->AddArray(first);
    data->GetCellData()->AddArray(count);
    vtkFieldData* fd = data->GetFieldData();
    if (by_cells) {
        fd->AddArray(boxes);
        fd->AddArray(nodes);
        fd->AddArray(kinds);
    } else {
        fd->AddArray(ids);
        fd->AddArray(roles);
    }
}

}  // namespace

std::string solution_vtp(const lcts::Scene& scene, const Solution& sol,
                         const LeafMesh& mesh) {
    const double exposure = solution_exposure(sol, mesh);
    auto display = [exposure](double l) {
        return static_cast<float>(std::clamp(l * exposure, 0.0, 1.0));
    };

    // Points and their vertex values
    const auto np = static_cast<vtkIdType>(mesh.points.size());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(np);
    auto prad = colour_array(schema::kRadiosity, np);
    auto plum = float_array(schema::kLuminance, 1, np);
    auto pdisplay = float_array(schema::kDisplayLuminance, 1, np);
    for (vtkIdType i = 0; i < np; ++i) {
        const Vec3& p = mesh.points[static_cast<std::size_t>(i)];
        const Vec3& b = mesh.point_radiosity[static_cast<std::size_t>(i)];
        points->SetPoint(i, p.x(), p.y(), p.z());
        for (int c = 0; c < 3; ++c) prad->SetComponent(i, c, b[c]);
        const double l = luminance(b.x(), b.y(), b.z());
        plum->SetValue(i, static_cast<float>(l));
        pdisplay->SetValue(i, display(l));
    }

    // One cell per leaf
    const SurfaceNames names = surface_names(scene);
    const auto n = static_cast<vtkIdType>(mesh.leaves.size());
    vtkNew<vtkCellArray> polys;
    auto rad = colour_array(schema::kRadiosity, n);
    auto emi = colour_array(schema::kEmission, n);
    auto rho = colour_array(schema::kReflectance, n);
    auto irr = colour_array(schema::kIrradiance, n);
    auto lum = float_array(schema::kLuminance, 1, n);
    auto shown = float_array(schema::kDisplayLuminance, 1, n);
    auto area = float_array(schema::kArea, 1, n);
    auto level = int_array(schema::kLevel, n);
    auto patch = int_array(schema::kPatchId, n);
    auto prim = int_array(schema::kPrimitiveId, n);
    auto elem = int_array(schema::kElementId, n);
    auto surface = int_array(schema::kSurfaceId, n);
    auto material = int_array(schema::kMaterialId, n);
    for (vtkIdType c = 0; c < n; ++c) {
        const std::uint32_t id = mesh.leaves[static_cast<std::size_t>(c)];
        const Element& e = sol.elements[id];
        const InputPatch& p = sol.patches[e.patch];
        vtkIdType ids[4];
        for (int k = 0; k < e.count; ++k)
            ids[k] = mesh.cells[static_cast<std::size_t>(c)][k];
        polys->InsertNextCell(e.count, ids);
        for (int k = 0; k < 3; ++k) {
            rad->SetComponent(c, k, e.radiosity[k]);
            emi->SetComponent(c, k, p.emission[k]);
            rho->SetComponent(c, k, p.reflectance[k]);
            irr->SetComponent(c, k, e.irradiance[k]);
        }
        const double l = luminance(e.radiosity.x(), e.radiosity.y(), e.radiosity.z());
        lum->SetValue(c, static_cast<float>(l));
        shown->SetValue(c, display(l));
        area->SetValue(c, e.area);
        level->SetValue(c, e.level);
        patch->SetValue(c, static_cast<int>(e.patch));
        prim->SetValue(c, static_cast<int>(p.prim));
        elem->SetValue(c, static_cast<int>(id));
        surface->SetValue(c, names.of_primitive[p.prim]);
        material->SetValue(c, static_cast<int>(p.material));
    }
    vtkNew<vtkPolyData> data;
    data->SetPoints(points);
    data->SetPolys(polys);
    vtkCellData* cd = data->GetCellData();
    for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{
             rad, emi, rho, irr, lum, area, level, patch, prim, elem, surface, material})
        cd->AddArray(a);
    cd->SetScalars(shown);
    data->GetPointData()->AddArray(prad);
    data->GetPointData()->AddArray(plum);
    data->GetPointData()->SetScalars(pdisplay);

    // Field data: version, names, units, exposure, camera
    vtkFieldData* fd = data->GetFieldData();
    auto version = int_array(schema::kVersionKey, 1);
    version->SetValue(0, schema::kVersion);
    fd->AddArray(version);
    fd->AddArray(string_array(schema::kSurfaceNames, names.names));
    std::vector<std::string> materials;
    for (const lcts::Material& m : scene.materials) materials.push_back(m.name);
    fd->AddArray(string_array(schema::kMaterialNames, materials));
    vtkNew<vtkStringArray> units;
    units->SetName(schema::kUnits);
    units->SetNumberOfComponents(2);
    const std::pair<const char*, const char*> unit_of[] = {
        {schema::kRadiosity, schema::kUnitRadiometric},
        {schema::kEmission, schema::kUnitRadiometric},
        {schema::kIrradiance, schema::kUnitRadiometric},
        {schema::kLuminance, schema::kUnitRadiometric},
        {schema::kReflectance, schema::kUnitNone},
        {schema::kDisplayLuminance, schema::kUnitNone},
        {schema::kArea, schema::kUnitArea}};
    for (const auto& [name, unit] : unit_of) {
        units->InsertNextValue(name);
        units->InsertNextValue(unit);
    }
    fd->AddArray(units);
    vtkNew<vtkDoubleArray> exposure_value;
    exposure_value->SetName(schema::kExposure);
    exposure_value->InsertNextValue(exposure);
    fd->AddArray(exposure_value);
    if (scene.camera) {
        const lcts::Camera& camera = *scene.camera;
        auto cam = float_array(schema::kCamera, 10, 1);
        for (int k = 0; k < 3; ++k) {
            cam->SetComponent(0, k, camera.from[k]);
            cam->SetComponent(0, 3 + k, camera.at[k]);
            cam->SetComponent(0, 6 + k, camera.up[k]);
        }
        cam->SetComponent(0, 9, camera.angle);
        fd->AddArray(cam);
    }
    return polydata_bytes(data);
}

std::string links_vtp(const Solution& sol) {
    std::size_t count = 0;
    for (const auto& l : sol.links) count += l.size();
    const auto n = static_cast<vtkIdType>(count);
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(2 * n);
    vtkNew<vtkCellArray> lines;
    auto ff = float_array(schema::kFormFactor, 1, n);
    auto vis = float_array(schema::kVisibility, 1, n);
    auto src = int_array(schema::kSourceElement, n);
    auto rcv = int_array(schema::kReceiverElement, n);
    // The two elements' corners (a triangle's fourth corner is NaN), so that a
    // viewer can draw the shaft of a link between interior elements too.
    auto src_poly = float_array(schema::kSourcePolygon, 12, n);
    auto rcv_poly = float_array(schema::kReceiverPolygon, 12, n);
    auto set_polygon = [](vtkFloatArray* a, vtkIdType cell, const Element& e) {
        for (int k = 0; k < 4; ++k)
            for (int d = 0; d < 3; ++d)
                a->SetComponent(
                    cell, 3 * k + d,
                    k < e.count ? e.v[k][d] : std::numeric_limits<float>::quiet_NaN());
    };
    vtkIdType c = 0;
    for (std::size_t r = 0; r < sol.links.size(); ++r) {
        for (const Link& l : sol.links[r]) {
            const Vec3& a = sol.elements[l.source].centre;
            const Vec3& b = sol.elements[r].centre;
            points->SetPoint(2 * c, a.x(), a.y(), a.z());
            points->SetPoint(2 * c + 1, b.x(), b.y(), b.z());
            const vtkIdType ids[2] = {2 * c, 2 * c + 1};
            lines->InsertNextCell(2, ids);
            ff->SetValue(c, l.form_factor);
            vis->SetValue(c, l.visibility);
            src->SetValue(c, static_cast<int>(l.source));
            rcv->SetValue(c, static_cast<int>(r));
            set_polygon(src_poly, c, sol.elements[l.source]);
            set_polygon(rcv_poly, c, sol.elements[r]);
            ++c;
        }
    }
    vtkNew<vtkPolyData> data;
    data->SetPoints(points);
    data->SetLines(lines);
    data->GetCellData()->AddArray(ff);
    data->GetCellData()->AddArray(vis);
    data->GetCellData()->AddArray(src);
    data->GetCellData()->AddArray(rcv);
    data->GetCellData()->AddArray(src_poly);
    data->GetCellData()->AddArray(rcv_poly);
    vtkNew<vtkStringArray> method;
    method->SetName(schema::kVisibilityMethod);
    method->InsertNextValue(std::string(lcts::method_name(sol.visibility)));
    data->GetFieldData()->AddArray(method);
    // The element hierarchy, so that a viewer can gather the links of a
    // leaf's ancestors: most of what a leaf receives arrives through them.
    auto parent =
        int_array(schema::kElementParent, static_cast<vtkIdType>(sol.elements.size()));
    for (std::size_t e = 0; e < sol.elements.size(); ++e)
        parent->SetValue(static_cast<vtkIdType>(e), sol.elements[e].parent);
    data->GetFieldData()->AddArray(parent);
    add_link_details(data, sol);
    return polydata_bytes(data);
}

void write_vtp(const std::filesystem::path& path, const lcts::Scene& scene,
               const Solution& sol, const LeafMesh& mesh) {
    lcts::write_file_atomically(path, solution_vtp(scene, sol, mesh));
}

void write_links_vtp(const std::filesystem::path& path, const Solution& sol) {
    lcts::write_file_atomically(path, links_vtp(sol));
}

}  // namespace radiosity

#include "radiosity/vtp_writer.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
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

#include <limits>
#include <stdexcept>
#include <string>

#include "lcts/util/output_files.h"
#include "lcts/visibility/oracle.h"
#include "radiosity/file_schema.h"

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

std::string solution_vtp(const Solution& sol, const LeafMesh& mesh,
                         const std::optional<lcts::Camera>& camera) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.points.size()));
    auto prad =
        float_array(schema::kRadiosity, 3, static_cast<vtkIdType>(mesh.points.size()));
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        const Vec3& p = mesh.points[i];
        points->SetPoint(static_cast<vtkIdType>(i), p.x(), p.y(), p.z());
        for (int c = 0; c < 3; ++c)
            prad->SetComponent(static_cast<vtkIdType>(i), c, mesh.point_radiosity[i][c]);
    }
    const auto n = static_cast<vtkIdType>(mesh.leaves.size());
    vtkNew<vtkCellArray> polys;
    auto rad = float_array(schema::kRadiosity, 3, n);
    auto emi = float_array(schema::kEmission, 3, n);
    auto rho = float_array(schema::kReflectance, 3, n);
    auto level = int_array(schema::kLevel, n);
    auto patch = int_array(schema::kPatchId, n);
    auto prim = int_array(schema::kPrimitiveId, n);
    auto elem = int_array(schema::kElementId, n);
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
        }
        level->SetValue(c, e.level);
        patch->SetValue(c, static_cast<int>(e.patch));
        prim->SetValue(c, static_cast<int>(p.prim));
        elem->SetValue(c, static_cast<int>(id));
    }
    vtkNew<vtkPolyData> data;
    data->SetPoints(points);
    data->SetPolys(polys);
    data->GetCellData()->AddArray(rad);
    data->GetCellData()->AddArray(emi);
    data->GetCellData()->AddArray(rho);
    data->GetCellData()->AddArray(level);
    data->GetCellData()->AddArray(patch);
    data->GetCellData()->AddArray(prim);
    data->GetCellData()->AddArray(elem);
    data->GetPointData()->AddArray(prad);
    if (camera) {
        // Field data `camera`: from, at, up, full angle in degrees.
        auto cam = float_array(schema::kCamera, 10, 1);
        for (int k = 0; k < 3; ++k) {
            cam->SetComponent(0, k, camera->from[k]);
            cam->SetComponent(0, 3 + k, camera->at[k]);
            cam->SetComponent(0, 6 + k, camera->up[k]);
        }
        cam->SetComponent(0, 9, camera->angle);
        data->GetFieldData()->AddArray(cam);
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

void write_vtp(const std::filesystem::path& path, const Solution& sol,
               const LeafMesh& mesh, const std::optional<lcts::Camera>& camera) {
    lcts::write_file_atomically(path, solution_vtp(sol, mesh, camera));
}

void write_links_vtp(const std::filesystem::path& path, const Solution& sol) {
    lcts::write_file_atomically(path, links_vtp(sol));
}

}  // namespace radiosity

// Drawing a link's oracle details by kind (oracle_detail.h). The shared
// plumbing — the link's range, the entries' kind or role, their colours, the
// status line's counts — is written once; only how one entry becomes
// geometry (a box's 12 edges, a primitive's leaf elements) depends on the
// kind.
#include "viewer/oracle_detail.h"

#include <algorithm>
#include <cstddef>
#include <utility>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>

#include "radiosity/file_schema.h"

namespace lcts::view {

namespace schema = radiosity::schema;
namespace {

/// How entries of one kind or role look and are counted (README: "Oracle
/// details").
struct TagStyle {
    unsigned char rgb[3];
    const char* one;
    const char* many;
};

// Cells by lcts::DetailCellKind, primitives by lcts::DetailPrimitiveRole
constexpr TagStyle k_cell_styles[] = {
    {{60, 200, 255}, "interior node", "interior nodes"},
    {{255, 70, 70}, "leaf", "leaves"},
    {{150, 150, 150}, "empty", "empty"},
};
constexpr TagStyle k_primitive_styles[] = {
    {{255, 40, 230}, "blocker", "blockers"},
    {{120, 90, 255}, "boundary", "boundary"},
};

/// "1 cell", "7 cells".
std::string count_of(long long n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

/// The 12 edges of box `b` (xmin, ymin, zmin, xmax, ymax, zmax) in `rgb`.
void append_box(const double b[6], const unsigned char rgb[3], vtkPoints* points,
                vtkCellArray* lines, vtkUnsignedCharArray* colours) {
    const vtkIdType p0 = points->GetNumberOfPoints();
    for (int c = 0; c < 8; ++c)
        points->InsertNextPoint(b[(c & 1) ? 3 : 0], b[(c & 2) ? 4 : 1],
                                b[(c & 4) ? 5 : 2]);
    // Corners differing in one bit (axis) are joined by an edge
    for (int c = 0; c < 8; ++c)
        for (int axis = 0; axis < 3; ++axis)
            if ((c & (1 << axis)) == 0) {
                const vtkIdType seg[2] = {p0 + c, p0 + (c | (1 << axis))};
                lines->InsertNextCell(2, seg);
                colours->InsertNextTypedTuple(rgb);
            }
}

}  // namespace

OracleDetailView::OracleDetailView(vtkSmartPointer<vtkPolyData> links,
                                   vtkSmartPointer<vtkPolyData> solution)
    : m_links(std::move(links)), m_solution(std::move(solution)) {
    vtkFieldData* fd = m_links ? m_links->GetFieldData() : nullptr;
    if (fd != nullptr) {
        if (auto* method = vtkStringArray::SafeDownCast(
                fd->GetAbstractArray(schema::kVisibilityMethod));
            method && method->GetNumberOfValues() > 0)
            m_method = method->GetValue(0);
        m_first = m_links->GetCellData()->GetArray(schema::kDetailFirst);
        m_count = m_links->GetCellData()->GetArray(schema::kDetailCount);
    }
    if (m_first != nullptr && m_count != nullptr) {
        if ((m_entries = fd->GetArray(schema::kDetailCellBoxes))) {
            m_kind = DetailKind::cells;
            m_tags = fd->GetArray(schema::kDetailCellKinds);
        } else if ((m_entries = fd->GetArray(schema::kDetailPrimitives))) {
            m_kind = DetailKind::primitives;
            m_tags = fd->GetArray(schema::kDetailPrimitiveRoles);
        }
    }
    if (m_kind == DetailKind::primitives)
        if (vtkDataArray* prims =
                m_solution->GetCellData()->GetArray(schema::kPrimitiveId))
            for (vtkIdType c = 0; c < m_solution->GetNumberOfCells(); ++c)
                m_cells_of_primitive[static_cast<long long>(prims->GetComponent(c, 0))]
                    .push_back(c);

    // Entry colours as they are: no lighting, not pickable. Cells as lines;
    // primitives as translucent tints drawn just in front of their elements
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetScalarModeToUseCellData();
    mapper->SetColorModeToDirectScalars();
    m_actor = vtkSmartPointer<vtkActor>::New();
    m_actor->SetMapper(mapper);
    m_actor->GetProperty()->LightingOff();
    m_actor->PickableOff();
    m_actor->VisibilityOff();
    if (m_kind == DetailKind::cells) m_actor->GetProperty()->SetLineWidth(2.0);
    if (m_kind == DetailKind::primitives) {
        m_actor->GetProperty()->SetOpacity(0.55);
        mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters(-2, -2);
    }
}

void OracleDetailView::hide() {
    m_actor->VisibilityOff();
}

std::string OracleDetailView::show(vtkIdType link) {
    hide();
    const std::string label = m_method.empty() ? "" : m_method + ": ";
    if (m_kind == DetailKind::none)
        return m_method.empty() ? ""
                                : "visibility: " + m_method + " (no per-link details)";
    const bool cells = m_kind == DetailKind::cells;
    const TagStyle* styles = cells ? k_cell_styles : k_primitive_styles;
    const int n_styles = cells ? 3 : 2;

    const auto first = static_cast<vtkIdType>(m_first->GetComponent(link, 0));
    const auto count = static_cast<vtkIdType>(m_count->GetComponent(link, 0));
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> geometry;
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetName("colour");
    colours->SetNumberOfComponents(3);
    vtkNew<vtkIdList> ids;
    std::vector<long long> per_tag(static_cast<std::size_t>(n_styles), 0);
    for (vtkIdType i = first; i < first + count; ++i) {
        const int tag = m_tags ? std::clamp(static_cast<int>(m_tags->GetComponent(i, 0)),
                                            0, n_styles - 1)
                               : 0;
        ++per_tag[static_cast<std::size_t>(tag)];
        const unsigned char* rgb = styles[tag].rgb;
        if (cells) {
            double b[6];
            m_entries->GetTuple(i, b);
            append_box(b, rgb, points, geometry, colours);
            continue;
        }
        const auto it = m_cells_of_primitive.find(
            static_cast<long long>(m_entries->GetComponent(i, 0)));
        if (it == m_cells_of_primitive.end()) continue;
        for (const vtkIdType c : it->second) {
            m_solution->GetCellPoints(c, ids);
            geometry->InsertNextCell(ids);
            colours->InsertNextTypedTuple(rgb);
        }
    }
    vtkNew<vtkPolyData> drawing;
    if (cells) {
        drawing->SetPoints(points);
        drawing->SetLines(geometry);
    } else {
        drawing->SetPoints(m_solution->GetPoints());
        drawing->SetPolys(geometry);
    }
    drawing->GetCellData()->SetScalars(colours);
    vtkPolyDataMapper::SafeDownCast(m_actor->GetMapper())->SetInputData(drawing);
    m_actor->SetVisibility(geometry->GetNumberOfCells() > 0);

    std::string line = label + count_of(count, cells ? "cell" : "primitive",
                                        cells ? "cells" : "primitives");
    if (m_tags) {
        line += " (";
        for (int t = 0; t < n_styles; ++t)
            line += (t > 0 ? ", " : "") + count_of(per_tag[static_cast<std::size_t>(t)],
                                                   styles[t].one, styles[t].many);
        line += ")";
    }
    if (!cells) {
        line += ", " + count_of(geometry->GetNumberOfCells(), "element", "elements");
        if (m_cells_of_primitive.empty()) line += " (no primitive_id in the solution)";
    }
    return line;
}

}  // namespace lcts::view

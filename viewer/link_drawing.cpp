// What a solution view draws for a selection: the picked element's links
// (its own and its ancestors', as lines coloured by F × V), the yellow
// outline of the selected elements and link, and the shaft of a selected
// link — the convex hull of its two elements' polygons.
#include <cmath>
#include <utility>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>

#include "radiosity/file_schema.h"
#include "viewer/convex_hull.h"
#include "viewer/solution_view.h"

namespace lcts::view {

namespace schema = radiosity::schema;

std::vector<Point3> SolutionView::cell_polygon(vtkIdType cell) const {
    vtkNew<vtkIdList> ids;
    m_solution->GetCellPoints(cell, ids);
    std::vector<Point3> out;
    for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i) {
        double p[3];
        m_solution->GetPoint(ids->GetId(i), p);
        out.push_back({p[0], p[1], p[2]});
    }
    return out;
}

void SolutionView::set_highlight(const std::vector<std::vector<Point3>>& polygons,
                                 vtkIdType link) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkIdList> ids;
    for (const auto& poly : polygons) {
        const auto k = static_cast<vtkIdType>(poly.size());
        const vtkIdType first = points->GetNumberOfPoints();
        for (const Point3& p : poly) points->InsertNextPoint(p.data());
        lines->InsertNextCell(k + 1);
        for (vtkIdType i = 0; i <= k; ++i) lines->InsertCellPoint(first + i % k);
    }
    if (link >= 0 && m_links) {
        m_links->GetCellPoints(link, ids);
        const vtkIdType first = points->GetNumberOfPoints();
        points->InsertNextPoint(m_links->GetPoint(ids->GetId(0)));
        points->InsertNextPoint(m_links->GetPoint(ids->GetId(ids->GetNumberOfIds() - 1)));
        const vtkIdType seg[2] = {first, first + 1};
        lines->InsertNextCell(2, seg);
    }
    vtkNew<vtkPolyData> outline;
    outline->SetPoints(points);
    outline->SetLines(lines);
    vtkPolyDataMapper::SafeDownCast(m_highlight->GetMapper())->SetInputData(outline);
    m_highlight->SetVisibility(!polygons.empty() || link >= 0);
}

vtkSmartPointer<vtkPolyData> SolutionView::link_lines(
    const std::vector<vtkIdType>& links) const {
    // Each link's line as the links file has it: source centre → receiver
    // centre, with its F × V for the colour map
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkFloatArray> fv;
    fv->SetName("ff_vis");
    vtkDataArray* ff = m_links->GetCellData()->GetArray(schema::kFormFactor);
    vtkDataArray* vis = m_links->GetCellData()->GetArray(schema::kVisibility);
    vtkNew<vtkIdList> ids;
    for (const vtkIdType l : links) {
        m_links->GetCellPoints(l, ids);
        const vtkIdType a = points->InsertNextPoint(m_links->GetPoint(ids->GetId(0)));
        const vtkIdType b = points->InsertNextPoint(
            m_links->GetPoint(ids->GetId(ids->GetNumberOfIds() - 1)));
        const vtkIdType seg[2] = {a, b};
        lines->InsertNextCell(2, seg);
        fv->InsertNextValue(static_cast<float>(ff->GetComponent(l, 0) *
                                               (vis ? vis->GetComponent(l, 0) : 1.0)));
    }
    auto out = vtkSmartPointer<vtkPolyData>::New();
    out->SetPoints(points);
    out->SetLines(lines);
    out->GetCellData()->SetScalars(fv);
    return out;
}

void SolutionView::show_links_of(long long element_id) {
    m_shown_links.clear();
    m_shown_ancestor_links.clear();
    m_links_summary.clear();
    if (m_links) {
        const LinkSelection s = m_link_index.select(element_id);
        m_shown_links.assign(s.own.begin(), s.own.end());
        if (m_with_ancestors)
            for (const auto& level : s.ancestors)
                m_shown_ancestor_links.insert(m_shown_ancestor_links.end(), level.begin(),
                                              level.end());
        m_links_summary = describe(s, m_with_ancestors);
        m_links_mapper->SetInputData(link_lines(m_shown_links));
        vtkPolyDataMapper::SafeDownCast(m_ancestor_links_actor->GetMapper())
            ->SetInputData(link_lines(m_shown_ancestor_links));
    }
    const bool any = !m_shown_links.empty() || !m_shown_ancestor_links.empty();
    m_links_actor->SetVisibility(!m_shown_links.empty());
    m_ancestor_links_actor->SetVisibility(!m_shown_ancestor_links.empty());
    m_links_bar->SetVisibility(any);
}

SolutionView::ShaftShown SolutionView::show_shaft(vtkIdType link, long long src,
                                                  long long rcv) {
    vtkCellData* cd = m_links->GetCellData();
    // Shaft: convex hull of the two elements' polygons. Leaf elements are
    // cells of the solution; interior ones (links may attach anywhere in the
    // hierarchy) need the links file's optional `source_polygon` /
    // `receiver_polygon` arrays (9 or 12 components: 3 or 4 corners, a NaN
    // or repeated 4th corner meaning a triangle).
    std::vector<std::vector<Point3>> polygons;
    std::vector<Point3> pts;
    for (const auto& [e, array] : {std::pair{src, schema::kSourcePolygon},
                                   std::pair{rcv, schema::kReceiverPolygon}}) {
        std::vector<Point3> poly;
        if (const auto it = m_cell_of_element.find(e); it != m_cell_of_element.end()) {
            poly = cell_polygon(it->second);
        } else if (vtkDataArray* a = cd->GetArray(array);
                   a && (a->GetNumberOfComponents() == 9 ||
                         a->GetNumberOfComponents() == 12)) {
            for (int k = 0; k < a->GetNumberOfComponents() / 3; ++k) {
                const Point3 p{a->GetComponent(link, 3 * k),
                               a->GetComponent(link, 3 * k + 1),
                               a->GetComponent(link, 3 * k + 2)};
                if (!std::isfinite(p[0] + p[1] + p[2]) ||
                    (!poly.empty() && p == poly.back()))
                    continue;
                poly.push_back(p);
            }
        }
        if (poly.size() < 3) continue;
        pts.insert(pts.end(), poly.begin(), poly.end());
        polygons.push_back(std::move(poly));
    }
    set_highlight(polygons, link);
    const std::vector<HullFace> faces =
        polygons.size() == 2 ? convex_hull(pts) : std::vector<HullFace>{};
    vtkNew<vtkPoints> hp;
    for (const Point3& p : pts) hp->InsertNextPoint(p.data());
    vtkNew<vtkCellArray> polys;
    for (const HullFace& f : faces) {
        polys->InsertNextCell(static_cast<vtkIdType>(f.vertices.size()));
        for (const int v : f.vertices) polys->InsertCellPoint(v);
    }
    vtkNew<vtkPolyData> shaft;
    shaft->SetPoints(hp);
    shaft->SetPolys(polys);
    vtkPolyDataMapper::SafeDownCast(m_shaft->GetMapper())->SetInputData(shaft);
    m_shaft->SetVisibility(!faces.empty());

    return {faces.size(), polygons.size() == 2};
}

}  // namespace lcts::view

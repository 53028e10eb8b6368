#include "viewer/solution_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkStringArray.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVariant.h>

#include "radiosity/file_schema.h"
#include "viewer/convex_hull.h"
#include "viewer/input.h"

namespace lcts::view {

namespace schema = radiosity::schema;
namespace {

constexpr const char* k_help =
    "+/-  exposure      [ ]  gamma      a  auto exposure\n"
    "c  colour: radiosity / level / luminance      g  Gouraud / flat\n"
    "e  element edges      click or p  pick element, then one of its links\n"
    "l  links: own / own + ancestors'      Esc  clear selection\n"
    "r  reset camera      h  this help      q  quit";

const char* mode_name(ColourMode m) {
    switch (m) {
        case ColourMode::radiosity:
            return "radiosity";
        case ColourMode::level:
            return "level";
        case ColourMode::luminance:
            return "luminance";
    }
    return "?";
}

/// Range of the strictly positive finite values of a 1-component array, for
/// a log-scaled colour map; (1e-6, 1) when there are none.
std::pair<double, double> positive_range(vtkDataArray* a) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i) {
        const double v = a->GetComponent(i, 0);
        if (v > 0.0 && std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    }
    if (!(hi > 0.0)) return {1e-6, 1.0};
    lo = std::max(lo, hi * 1e-6);
    if (lo >= hi) lo = hi * 0.1;
    return {lo, hi};
}

vtkSmartPointer<vtkScalarBarActor> make_bar(vtkLookupTable* lut, const char* title) {
    auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
    bar->SetLookupTable(lut);
    bar->SetTitle(title);
    bar->SetNumberOfLabels(5);
    bar->SetMaximumWidthInPixels(90);
    bar->UnconstrainedFontSizeOn();
    bar->GetTitleTextProperty()->SetFontSize(14);
    bar->GetLabelTextProperty()->SetFontSize(12);
    bar->VisibilityOff();
    return bar;
}

// Colours of the oracle details (README: "Oracle details")
constexpr unsigned char k_inner_colour[3] = {60, 200, 255};     // HLCTS interior node
constexpr unsigned char k_leaf_colour[3] = {255, 70, 70};       // leaf with primitives
constexpr unsigned char k_empty_colour[3] = {150, 150, 150};    // empty leaf or run
constexpr unsigned char k_blocker_colour[3] = {255, 40, 230};   // shaft blocker
constexpr unsigned char k_boundary_colour[3] = {120, 90, 255};  // boundary primitive

vtkSmartPointer<vtkUnsignedCharArray> colour_array() {
    auto a = vtkSmartPointer<vtkUnsignedCharArray>::New();
    a->SetName("colour");
    a->SetNumberOfComponents(3);
    return a;
}

/// "1 cell", "7 cells".
std::string count_of(long long n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

/// An actor drawing its input's cell colours as they are (no lighting, not
/// pickable), hidden at first.
vtkSmartPointer<vtkActor> direct_colour_actor() {
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetScalarModeToUseCellData();
    mapper->SetColorModeToDirectScalars();
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->LightingOff();
    actor->PickableOff();
    actor->VisibilityOff();
    return actor;
}

}  // namespace

SolutionView::SolutionView(vtkSmartPointer<vtkPolyData> solution,
                           vtkSmartPointer<vtkPolyData> links, const ViewOptions& options)
    : m_solution(std::move(solution)), m_links(std::move(links)), m_options(options) {
    m_auto_exposure = auto_exposure(m_solution);
    m_tone.exposure = m_options.exposure.value_or(m_auto_exposure);
    m_tone.gamma = m_options.gamma;
    vtkMapper::SetResolveCoincidentTopologyToPolygonOffset();

    // Index elements and links
    vtkDataArray* ids = m_solution->GetCellData()->GetArray(schema::kElementId);
    for (vtkIdType c = 0; c < m_solution->GetNumberOfCells(); ++c)
        m_cell_of_element[ids ? static_cast<long long>(ids->GetComponent(c, 0)) : c] = c;
    if (vtkDataArray* prims = m_solution->GetCellData()->GetArray(schema::kPrimitiveId))
        for (vtkIdType c = 0; c < m_solution->GetNumberOfCells(); ++c)
            m_cells_of_primitive[static_cast<long long>(prims->GetComponent(c, 0))]
                .push_back(c);
    if (m_links) {
        vtkDataArray* src = m_links->GetCellData()->GetArray(schema::kSourceElement);
        vtkDataArray* rcv = m_links->GetCellData()->GetArray(schema::kReceiverElement);
        std::vector<long long> sources, receivers;
        for (vtkIdType l = 0; l < m_links->GetNumberOfCells(); ++l) {
            sources.push_back(static_cast<long long>(src->GetComponent(l, 0)));
            receivers.push_back(static_cast<long long>(rcv->GetComponent(l, 0)));
        }
        m_link_index = LinkIndex(sources, receivers, element_parents(m_links));
    }

    // Surface: geometry shared with the solution, colour arrays our own
    m_display = vtkSmartPointer<vtkPolyData>::New();
    m_display->SetPoints(m_solution->GetPoints());
    m_display->SetPolys(m_solution->GetPolys());
    m_surface_lut = vtkSmartPointer<vtkLookupTable>::New();
    m_surface_mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    m_surface_mapper->SetInputData(m_display);
    m_surface = vtkSmartPointer<vtkActor>::New();
    m_surface->SetMapper(m_surface_mapper);
    m_surface->GetProperty()->LightingOff();  // radiosity is the final shading
    m_surface->GetProperty()->SetEdgeColor(0.15, 0.15, 0.15);
    m_surface_bar = make_bar(m_surface_lut, "");
    m_surface_bar->SetPosition(0.88, 0.3);
    m_surface_bar->SetPosition2(0.11, 0.55);
    m_surface_bar->SetMaximumWidthInPixels(70);

    // Links of the selected element, coloured by form factor × visibility
    m_links_lut = vtkSmartPointer<vtkLookupTable>::New();
    m_links_lut->SetScaleToLog10();
    m_links_lut->SetHueRange(0.66, 0.0);
    if (m_links) {
        vtkNew<vtkFloatArray> fv;
        vtkDataArray* ff = m_links->GetCellData()->GetArray(schema::kFormFactor);
        vtkDataArray* vis = m_links->GetCellData()->GetArray(schema::kVisibility);
        fv->SetNumberOfTuples(m_links->GetNumberOfCells());
        for (vtkIdType l = 0; l < m_links->GetNumberOfCells(); ++l)
            fv->SetValue(l, static_cast<float>(ff->GetComponent(l, 0) *
                                               (vis ? vis->GetComponent(l, 0) : 1.0)));
        const auto [lo, hi] = positive_range(fv);
        m_links_lut->SetTableRange(lo, hi);
    }
    m_links_lut->Build();
    m_links_mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    m_links_mapper->SetScalarModeToUseCellData();
    m_links_mapper->SetColorModeToMapScalars();
    m_links_mapper->SetLookupTable(m_links_lut);
    m_links_mapper->UseLookupTableScalarRangeOn();
    m_links_actor = vtkSmartPointer<vtkActor>::New();
    m_links_actor->SetMapper(m_links_mapper);
    m_links_actor->GetProperty()->SetLineWidth(3.0);
    m_links_actor->GetProperty()->LightingOff();
    m_links_actor->VisibilityOff();
    // The ancestors' links: same colours, thin lines to the ancestor's centre
    m_ancestor_links_actor = vtkSmartPointer<vtkActor>::New();
    auto ancestor_mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    ancestor_mapper->SetScalarModeToUseCellData();
    ancestor_mapper->SetColorModeToMapScalars();
    ancestor_mapper->SetLookupTable(m_links_lut);
    ancestor_mapper->UseLookupTableScalarRangeOn();
    m_ancestor_links_actor->SetMapper(ancestor_mapper);
    m_ancestor_links_actor->GetProperty()->SetLineWidth(1.0);
    m_ancestor_links_actor->GetProperty()->LightingOff();
    m_ancestor_links_actor->VisibilityOff();
    m_links_bar = make_bar(m_links_lut, "F x V");
    m_links_bar->SetOrientationToHorizontal();
    m_links_bar->SetNumberOfLabels(3);
    m_links_bar->SetPosition(0.3, 0.14);
    m_links_bar->SetPosition2(0.5, 0.09);
    m_links_bar->SetMaximumHeightInPixels(70);
    m_links_bar->SetMaximumWidthInPixels(400);

    // Selection outline and shaft
    m_highlight = vtkSmartPointer<vtkActor>::New();
    m_highlight->SetMapper(vtkSmartPointer<vtkPolyDataMapper>::New());
    m_highlight->GetProperty()->SetColor(1.0, 1.0, 0.0);
    m_highlight->GetProperty()->SetLineWidth(3.0);
    m_highlight->GetProperty()->LightingOff();
    m_highlight->VisibilityOff();
    m_shaft = vtkSmartPointer<vtkActor>::New();
    m_shaft->SetMapper(vtkSmartPointer<vtkPolyDataMapper>::New());
    m_shaft->GetProperty()->SetColor(1.0, 0.85, 0.3);
    m_shaft->GetProperty()->SetOpacity(0.3);
    m_shaft->GetProperty()->EdgeVisibilityOn();
    m_shaft->GetProperty()->SetEdgeColor(1.0, 0.6, 0.1);
    m_shaft->GetProperty()->SetLineWidth(2.0);
    m_shaft->GetProperty()->LightingOff();
    m_shaft->PickableOff();
    m_shaft->VisibilityOff();
    // Oracle details: HLCTS cells as wireframe boxes; shaft candidates as
    // translucent tints drawn just in front of their elements
    m_cut_cells = direct_colour_actor();
    m_cut_cells->GetProperty()->SetLineWidth(2.0);
    m_candidates = direct_colour_actor();
    m_candidates->GetProperty()->SetOpacity(0.55);
    m_candidates->GetMapper()->SetRelativeCoincidentTopologyPolygonOffsetParameters(-2,
                                                                                    -2);

    // Key help bottom left, status top left, pick information top right
    for (int i = 0; i < 3; ++i) {
        auto& t = m_text[i];
        t = vtkSmartPointer<vtkTextActor>::New();
        t->SetTextScaleModeToNone();
        vtkTextProperty* tp = t->GetTextProperty();
        tp->SetFontSize(14);
        tp->SetColor(0.92, 0.92, 0.92);
        tp->SetBackgroundColor(0.0, 0.0, 0.0);
        tp->SetBackgroundOpacity(0.45);
        tp->SetJustification(i == 2 ? VTK_TEXT_RIGHT : VTK_TEXT_LEFT);
        tp->SetVerticalJustification(i == 0 ? VTK_TEXT_BOTTOM : VTK_TEXT_TOP);
        t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
        t->GetPositionCoordinate()->SetValue(i == 2 ? 0.99 : 0.01, i == 0 ? 0.01 : 0.99);
        t->SetVisibility(m_options.annotations);
    }
    m_text[0]->SetInput(k_help);
    m_renderer = vtkSmartPointer<vtkRenderer>::New();
    m_renderer->SetBackground(0.08, 0.08, 0.1);
    for (vtkProp* p : std::initializer_list<vtkProp*>{
             m_surface, m_candidates, m_links_actor, m_ancestor_links_actor, m_highlight,
             m_cut_cells, m_shaft, m_surface_bar, m_links_bar, m_text[0], m_text[1],
             m_text[2]})
        m_renderer->AddViewProp(p);

    m_picker = vtkSmartPointer<vtkCellPicker>::New();
    m_picker->SetTolerance(0.004);
    m_picker->PickFromListOn();
    m_picker->AddPickList(m_surface);
    m_picker->AddPickList(m_links_actor);
    m_picker->AddPickList(m_ancestor_links_actor);

    if (m_options.colour == ColourMode::level &&
        !m_solution->GetCellData()->GetArray(schema::kLevel)) {
        m_message = "no 'level' array: colouring by radiosity";
        m_options.colour = ColourMode::radiosity;
    }
    m_surface->GetProperty()->SetEdgeVisibility(m_options.edges);
    update_colours();
    set_home_camera(std::nullopt);
}

void SolutionView::update_colours() {
    vtkDataArray* cell_rad = m_solution->GetCellData()->GetArray(schema::kRadiosity);
    vtkDataArray* point_rad = m_solution->GetPointData()->GetArray(schema::kRadiosity);
    const bool per_point = m_options.gouraud && point_rad != nullptr;
    vtkDataArray* rad = per_point ? point_rad : cell_rad;
    m_display->GetPointData()->Initialize();
    m_display->GetCellData()->Initialize();
    vtkDataSetAttributes* target =
        per_point ? static_cast<vtkDataSetAttributes*>(m_display->GetPointData())
                  : m_display->GetCellData();
    if (per_point)
        m_surface_mapper->SetScalarModeToUsePointData();
    else
        m_surface_mapper->SetScalarModeToUseCellData();
    m_surface_mapper->ScalarVisibilityOn();

    switch (m_options.colour) {
        case ColourMode::radiosity: {
            target->SetScalars(tone_map_array(rad, m_tone));
            m_surface_mapper->SetColorModeToDirectScalars();
            m_surface_bar->VisibilityOff();
            break;
        }
        case ColourMode::level: {
            vtkDataArray* level = m_solution->GetCellData()->GetArray(schema::kLevel);
            m_display->GetCellData()->SetScalars(level);
            m_surface_mapper->SetScalarModeToUseCellData();
            double r[2];
            level->GetRange(r, 0);
            const int n = static_cast<int>(r[1] - r[0]) + 1;
            m_surface_lut->SetScaleToLinear();
            m_surface_lut->SetNumberOfTableValues(std::max(n, 1));
            m_surface_lut->SetTableRange(r[0] - 0.5, r[1] + 0.5);
            m_surface_lut->SetHueRange(0.66, 0.0);
            m_surface_lut->ForceBuild();
            m_surface_mapper->SetLookupTable(m_surface_lut);
            m_surface_mapper->SetColorModeToMapScalars();
            m_surface_mapper->UseLookupTableScalarRangeOn();
            // One swatch per level, labelled at its centre
            m_surface_lut->ResetAnnotations();
            for (int l = static_cast<int>(r[0]); l <= static_cast<int>(r[1]) && n <= 32;
                 ++l)
                m_surface_lut->SetAnnotation(vtkVariant(l), std::to_string(l));
            m_surface_bar->SetTitle("level");
            m_surface_bar->SetNumberOfLabels(0);
            m_surface_bar->DrawTickLabelsOff();
            m_surface_bar->VisibilityOn();
            break;
        }
        case ColourMode::luminance: {
            auto lum = luminance_array(rad);
            target->SetScalars(lum);
            const auto [lo, hi] = positive_range(lum);
            m_surface_lut->SetScaleToLog10();
            m_surface_lut->SetNumberOfTableValues(256);
            m_surface_lut->SetTableRange(std::max(lo, hi * 1e-4), hi);
            m_surface_lut->SetHueRange(0.66, 0.0);
            m_surface_lut->ForceBuild();
            m_surface_mapper->SetLookupTable(m_surface_lut);
            m_surface_mapper->SetColorModeToMapScalars();
            m_surface_mapper->UseLookupTableScalarRangeOn();
            m_surface_lut->ResetAnnotations();
            m_surface_bar->DrawTickLabelsOn();
            m_surface_bar->SetTitle("luminance");
            m_surface_bar->SetLabelFormat("%-#6.3g");
            m_surface_bar->SetNumberOfLabels(5);
            m_surface_bar->VisibilityOn();
            break;
        }
    }
    m_display->Modified();
    update_status();
}

void SolutionView::update_status() {
    const bool per_point = m_options.gouraud && m_solution->GetPointData()->GetArray(
                                                    schema::kRadiosity) != nullptr;
    // Which links a picked element shows
    const char* shown = !m_links                        ? ""
                        : !m_link_index.has_hierarchy() ? " (picks: own, no hierarchy)"
                        : m_with_ancestors              ? " (picks: own + ancestors')"
                                                        : " (picks: own only)";
    char line[512];
    std::snprintf(line, sizeof line,
                  "%s\n%lld elements, %lld links%s\ncolour: %s (%s)\nexposure %.3g   "
                  "gamma %.2f   edges %s",
                  m_options.title.c_str(),
                  static_cast<long long>(m_solution->GetNumberOfCells()),
                  static_cast<long long>(m_links ? m_links->GetNumberOfCells() : 0),
                  shown, mode_name(m_options.colour), per_point ? "Gouraud" : "flat",
                  m_tone.exposure, m_tone.gamma, m_options.edges ? "on" : "off");
    std::string text = line;
    if (!m_message.empty()) text += "\n" + m_message;
    m_text[1]->SetInput(text.c_str());
    m_text[2]->SetInput(m_info.empty() ? " " : m_info.c_str());
}

void SolutionView::set_home_camera(const std::optional<CameraSpec>& spec) {
    m_home = spec;
    reset_camera();
}

void SolutionView::reset_camera() {
    vtkCamera* cam = m_renderer->GetActiveCamera();
    if (m_home) {
        apply_camera(*m_home, cam);
    } else {
        cam->SetPosition(0, 0, -1);
        cam->SetFocalPoint(0, 0, 0);
        cam->SetViewUp(0, 1, 0);
        cam->SetViewAngle(30.0);
        m_renderer->ResetCamera(m_display->GetBounds());
    }
    m_renderer->ResetCameraClippingRange();
}

long long SolutionView::element_of_cell(vtkIdType cell) const {
    vtkDataArray* ids = m_solution->GetCellData()->GetArray(schema::kElementId);
    return ids ? static_cast<long long>(ids->GetComponent(cell, 0)) : cell;
}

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

bool SolutionView::select_element(long long element_id) {
    const auto it = m_cell_of_element.find(element_id);
    if (it == m_cell_of_element.end()) return false;
    const vtkIdType cell = it->second;
    m_selected_element = element_id;
    m_selected_link.reset();
    m_shaft->VisibilityOff();
    hide_oracle_detail();
    set_highlight({cell_polygon(cell)}, -1);
    show_links_of(element_id);

    vtkCellData* cd = m_solution->GetCellData();
    double b[3];
    cd->GetArray(schema::kRadiosity)->GetTuple(cell, b);
    char line[512];
    int n = std::snprintf(line, sizeof line, "element %lld", element_id);
    if (vtkDataArray* p = cd->GetArray(schema::kPatchId))
        n += std::snprintf(line + n, sizeof line - n, "  patch %lld",
                           static_cast<long long>(p->GetComponent(cell, 0)));
    if (vtkDataArray* l = cd->GetArray(schema::kLevel))
        n += std::snprintf(line + n, sizeof line - n, "  level %lld",
                           static_cast<long long>(l->GetComponent(cell, 0)));
    n += std::snprintf(line + n, sizeof line - n, "\nB = (%.4g, %.4g, %.4g)", b[0], b[1],
                       b[2]);
    if (vtkDataArray* e = cd->GetArray(schema::kEmission)) {
        double em[3];
        e->GetTuple(cell, em);
        if (em[0] > 0 || em[1] > 0 || em[2] > 0)
            n += std::snprintf(line + n, sizeof line - n, "\nE = (%.4g, %.4g, %.4g)",
                               em[0], em[1], em[2]);
    }
    m_info = line;
    if (m_links) m_info += "\n" + m_links_summary + "\npick a link for its shaft";
    update_status();
    return true;
}

bool SolutionView::select_link(long long link) {
    if (!m_links || link < 0 || link >= m_links->GetNumberOfCells()) return false;
    vtkCellData* cd = m_links->GetCellData();
    const auto src = static_cast<long long>(
        cd->GetArray(schema::kSourceElement)->GetComponent(link, 0));
    const auto rcv = static_cast<long long>(
        cd->GetArray(schema::kReceiverElement)->GetComponent(link, 0));
    // A link not among the shown ones shows its receiver's links instead
    auto shown = [&](const std::vector<vtkIdType>& v) {
        return std::find(v.begin(), v.end(), link) != v.end();
    };
    if (!m_selected_element || !(shown(m_shown_links) || shown(m_shown_ancestor_links))) {
        m_selected_element = rcv;
        show_links_of(rcv);
    }
    m_selected_link = link;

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

    const double ff = cd->GetArray(schema::kFormFactor)->GetComponent(link, 0);
    vtkDataArray* vis = cd->GetArray(schema::kVisibility);
    char line[512];
    std::snprintf(
        line, sizeof line,
        "link %lld: source %lld -> receiver %lld\nF = %.4g   V = %s\nshaft: %zu "
        "faces%s",
        link, src, rcv, ff,
        vis ? std::to_string(vis->GetComponent(link, 0)).c_str() : "n/a", faces.size(),
        polygons.size() == 2 ? "" : " (an interior element: no polygon)");
    m_info = line;
    const std::string detail = show_oracle_detail(link);
    if (!detail.empty()) m_info += "\n" + detail;
    update_status();
    return true;
}

void SolutionView::toggle_ancestor_links() {
    m_with_ancestors = !m_with_ancestors;
    if (m_links && !m_link_index.has_hierarchy())
        m_message = "no element_parent in the links file: own links only";
    if (m_selected_element && !m_selected_link && select_element(*m_selected_element))
        return;
    if (m_selected_element) show_links_of(*m_selected_element);
    update_status();
}

void SolutionView::clear_selection() {
    m_selected_element.reset();
    m_selected_link.reset();
    m_shown_links.clear();
    m_shown_ancestor_links.clear();
    m_links_actor->VisibilityOff();
    m_ancestor_links_actor->VisibilityOff();
    m_links_bar->VisibilityOff();
    m_highlight->VisibilityOff();
    m_shaft->VisibilityOff();
    hide_oracle_detail();
    m_info.clear();
    update_status();
}

void SolutionView::hide_oracle_detail() {
    m_cut_cells->VisibilityOff();
    m_candidates->VisibilityOff();
}

std::string SolutionView::show_oracle_detail(vtkIdType link) {
    hide_oracle_detail();
    vtkStringArray* method = vtkStringArray::SafeDownCast(
        m_links->GetFieldData()->GetAbstractArray(schema::kVisibilityMethod));
    const std::string name =
        method && method->GetNumberOfValues() > 0 ? method->GetValue(0) : "";
    vtkDataArray* first = m_links->GetCellData()->GetArray(schema::kDetailFirst);
    vtkDataArray* count = m_links->GetCellData()->GetArray(schema::kDetailCount);
    if (first == nullptr) {
        if (name.empty()) return "";
        return "visibility: " + name + " (no per-link details)";
    }
    const auto f = static_cast<vtkIdType>(first->GetComponent(link, 0));
    const auto n = static_cast<vtkIdType>(count->GetComponent(link, 0));
    if (m_links->GetFieldData()->GetArray(schema::kDetailCellBoxes))
        return show_cut_cells(f, n);
    return show_candidates(f, n);
}

std::string SolutionView::show_cut_cells(vtkIdType first, vtkIdType count) {
    // One wireframe box (12 edges) per cut entry, coloured by its kind
    vtkFieldData* fd = m_links->GetFieldData();
    vtkDataArray* boxes = fd->GetArray(schema::kDetailCellBoxes);
    vtkDataArray* kinds = fd->GetArray(schema::kDetailCellKinds);
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    auto colours = colour_array();
    int per_kind[3] = {0, 0, 0};
    for (vtkIdType i = first; i < first + count; ++i) {
        double b[6];
        boxes->GetTuple(i, b);
        const vtkIdType p0 = points->GetNumberOfPoints();
        for (int c = 0; c < 8; ++c)
            points->InsertNextPoint(b[(c & 1) ? 3 : 0], b[(c & 2) ? 4 : 1],
                                    b[(c & 4) ? 5 : 2]);
        const int kind = kinds ? static_cast<int>(kinds->GetComponent(i, 0)) : 0;
        const unsigned char* rgb = kind == 1   ? k_leaf_colour
                                   : kind == 2 ? k_empty_colour
                                               : k_inner_colour;
        ++per_kind[std::clamp(kind, 0, 2)];
        // Corners differing in one bit (axis) are joined by an edge
        for (int c = 0; c < 8; ++c)
            for (int axis = 0; axis < 3; ++axis)
                if ((c & (1 << axis)) == 0) {
                    const vtkIdType seg[2] = {p0 + c, p0 + (c | (1 << axis))};
                    lines->InsertNextCell(2, seg);
                    colours->InsertNextTypedTuple(rgb);
                }
    }
    vtkNew<vtkPolyData> wire;
    wire->SetPoints(points);
    wire->SetLines(lines);
    wire->GetCellData()->SetScalars(colours);
    vtkPolyDataMapper::SafeDownCast(m_cut_cells->GetMapper())->SetInputData(wire);
    m_cut_cells->SetVisibility(count > 0);
    std::string line = "HLCTS: " + count_of(count, "cell", "cells");
    if (kinds)
        line += ": " + count_of(per_kind[0], "interior node", "interior nodes") + ", " +
                count_of(per_kind[1], "leaf", "leaves") + ", " +
                std::to_string(per_kind[2]) + " empty";
    return line;
}

std::string SolutionView::show_candidates(vtkIdType first, vtkIdType count) {
    // The leaf elements of every candidate primitive, tinted
    vtkFieldData* fd = m_links->GetFieldData();
    vtkDataArray* prims = fd->GetArray(schema::kDetailPrimitives);
    vtkDataArray* boundary = fd->GetArray(schema::kDetailPrimitiveRoles);
    vtkNew<vtkCellArray> polys;
    vtkNew<vtkIdList> ids;
    auto colours = colour_array();
    long long on_boundary = 0;
    for (vtkIdType i = first; i < first + count; ++i) {
        const bool edge = boundary && boundary->GetComponent(i, 0) != 0.0;
        on_boundary += edge;
        const auto it =
            m_cells_of_primitive.find(static_cast<long long>(prims->GetComponent(i, 0)));
        if (it == m_cells_of_primitive.end()) continue;
        for (const vtkIdType c : it->second) {
            m_solution->GetCellPoints(c, ids);
            polys->InsertNextCell(ids);
            colours->InsertNextTypedTuple(edge ? k_boundary_colour : k_blocker_colour);
        }
    }
    vtkNew<vtkPolyData> tint;
    tint->SetPoints(m_solution->GetPoints());
    tint->SetPolys(polys);
    tint->GetCellData()->SetScalars(colours);
    vtkPolyDataMapper::SafeDownCast(m_candidates->GetMapper())->SetInputData(tint);
    m_candidates->SetVisibility(polys->GetNumberOfCells() > 0);
    std::string line = "shaft oracle: " + count_of(count, "candidate", "candidates") +
                       " (" + std::to_string(on_boundary) + " boundary), " +
                       count_of(polys->GetNumberOfCells(), "element", "elements");
    if (m_cells_of_primitive.empty()) line += " (no primitive_id in the solution)";
    return line;
}

void SolutionView::pick(int x, int y) {
    if (m_picker->Pick(x, y, 0.0, m_renderer) == 0 || m_picker->GetCellId() < 0) {
        clear_selection();
        return;
    }
    const vtkIdType cell = m_picker->GetCellId();
    if (m_picker->GetActor() == m_links_actor.GetPointer()) {
        if (cell < static_cast<vtkIdType>(m_shown_links.size()))
            select_link(m_shown_links[cell]);
    } else if (m_picker->GetActor() == m_ancestor_links_actor.GetPointer()) {
        if (cell < static_cast<vtkIdType>(m_shown_ancestor_links.size()))
            select_link(m_shown_ancestor_links[cell]);
    } else {
        select_element(element_of_cell(cell));
    }
}

bool SolutionView::handle_key(char key, const std::string& sym) {
    m_message.clear();
    if (sym == "Escape") {
        clear_selection();
        return true;
    }
    switch (key) {
        case '+':
        case '=':
            m_tone.exposure *= std::sqrt(2.0);
            break;
        case '-':
        case '_':
            m_tone.exposure /= std::sqrt(2.0);
            break;
        case 'a':
            m_tone.exposure = m_auto_exposure;
            break;
        case ']':
            m_tone.gamma = std::min(m_tone.gamma + 0.1, 5.0);
            break;
        case '[':
            m_tone.gamma = std::max(m_tone.gamma - 0.1, 0.5);
            break;
        case 'e':
            m_options.edges = !m_options.edges;
            m_surface->GetProperty()->SetEdgeVisibility(m_options.edges);
            break;
        case 'g':
            m_options.gouraud = !m_options.gouraud;
            if (!m_solution->GetPointData()->GetArray(schema::kRadiosity))
                m_message = "no point-data 'radiosity': flat shading only";
            break;
        case 'c':
            m_options.colour =
                m_options.colour == ColourMode::radiosity ? ColourMode::level
                : m_options.colour == ColourMode::level   ? ColourMode::luminance
                                                          : ColourMode::radiosity;
            if (m_options.colour == ColourMode::level &&
                !m_solution->GetCellData()->GetArray(schema::kLevel)) {
                m_options.colour = ColourMode::luminance;
                m_message = "no 'level' array";
            }
            break;
        case 'h':
            for (auto& t : m_text) t->SetVisibility(!t->GetVisibility());
            return true;
        case 'l':
            toggle_ancestor_links();
            return true;
        case 'r':
            reset_camera();
            return true;
        default:
            return false;
    }
    update_colours();
    return true;
}

namespace {

/// Trackball camera plus the view's keys; a click without drag picks.
class ViewerStyle : public vtkInteractorStyleTrackballCamera {
  public:
    static ViewerStyle* New();
    vtkTypeMacro(ViewerStyle, vtkInteractorStyleTrackballCamera)

        SolutionView* view = nullptr;

    void OnChar() override {
        vtkRenderWindowInteractor* rwi = this->Interactor;
        const char key = rwi->GetKeyCode();
        const std::string sym = rwi->GetKeySym() ? rwi->GetKeySym() : "";
        if (key == 'q' || key == 'Q') {
            rwi->ExitCallback();
            return;
        }
        if (key == 'p') {
            const int* pos = rwi->GetEventPosition();
            view->pick(pos[0], pos[1]);
        } else if (!view->handle_key(key, sym)) {
            return;  // other trackball keys (w, s, f, j, t, 3, u) are not used
        }
        rwi->Render();
    }
    void OnLeftButtonDown() override {
        const int* pos = this->Interactor->GetEventPosition();
        m_press[0] = pos[0];
        m_press[1] = pos[1];
        vtkInteractorStyleTrackballCamera::OnLeftButtonDown();
    }
    void OnLeftButtonUp() override {
        vtkInteractorStyleTrackballCamera::OnLeftButtonUp();
        const int* pos = this->Interactor->GetEventPosition();
        if (std::abs(pos[0] - m_press[0]) + std::abs(pos[1] - m_press[1]) <= 3) {
            view->pick(pos[0], pos[1]);
            this->Interactor->Render();
        }
    }

  private:
    int m_press[2] = {0, 0};
};
vtkStandardNewMacro(ViewerStyle);

}  // namespace

void run_interactive(SolutionView& view, vtkRenderWindow* window) {
    vtkNew<vtkRenderWindowInteractor> interactor;
    vtkNew<ViewerStyle> style;
    style->view = &view;
    interactor->SetInteractorStyle(style);
    interactor->SetRenderWindow(window);
    window->Render();
    interactor->Initialize();
    interactor->Start();
}

}  // namespace lcts::view

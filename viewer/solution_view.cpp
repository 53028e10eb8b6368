// The solution view (solution_view.h): building the actors, the status
// line, the camera, selecting elements and links, picking and keys. The
// surface colours are in surface_colours.cpp, the links, highlight and shaft
// of a selection in link_drawing.cpp, the oracle's details in
// oracle_detail.cpp, the interactive window in interaction.cpp.
#include "viewer/solution_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkCoordinate.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkProperty.h>
#include <vtkStringArray.h>
#include <vtkTextProperty.h>

#include "radiosity/file_schema.h"
#include "viewer/input.h"
#include "viewer/view_parts.h"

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

}  // namespace

SolutionView::SolutionView(vtkSmartPointer<vtkPolyData> solution,
                           vtkSmartPointer<vtkPolyData> links, const ViewOptions& options)
    : m_solution(std::move(solution)),
      m_links(std::move(links)),
      m_options(options),
      m_detail(m_links, m_solution) {
    m_auto_exposure = auto_exposure(m_solution);
    m_tone.exposure = m_options.exposure.value_or(m_auto_exposure);
    m_tone.gamma = m_options.gamma;
    vtkMapper::SetResolveCoincidentTopologyToPolygonOffset();

    // Index elements and links
    vtkDataArray* ids = m_solution->GetCellData()->GetArray(schema::kElementId);
    for (vtkIdType c = 0; c < m_solution->GetNumberOfCells(); ++c)
        m_cell_of_element[ids ? static_cast<long long>(ids->GetComponent(c, 0)) : c] = c;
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
             m_surface, m_detail.actor(), m_links_actor, m_ancestor_links_actor,
             m_highlight, m_shaft, m_surface_bar, m_links_bar, m_text[0], m_text[1],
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

std::string SolutionView::cell_name(vtkIdType cell, const char* ids,
                                    const char* names) const {
    vtkDataArray* id = m_solution->GetCellData()->GetArray(ids);
    auto* table =
        vtkStringArray::SafeDownCast(m_solution->GetFieldData()->GetAbstractArray(names));
    if (id == nullptr || table == nullptr) return {};
    const auto i = static_cast<vtkIdType>(id->GetComponent(cell, 0));
    return i >= 0 && i < table->GetNumberOfValues() ? table->GetValue(i) : std::string();
}

bool SolutionView::select_element(long long element_id) {
    const auto it = m_cell_of_element.find(element_id);
    if (it == m_cell_of_element.end()) return false;
    const vtkIdType cell = it->second;
    m_selected_element = element_id;
    m_selected_link.reset();
    m_shaft->VisibilityOff();
    m_detail.hide();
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
    std::string info = line;
    // Names of any length, so not through the fixed buffer
    for (const auto& [ids, names] :
         {std::pair{schema::kSurfaceId, schema::kSurfaceNames},
          std::pair{schema::kMaterialId, schema::kMaterialNames}}) {
        const std::string name = cell_name(cell, ids, names);
        if (!name.empty()) info += "  " + name;
    }
    n = std::snprintf(line, sizeof line, "\nB = (%.4g, %.4g, %.4g)", b[0], b[1], b[2]);
    if (vtkDataArray* e = cd->GetArray(schema::kEmission)) {
        double em[3];
        e->GetTuple(cell, em);
        if (em[0] > 0 || em[1] > 0 || em[2] > 0)
            n += std::snprintf(line + n, sizeof line - n, "\nE = (%.4g, %.4g, %.4g)",
                               em[0], em[1], em[2]);
    }
    info += line;
    m_info = info;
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

    const ShaftShown shaft = show_shaft(link, src, rcv);

    const double ff = cd->GetArray(schema::kFormFactor)->GetComponent(link, 0);
    vtkDataArray* vis = cd->GetArray(schema::kVisibility);
    char line[512];
    std::snprintf(
        line, sizeof line,
        "link %lld: source %lld -> receiver %lld\nF = %.4g   V = %s\nshaft: %zu "
        "faces%s",
        link, src, rcv, ff,
        vis ? std::to_string(vis->GetComponent(link, 0)).c_str() : "n/a", shaft.faces,
        shaft.both_polygons ? "" : " (an interior element: no polygon)");
    m_info = line;
    const std::string detail = m_detail.show(link);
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
    m_detail.hide();
    m_info.clear();
    update_status();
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

}  // namespace lcts::view

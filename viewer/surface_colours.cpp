// The surface colours of a solution view: the tone-mapped radiosity (per
// vertex or per cell), the quadtree level or the luminance on a colour map,
// with the matching colour bar.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <vtkCellData.h>
#include <vtkPointData.h>
#include <vtkTextProperty.h>
#include <vtkVariant.h>

#include "radiosity/file_schema.h"
#include "viewer/solution_view.h"
#include "viewer/view_parts.h"

namespace lcts::view {

namespace schema = radiosity::schema;

// (view_parts.h) Range of the strictly positive finite values of a 1-component array, for
// a log-scaled colour map; (1e-6, 1) when there are none.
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

}  // namespace lcts::view

#include "viewer/tone_map.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>

#include "radiosity/exposure.h"
#include "radiosity/file_schema.h"

namespace lcts::view {

namespace schema = radiosity::schema;

std::array<unsigned char, 3> tone_map(const double rgb[3], const ToneMap& map) {
    std::array<unsigned char, 3> out{};
    for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(rgb[c])) return {255, 0, 255};
        const double v = std::pow(std::max(0.0, map.exposure * rgb[c]), 1.0 / map.gamma);
        out[c] = static_cast<unsigned char>(std::lround(255.0 * std::min(v, 1.0)));
    }
    return out;
}

vtkSmartPointer<vtkUnsignedCharArray> tone_map_array(vtkDataArray* rgb,
                                                     const ToneMap& map) {
    auto out = vtkSmartPointer<vtkUnsignedCharArray>::New();
    out->SetName("display_rgb");
    out->SetNumberOfComponents(3);
    out->SetNumberOfTuples(rgb->GetNumberOfTuples());
    double v[3];
    for (vtkIdType i = 0; i < rgb->GetNumberOfTuples(); ++i) {
        rgb->GetTuple(i, v);
        const auto b = tone_map(v, map);
        out->SetTypedTuple(i, b.data());
    }
    return out;
}

vtkSmartPointer<vtkDataArray> luminance_array(vtkDataArray* rgb) {
    auto out = vtkSmartPointer<vtkFloatArray>::New();
    out->SetName("luminance");
    out->SetNumberOfTuples(rgb->GetNumberOfTuples());
    double v[3];
    for (vtkIdType i = 0; i < rgb->GetNumberOfTuples(); ++i) {
        rgb->GetTuple(i, v);
        out->SetValue(i, static_cast<float>(luminance(v)));
    }
    return out;
}

namespace {

/// Area of polygon `cell` of `data` (Newell's formula; any planar polygon).
double polygon_area(vtkPolyData* data, vtkIdType cell, vtkIdList* ids) {
    data->GetCellPoints(cell, ids);
    double n[3] = {0, 0, 0}, p[3], q[3];
    const vtkIdType k = ids->GetNumberOfIds();
    for (vtkIdType i = 0; i < k; ++i) {
        data->GetPoint(ids->GetId(i), p);
        data->GetPoint(ids->GetId((i + 1) % k), q);
        n[0] += (p[1] - q[1]) * (p[2] + q[2]);
        n[1] += (p[2] - q[2]) * (p[0] + q[0]);
        n[2] += (p[0] - q[0]) * (p[1] + q[1]);
    }
    return 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

}  // namespace

double auto_exposure(vtkPolyData* solution) {
    vtkDataArray* radiosity = solution->GetCellData()->GetArray(schema::kRadiosity);
    vtkDataArray* emission = solution->GetCellData()->GetArray(schema::kEmission);
    std::vector<std::pair<double, double>> lum_area;  // (luminance, area)
    vtkNew<vtkIdList> ids;
    double v[3];
    for (int pass = 0; pass < 2 && lum_area.empty(); ++pass) {
        for (vtkIdType c = 0; c < solution->GetNumberOfCells(); ++c) {
            if (pass == 0 && emission != nullptr) {
                emission->GetTuple(c, v);
                if (v[0] > 0.0 || v[1] > 0.0 || v[2] > 0.0) continue;
            }
            radiosity->GetTuple(c, v);
            const double l = luminance(v);
            if (std::isfinite(l))
                lum_area.emplace_back(l, polygon_area(solution, c, ids));
        }
    }
    return radiosity::auto_exposure(std::move(lum_area));
}

}  // namespace lcts::view

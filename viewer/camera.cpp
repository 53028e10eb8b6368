#include "viewer/camera.h"

#include <cmath>
#include <stdexcept>

#include <vtkDataArray.h>
#include <vtkFieldData.h>

#include "radiosity/camera_text.h"
#include "radiosity/file_schema.h"

namespace lcts::view {
namespace {

CameraSpec spec_of(const radiosity::CameraValues& v) {
    return {v.from, v.at, v.up, v.angle};
}

}  // namespace

CameraSpec cornell_camera() {
    CameraSpec c;
    c.from = {278.0, 273.0, -800.0};
    c.at = {278.0, 273.0, 0.0};
    c.up = {0.0, 1.0, 0.0};
    c.fov_degrees = 2.0 * std::atan(0.0125 / 0.035) * 180.0 / M_PI;
    return c;
}

CameraSpec parse_camera(const std::string& text) {
    radiosity::CameraValues v;
    if (const std::string problem = radiosity::parse_camera_text(text, v);
        !problem.empty())
        throw std::invalid_argument(problem);
    return spec_of(v);
}

std::optional<CameraSpec> camera_from_field_data(vtkPolyData* data) {
    vtkDataArray* a = data->GetFieldData()->GetArray(radiosity::schema::kCamera);
    if (a == nullptr || a->GetNumberOfComponents() * a->GetNumberOfTuples() != 10)
        return std::nullopt;
    double v[10];
    for (int i = 0; i < 10; ++i)
        v[i] = a->GetComponent(i / a->GetNumberOfComponents(),
                               i % a->GetNumberOfComponents());
    const radiosity::CameraValues c = radiosity::camera_from_values(v);
    if (!radiosity::camera_problem(c).empty()) return std::nullopt;
    return spec_of(c);
}

std::optional<CameraSpec> scene_camera(vtkPolyData* data) {
    if (auto c = camera_from_field_data(data)) return c;
    double b[6];
    data->GetBounds(b);
    const bool cornell = b[0] > -20 && b[1] < 580 && b[2] > -20 && b[3] < 580 &&
                         b[4] > -20 && b[5] < 580 && b[1] - b[0] > 400 &&
                         b[3] - b[2] > 400;
    if (cornell) return cornell_camera();
    return std::nullopt;
}

void apply_camera(const CameraSpec& spec, vtkCamera* camera) {
    camera->SetPosition(spec.from.data());
    camera->SetFocalPoint(spec.at.data());
    camera->SetViewUp(spec.up.data());
    camera->SetViewAngle(spec.fov_degrees);
    camera->OrthogonalizeViewUp();
}

}  // namespace lcts::view

#pragma once
// Helpers shared by the files of the solution view (solution_view.cpp,
// surface_colours.cpp); not part of the viewer's interface.

#include <utility>

#include <vtkDataArray.h>
#include <vtkLookupTable.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>

namespace lcts::view {

/// Range of the strictly positive finite values of a 1-component array, for
/// a log-scaled colour map; (1e-6, 1) when there are none.
std::pair<double, double> positive_range(vtkDataArray* a);

/// A hidden colour bar of `lut` titled `title`.
vtkSmartPointer<vtkScalarBarActor> make_bar(vtkLookupTable* lut, const char* title);

}  // namespace lcts::view

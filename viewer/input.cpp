#include "viewer/input.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <system_error>

#include <vtkAbstractArray.h>
#include <vtkAlgorithm.h>
#include <vtkCell.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkFieldData.h>
#include <vtkGenericDataObjectReader.h>
#include <vtkIdList.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "radiosity/file_schema.h"
#include "viewer/link_selection.h"

namespace lcts::view {

namespace schema = radiosity::schema;
namespace {

std::mutex g_messages_mutex;
std::vector<std::string> g_errors;

/// Keeps the message of a VTK error ("ERROR: In f.cxx, line 12\nvtkX (0x..): text")
/// and drops its header, so that it fits on one line.
std::string one_line(const std::string& text) {
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line)) {
        if (line.empty() || line.rfind("ERROR: In ", 0) == 0 ||
            line.rfind("Warning: In ", 0) == 0)
            continue;
        // Strip "vtkClassName (0x1234): "
        if (line.rfind("vtk", 0) == 0) {
            const auto pos = line.find("): ");
            if (pos != std::string::npos) line = line.substr(pos + 3);
        }
        if (!out.empty()) out += ' ';
        out += line;
    }
    return out;
}

class CapturingOutputWindow : public vtkOutputWindow {
  public:
    static CapturingOutputWindow* New();
    vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow)

        void DisplayText(const char* text) override {
        if (text == nullptr || GetCurrentMessageType() != MESSAGE_TYPE_ERROR) return;
        const std::lock_guard<std::mutex> lock(g_messages_mutex);
        g_errors.push_back(one_line(text));
    }
};
vtkStandardNewMacro(CapturingOutputWindow);

/// An array name in a message: 'name'.
std::string quoted(const char* name) {
    return std::string("'") + name + "'";
}

std::string lower_extension(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

/// Throws when the reader reported an error while reading `file`.
void check_reader(const std::filesystem::path& file, vtkAlgorithm* reader,
                  const char* what) {
    const std::vector<std::string> errors = take_vtk_errors();
    if (errors.empty() && reader->GetErrorCode() == 0) return;
    std::string problem = std::string("cannot read as ") + what;
    if (!errors.empty()) problem += " (" + errors.front() + ")";
    throw ViewerInputError(file, problem);
}

/// The refusal of cell `c`, of the wrong kind for a links file (`lines`) or a
/// solution.
ViewerInputError wrong_cell(const std::filesystem::path& file, vtkIdType c, bool lines) {
    return ViewerInputError(
        file, "cell " + std::to_string(c) + " is not a " +
                  (lines ? "line (not a links file?)" : "polygon (not a surface mesh?)"));
}

/// The surface cells of `data` as polygons, one per cell and in cell order,
/// with the point and cell data shared.
vtkSmartPointer<vtkPolyData> to_polygons(const std::filesystem::path& file,
                                         vtkDataSet* data, bool lines) {
    auto out = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(data->GetNumberOfPoints());
    for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
        points->SetPoint(i, data->GetPoint(i));
    vtkNew<vtkCellArray> cells;
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c) {
        const int type = data->GetCellType(c);
        data->GetCellPoints(c, ids);
        const bool ok = lines ? (type == VTK_LINE || type == VTK_POLY_LINE)
                              : (type == VTK_TRIANGLE || type == VTK_QUAD ||
                                 type == VTK_POLYGON || type == VTK_PIXEL);
        if (!ok) throw wrong_cell(file, c, lines);
        if (type == VTK_PIXEL && ids->GetNumberOfIds() != 4)
            throw ViewerInputError(file, "cell " + std::to_string(c) +
                                             " is a pixel without four points");
        if (type == VTK_PIXEL) {  // pixel order 0 1 3 2 → polygon order 0 1 2 3
            const vtkIdType quad[4] = {ids->GetId(0), ids->GetId(1), ids->GetId(3),
                                       ids->GetId(2)};
            cells->InsertNextCell(4, quad);
        } else {
            cells->InsertNextCell(ids);
        }
    }
    out->SetPoints(points);
    if (lines)
        out->SetLines(cells);
    else
        out->SetPolys(cells);
    out->GetPointData()->ShallowCopy(data->GetPointData());
    out->GetCellData()->ShallowCopy(data->GetCellData());
    out->GetFieldData()->ShallowCopy(data->GetFieldData());
    return out;
}

/// Throws when a cell of `data` names a point the data does not have. The
/// connectivity arrays are checked as read (VTK's own cell queries may crash
/// on such ids); data sets other than polydata and unstructured grids number
/// their points implicitly.
void check_point_ids(const std::filesystem::path& file, vtkDataSet* data) {
    const vtkIdType points = data->GetNumberOfPoints();
    if (points == 0) throw ViewerInputError(file, "has cells but no points");
    std::vector<vtkCellArray*> arrays;
    if (auto* poly = vtkPolyData::SafeDownCast(data))
        arrays = {poly->GetVerts(), poly->GetLines(), poly->GetPolys(),
                  poly->GetStrips()};
    else if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data))
        arrays = {grid->GetCells()};
    for (vtkCellArray* cells : arrays) {
        if (cells == nullptr) continue;
        vtkDataArray* ids = cells->GetConnectivityArray();
        for (vtkIdType i = 0; i < ids->GetNumberOfTuples(); ++i) {
            const double id = ids->GetComponent(i, 0);
            if (!(id >= 0 && id < static_cast<double>(points)))
                throw ViewerInputError(
                    file, "a cell names point " +
                              std::to_string(static_cast<long long>(id)) +
                              ", but the file has " + std::to_string(points) + " points");
        }
    }
}

/// Throws at the first line of fewer than two points or polygon of fewer than
/// three: VTK takes such a cell for an empty one, and its cell queries crash
/// on it.
void check_cell_sizes(const std::filesystem::path& file, vtkPolyData* data, bool lines) {
    vtkCellArray* cells = lines ? data->GetLines() : data->GetPolys();
    const vtkIdType least = lines ? 2 : 3;
    for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
        if (cells->GetCellSize(c) < least)
            throw ViewerInputError(file, "cell " + std::to_string(c) + " has " +
                                             std::to_string(cells->GetCellSize(c)) +
                                             " points; a " + (lines ? "line" : "polygon") +
                                             " needs at least " + std::to_string(least));
}

/// Refuses a VTK XML file in which one point-data or cell-data block names two
/// arrays alike: VTK 9.1's XML reader crashes on such a file instead of
/// failing. Only the XML before the appended binary data is scanned.
void check_xml_array_names(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text = text.substr(0, text.find("<AppendedData"));
    for (const char* group : {"PointData", "CellData"}) {
        const std::string open = std::string("<") + group, close = std::string("</") + group;
        for (std::size_t at = text.find(open); at != std::string::npos;
             at = text.find(open, at + 1)) {
            const std::size_t end = std::min(text.find(close, at), text.size());
            std::vector<std::string> names;
            for (std::size_t a = text.find("<DataArray", at); a < end;
                 a = text.find("<DataArray", a + 1)) {
                const std::size_t tag_end = std::min(text.find('>', a), end);
                const std::size_t n = text.find(" Name=\"", a);
                if (n >= tag_end) continue;
                const std::size_t q = text.find('"', n + 7);
                if (q >= tag_end) continue;
                const std::string name = text.substr(n + 7, q - n - 7);
                if (std::find(names.begin(), names.end(), name) != names.end())
                    throw ViewerInputError(
                        file, std::string(group == std::string("CellData") ? "cell" : "point") +
                                  " data holds two arrays named '" + name +
                                  "' (byte offset " + std::to_string(n + 1) + ")");
                names.push_back(name);
            }
        }
    }
}

/// Reads any of the supported formats; `lines` selects which cells a
/// polydata must consist of.
vtkSmartPointer<vtkPolyData> read_any(const std::filesystem::path& file, bool lines) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
        throw ViewerInputError(file, "cannot open: no such file");
    if (std::filesystem::is_directory(file, ec))
        throw ViewerInputError(file, "cannot open: is a directory");
    const auto size = std::filesystem::file_size(file, ec);
    if (ec) throw ViewerInputError(file, "cannot open: " + ec.message());
    if (size == 0) throw ViewerInputError(file, "file is empty");

    take_vtk_errors();
    const std::string ext = lower_extension(file);
    vtkSmartPointer<vtkDataSet> data;
    if (ext == ".vtp" || ext == ".vtu") check_xml_array_names(file);
    if (ext == ".vtp") {
        vtkNew<vtkXMLPolyDataReader> reader;
        reader->SetFileName(file.string().c_str());
        reader->Update();
        check_reader(file, reader, "VTK XML PolyData");
        data = reader->GetOutput();
    } else if (ext == ".vtu") {
        vtkNew<vtkXMLUnstructuredGridReader> reader;
        reader->SetFileName(file.string().c_str());
        reader->Update();
        check_reader(file, reader, "VTK XML UnstructuredGrid");
        data = reader->GetOutput();
    } else if (ext == ".vtk") {
        vtkNew<vtkGenericDataObjectReader> reader;
        reader->SetFileName(file.string().c_str());
        reader->ReadAllScalarsOn();
        reader->ReadAllVectorsOn();
        reader->ReadAllFieldsOn();
        reader->Update();
        check_reader(file, reader, "legacy VTK data");
        data = vtkDataSet::SafeDownCast(reader->GetOutput());
        if (data == nullptr)
            throw ViewerInputError(file, "legacy VTK file holds no data set");
    } else {
        throw ViewerInputError(
            file, "unknown extension '" + ext + "' (expected .vtp, .vtu or .vtk)");
    }
    if (data == nullptr || data->GetNumberOfCells() == 0)
        throw ViewerInputError(file,
                               std::string("holds no ") + (lines ? "lines" : "polygons"));
    check_point_ids(file, data);

    // Polydata of the right kind is used as is, other polydata refused at its
    // first cell of another kind (VTK numbers verts, lines, polys, strips; its
    // cell queries may crash on such files); other data sets are converted.
    if (auto* poly = vtkPolyData::SafeDownCast(data)) {
        const vtkIdType verts = poly->GetNumberOfVerts(),
                        n_lines = poly->GetNumberOfLines();
        if ((lines ? n_lines : poly->GetNumberOfPolys()) == poly->GetNumberOfCells()) {
            check_cell_sizes(file, poly, lines);
            return poly;
        }
        const vtkIdType other = verts > 0     ? 0
                                : lines       ? n_lines
                                : n_lines > 0 ? 0
                                              : poly->GetNumberOfPolys();
        throw wrong_cell(file, other, lines);
    }
    vtkSmartPointer<vtkPolyData> converted = to_polygons(file, data, lines);
    check_cell_sizes(file, converted, lines);
    return converted;
}

/// The cell-data array `name` with `components` components, or nullptr
/// (absent); throws when it exists with the wrong shape.
vtkDataArray* cell_array(const std::filesystem::path& file, vtkPolyData* data,
                         const char* name, int components, bool required) {
    vtkDataArray* a = data->GetCellData()->GetArray(name);
    if (a == nullptr) {
        if (required)
            throw ViewerInputError(file,
                                   std::string("has no cell-data array '") + name + "'");
        return nullptr;
    }
    if (a->GetNumberOfComponents() != components ||
        a->GetNumberOfTuples() != data->GetNumberOfCells())
        throw ViewerInputError(
            file, std::string("cell-data array '") + name + "' has " +
                      std::to_string(a->GetNumberOfComponents()) + " components and " +
                      std::to_string(a->GetNumberOfTuples()) + " tuples; expected " +
                      std::to_string(components) + " and one per cell");
    return a;
}

/// Throws when field data `element_parent`, if present, is not a forest of
/// integer element ids that covers every element a link names.
void check_hierarchy(const std::filesystem::path& file, vtkPolyData* data) {
    vtkDataArray* a = data->GetFieldData()->GetArray(schema::kElementParent);
    if (a == nullptr) return;
    const std::string name = "field-data array " + quoted(schema::kElementParent);
    if (a->GetNumberOfComponents() != 1 || a->GetNumberOfTuples() == 0)
        throw ViewerInputError(file, name +
                                         " must have 1 component and one tuple per "
                                         "element");
    for (vtkIdType e = 0; e < a->GetNumberOfTuples(); ++e) {
        const double p = a->GetComponent(e, 0);
        if (p != std::floor(p))
            throw ViewerInputError(file, name + ": element " + std::to_string(e) +
                                             " has parent " + std::to_string(p) +
                                             ", not an element id");
    }
    if (const std::string problem = hierarchy_problem(element_parents(data));
        !problem.empty())
        throw ViewerInputError(file, name + ": " + problem);
    const auto n = static_cast<double>(a->GetNumberOfTuples());
    for (const char* end : {schema::kSourceElement, schema::kReceiverElement}) {
        vtkDataArray* ids = data->GetCellData()->GetArray(end);
        for (vtkIdType l = 0; l < data->GetNumberOfCells(); ++l) {
            const double id = ids->GetComponent(l, 0);
            if (!(id >= 0 && id < n))
                throw ViewerInputError(
                    file, "link " + std::to_string(l) + ": " + end + " " +
                              std::to_string(static_cast<long long>(id)) +
                              " is not below the " +
                              std::to_string(a->GetNumberOfTuples()) + " entries of " +
                              name);
        }
    }
}

/// Throws when field data `schema_version` is there but is no version this
/// reader knows (absent: version 1; every version up to schema::kVersion
/// only adds arrays, so all of them read alike).
void check_version(const std::filesystem::path& file, vtkPolyData* data) {
    vtkDataArray* a = data->GetFieldData()->GetArray(schema::kVersionKey);
    if (a == nullptr) return;
    const std::string name = "field-data array " + quoted(schema::kVersionKey);
    if (a->GetNumberOfComponents() != 1 || a->GetNumberOfTuples() != 1)
        throw ViewerInputError(file, name + " must hold one integer");
    const double v = a->GetComponent(0, 0);
    if (!(v >= 1 && v == std::floor(v)))
        throw ViewerInputError(
            file, name + " is " + std::to_string(v) + ", not a schema version");
    if (v > schema::kVersion)
        throw ViewerInputError(
            file, "schema version " + std::to_string(static_cast<long long>(v)) +
                      " is newer than this viewer reads (1 to " +
                      std::to_string(schema::kVersion) + "): update radiosity-view");
}

/// Throws when cell data `ids` is there and some id is neither −1 nor an
/// index into the field-data string array `names`.
void check_name_table(const std::filesystem::path& file, vtkPolyData* data,
                      const char* ids, const char* names) {
    vtkDataArray* id = data->GetCellData()->GetArray(ids);
    if (id == nullptr) return;
    vtkAbstractArray* table = data->GetFieldData()->GetAbstractArray(names);
    const vtkIdType n = table ? table->GetNumberOfValues() : 0;
    for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c) {
        const double v = id->GetComponent(c, 0);
        if (v != -1 && !(v >= 0 && v < static_cast<double>(n) && v == std::floor(v)))
            throw ViewerInputError(
                file, "cell " + std::to_string(c) + ": " + quoted(ids) + " " +
                          std::to_string(v) + " is not an index into the " +
                          std::to_string(n) + " entries of " + quoted(names));
    }
}

}  // namespace

void capture_vtk_messages() {
    static const bool installed = [] {
        vtkNew<CapturingOutputWindow> window;
        vtkOutputWindow::SetInstance(window);
        vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
        return true;
    }();
    (void)installed;
}

std::vector<std::string> take_vtk_errors() {
    const std::lock_guard<std::mutex> lock(g_messages_mutex);
    std::vector<std::string> out;
    out.swap(g_errors);
    return out;
}

vtkSmartPointer<vtkPolyData> read_solution(const std::filesystem::path& file) {
    vtkSmartPointer<vtkPolyData> data = read_any(file, false);
    check_version(file, data);
    cell_array(file, data, schema::kRadiosity, 3, true);
    for (const char* name :
         {schema::kLevel, schema::kPatchId, schema::kPrimitiveId, schema::kElementId,
          schema::kLuminance, schema::kDisplayLuminance, schema::kArea,
          schema::kSurfaceId, schema::kMaterialId})
        cell_array(file, data, name, 1, false);
    for (const char* name :
         {schema::kEmission, schema::kReflectance, schema::kIrradiance})
        cell_array(file, data, name, 3, false);
    check_name_table(file, data, schema::kSurfaceId, schema::kSurfaceNames);
    check_name_table(file, data, schema::kMaterialId, schema::kMaterialNames);
    if (vtkDataArray* p = data->GetPointData()->GetArray(schema::kRadiosity)) {
        if (p->GetNumberOfComponents() != 3 ||
            p->GetNumberOfTuples() != data->GetNumberOfPoints())
            throw ViewerInputError(file,
                                   "point-data array " + quoted(schema::kRadiosity) +
                                       " must have 3 components and one tuple per point");
    }
    return data;
}

std::vector<long long> element_parents(vtkPolyData* links) {
    vtkDataArray* a = links->GetFieldData()->GetArray(schema::kElementParent);
    std::vector<long long> parent;
    if (a == nullptr) return parent;
    parent.reserve(static_cast<std::size_t>(a->GetNumberOfTuples()));
    for (vtkIdType e = 0; e < a->GetNumberOfTuples(); ++e)
        parent.push_back(static_cast<long long>(a->GetComponent(e, 0)));
    return parent;
}

void check_links_match(const std::filesystem::path& links_file, vtkPolyData* links,
                       vtkPolyData* solution) {
    vtkDataArray* parent = links->GetFieldData()->GetArray(schema::kElementParent);
    if (parent == nullptr) return;
    vtkDataArray* ids = solution->GetCellData()->GetArray(schema::kElementId);
    for (vtkIdType c = 0; c < solution->GetNumberOfCells(); ++c) {
        const double id = ids ? ids->GetComponent(c, 0) : static_cast<double>(c);
        if (!(id >= 0 && id < static_cast<double>(parent->GetNumberOfTuples())))
            throw ViewerInputError(
                links_file, "field-data array " + quoted(schema::kElementParent) +
                                " has " + std::to_string(parent->GetNumberOfTuples()) +
                                " entries but the solution has element " +
                                std::to_string(static_cast<long long>(id)) +
                                " (links of another solution?)");
    }
}

vtkSmartPointer<vtkPolyData> read_links(const std::filesystem::path& file) {
    vtkSmartPointer<vtkPolyData> data = read_any(file, true);
    for (const char* name :
         {schema::kFormFactor, schema::kSourceElement, schema::kReceiverElement})
        cell_array(file, data, name, 1, true);
    cell_array(file, data, schema::kVisibility, 1, false);
    check_hierarchy(file, data);
    vtkDataArray* first = cell_array(file, data, schema::kDetailFirst, 1, false);
    vtkDataArray* count = cell_array(file, data, schema::kDetailCount, 1, false);
    if ((first == nullptr) != (count == nullptr))
        throw ViewerInputError(file, "has only one of " + quoted(schema::kDetailFirst) +
                                         " and " + quoted(schema::kDetailCount));
    if (first == nullptr) return data;
    // The ranges must lie in the one flat array of the details' kind
    vtkFieldData* fd = data->GetFieldData();
    vtkDataArray* cells = fd->GetArray(schema::kDetailCellBoxes);
    vtkDataArray* candidates = fd->GetArray(schema::kDetailPrimitives);
    if ((cells == nullptr) == (candidates == nullptr))
        throw ViewerInputError(file,
                               quoted(schema::kDetailFirst) +
                                   " needs exactly one of the field-data arrays " +
                                   quoted(schema::kDetailCellBoxes) + " (cells) and " +
                                   quoted(schema::kDetailPrimitives) + " (primitives)");
    vtkDataArray* flat = cells ? cells : candidates;
    if (flat->GetNumberOfComponents() != (cells ? 6 : 1))
        throw ViewerInputError(file, std::string("field-data array '") + flat->GetName() +
                                         "' must have " +
                                         (cells ? "6 components" : "1 component"));
    for (const char* name : {schema::kDetailCellKinds, schema::kDetailPrimitiveRoles}) {
        vtkDataArray* a = fd->GetArray(name);
        if (a && (a->GetNumberOfComponents() != 1 ||
                  a->GetNumberOfTuples() != flat->GetNumberOfTuples()))
            throw ViewerInputError(file, std::string("field-data array '") + name +
                                             "' must have one value per entry of '" +
                                             flat->GetName() + "'");
    }
    const double size = static_cast<double>(flat->GetNumberOfTuples());
    for (vtkIdType l = 0; l < data->GetNumberOfCells(); ++l) {
        const double f = first->GetComponent(l, 0), n = count->GetComponent(l, 0);
        if (!(f >= 0 && n >= 0 && f + n <= size))
            throw ViewerInputError(file, "link " + std::to_string(l) + ": " +
                                             quoted(schema::kDetailFirst) + "/" +
                                             quoted(schema::kDetailCount) +
                                             " lie outside " + quoted(flat->GetName()));
    }
    return data;
}

}  // namespace lcts::view

// Structure-aware libFuzzer target for the viewer's readers of solutions and
// links files (viewer/input.cpp). Fuzzing VTK's XML parser would find VTK's
// bugs, not ours, so the input bytes choose a well-formed VTK XML PolyData
// file instead: point and cell counts, cell sizes and point ids, and the
// point, cell and field arrays (a schema name or another one, type,
// components, tuples, values with NaN, infinities, huge and negative numbers
// among them, ASCII or base64 binary). The file is written to a temporary
// `.vtp` and read as a solution and as a links file. Each read must throw
// ViewerInputError or return data that meets the reader's contract; anything
// else (another exception, a crash, a sanitizer report) aborts the run with
// the input saved.

#include <fuzzer/FuzzedDataProvider.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "radiosity/file_schema.h"
#include "viewer/input.h"
#include "viewer/link_selection.h"

namespace {

namespace schema = radiosity::schema;

[[noreturn]] void report(const std::string& what) {
    std::fprintf(stderr, "fuzz target: %s\n", what.c_str());
    std::abort();
}

// Every array name of the file schema.
constexpr const char* kNames[] = {
    schema::kRadiosity,        schema::kEmission,
    schema::kReflectance,      schema::kLevel,
    schema::kPatchId,          schema::kPrimitiveId,
    schema::kElementId,        schema::kCamera,
    schema::kFormFactor,       schema::kVisibility,
    schema::kSourceElement,    schema::kReceiverElement,
    schema::kSourcePolygon,    schema::kReceiverPolygon,
    schema::kDetailFirst,      schema::kDetailCount,
    schema::kElementParent,    schema::kDetailCellBoxes,
    schema::kDetailCellNodes,  schema::kDetailCellKinds,
    schema::kDetailPrimitives, schema::kDetailPrimitiveRoles,
    schema::kVersionKey};

constexpr const char* kTypes[] = {"Float32", "Float64", "Int32", "Int64", "UInt8"};

// A value: small ids and counts most often, then the special numbers.
double value(FuzzedDataProvider& in, int points) {
    switch (in.ConsumeIntegralInRange(0, 11)) {
        case 0:
            return 0.0;
        case 1:
            return 1.0;
        case 2:
            return -1.0;
        case 3:
            return std::numeric_limits<double>::quiet_NaN();
        case 4:
            return std::numeric_limits<double>::infinity();
        case 5:
            return -std::numeric_limits<double>::infinity();
        case 6:
            return 3.4e38;
        case 7:
            return -1e300;
        case 8:
            return 0.5;
        case 9:
            return in.ConsumeFloatingPoint<double>();
        default:
            return in.ConsumeIntegralInRange(0, points + 2);
    }
}

// The values as stored in an array of type `type` (integers saturate, NaN → 0).
template <class T>
T stored(double v) {
    if constexpr (std::numeric_limits<T>::is_integer) {
        if (!(v == v)) return 0;
        if (v <= static_cast<double>(std::numeric_limits<T>::lowest()))
            return std::numeric_limits<T>::lowest();
        if (v >= static_cast<double>(std::numeric_limits<T>::max()))
            return std::numeric_limits<T>::max();
        return static_cast<T>(v);
    } else {
        return static_cast<T>(v);
    }
}

std::string base64(const std::string& bytes) {
    static const char* k =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const auto n =
            static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16 |
            static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8 |
            static_cast<unsigned char>(bytes[i + 2]);
        out += {k[n >> 18], k[(n >> 12) & 63], k[(n >> 6) & 63], k[n & 63]};
    }
    if (i < bytes.size()) {
        std::uint32_t n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i]))
                          << 16;
        if (i + 1 < bytes.size())
            n |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1]))
                 << 8;
        out += k[n >> 18];
        out += k[(n >> 12) & 63];
        out += i + 1 < bytes.size() ? k[(n >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

template <class T>
std::string encode(const std::vector<double>& values, bool binary) {
    std::ostringstream text;
    std::string raw;
    for (double v : values) {
        const T x = stored<T>(v);
        if (binary) {
            raw.append(reinterpret_cast<const char*>(&x), sizeof x);
        } else {
            text.precision(17);
            text << +x << ' ';
        }
    }
    if (!binary) return text.str();
    const auto n = static_cast<std::uint32_t>(raw.size());
    return base64(std::string(reinterpret_cast<const char*>(&n), sizeof n) + raw);
}

std::string data_array(const std::string& type, const std::string& name, int components,
                       const std::vector<double>& values, bool binary, bool field) {
    std::string body;
    if (type == "Float32")
        body = encode<float>(values, binary);
    else if (type == "Float64")
        body = encode<double>(values, binary);
    else if (type == "Int32")
        body = encode<std::int32_t>(values, binary);
    else if (type == "Int64")
        body = encode<std::int64_t>(values, binary);
    else
        body = encode<std::uint8_t>(values, binary);
    std::string out = "<DataArray type=\"" + type + "\"";
    if (!name.empty()) out += " Name=\"" + name + "\"";
    out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
    if (field)
        out += " NumberOfTuples=\"" +
               std::to_string(values.size() / static_cast<std::size_t>(components)) +
               "\"";
    out += std::string(" format=\"") + (binary ? "binary" : "ascii") + "\">" + body +
           "</DataArray>\n";
    return out;
}

// Up to 8 arrays of one attribute group; `expected` is the group's natural
// tuple count (points or cells; the cells for field data too). Names are
// distinct within the group: VTK 9.1's XML reader itself crashes on two cell
// arrays of one name (in vtkXMLPolyDataReader::ReadArrayForCells); the viewer
// refuses such files before VTK reads them (ViewerInput.RepeatedArrayNames*).
std::string arrays(FuzzedDataProvider& in, int expected, int points, bool field) {
    std::string out;
    std::set<std::string> names;
    const int n = in.ConsumeIntegralInRange(0, 8);
    for (int a = 0; a < n; ++a) {
        std::string name;
        if (in.ConsumeBool()) {
            name =
                kNames[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kNames) - 1)];
        } else {
            const int len = in.ConsumeIntegralInRange(0, 6);
            for (int i = 0; i < len; ++i)
                name += static_cast<char>('a' + in.ConsumeIntegralInRange(0, 25));
        }
        if (!names.insert(name).second) continue;
        const std::string type =
            kTypes[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kTypes) - 1)];
        const int components = in.ConsumeIntegralInRange(1, 12);
        int tuples = expected;
        switch (in.ConsumeIntegralInRange(0, 3)) {
            case 0:
                tuples = expected + 1;
                break;
            case 1:
                tuples = std::max(0, expected - 1);
                break;
            case 2:
                tuples = in.ConsumeIntegralInRange(0, 40);
                break;
            default:
                break;
        }
        if (field && tuples == 0) tuples = 1;
        std::vector<double> values(static_cast<std::size_t>(tuples * components));
        for (double& v : values) v = value(in, points);
        out += data_array(type, name, components, values, in.ConsumeBool(), field);
    }
    return out;
}

// One cell block (Verts, Lines, Strips or Polys) of up to 16 cells.
std::string cells(FuzzedDataProvider& in, const char* block, int count, int points) {
    std::vector<double> connectivity, offsets;
    for (int c = 0; c < count; ++c) {
        const int size = in.ConsumeIntegralInRange(1, 6);
        for (int i = 0; i < size; ++i)
            connectivity.push_back(
                in.ConsumeIntegralInRange(0, 15) == 0
                    ? in.ConsumeIntegralInRange(-2, points + 3)
                    : in.ConsumeIntegralInRange(0, std::max(0, points - 1)));
        offsets.push_back(static_cast<double>(connectivity.size()));
    }
    const bool binary = in.ConsumeBool();
    return std::string("<") + block + ">\n" +
           data_array("Int64", "connectivity", 1, connectivity, binary, false) +
           data_array("Int64", "offsets", 1, offsets, binary, false) + "</" + block +
           ">\n";
}

std::string polydata_file(FuzzedDataProvider& in) {
    const int points = in.ConsumeIntegralInRange(0, 24);
    const char* blocks[] = {"Verts", "Lines", "Strips", "Polys"};
    int count[4];
    for (int& c : count)
        c = in.ConsumeIntegralInRange(0, 3) == 0 ? in.ConsumeIntegralInRange(0, 16) : 0;
    count[in.ConsumeBool() ? 1 : 3] = in.ConsumeIntegralInRange(0, 16);
    const int n_cells = count[0] + count[1] + count[2] + count[3];
    std::string s =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
        "byte_order=\"LittleEndian\" header_type=\"UInt32\">\n<PolyData>\n";
    s += "<FieldData>\n" + arrays(in, n_cells, points, true) + "</FieldData>\n";
    s += "<Piece NumberOfPoints=\"" + std::to_string(points) + "\" NumberOfVerts=\"" +
         std::to_string(count[0]) + "\" NumberOfLines=\"" + std::to_string(count[1]) +
         "\" NumberOfStrips=\"" + std::to_string(count[2]) + "\" NumberOfPolys=\"" +
         std::to_string(count[3]) + "\">\n";
    s += "<PointData>\n" + arrays(in, points, points, false) + "</PointData>\n";
    s += "<CellData>\n" + arrays(in, n_cells, points, false) + "</CellData>\n";
    std::vector<double> xyz(static_cast<std::size_t>(3 * points));
    for (double& v : xyz)
        v = in.ConsumeBool() ? in.ConsumeFloatingPointInRange(-10.0, 10.0)
                             : value(in, points);
    s += "<Points>\n" + data_array("Float32", "", 3, xyz, in.ConsumeBool(), false) +
         "</Points>\n";
    for (int b = 0; b < 4; ++b)
        if (count[b] > 0) s += cells(in, blocks[b], count[b], points);
    s += "</Piece>\n</PolyData>\n</VTKFile>\n";
    return s;
}

// The contract both readers promise for the cells they return: `lines` or
// polygons only, at least one, every point id a point of the data.
void check_cells(vtkPolyData* d, bool lines) {
    const vtkIdType wanted = lines ? d->GetNumberOfLines() : d->GetNumberOfPolys();
    if (d->GetNumberOfCells() == 0 || wanted != d->GetNumberOfCells())
        report("reader returned cells of the wrong kind");
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < d->GetNumberOfCells(); ++c) {
        d->GetCellPoints(c, ids);
        for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
            if (ids->GetId(i) < 0 || ids->GetId(i) >= d->GetNumberOfPoints())
                report("reader returned a cell with a point id out of range");
    }
}

void check_array(vtkPolyData* d, const char* name, int components, bool required) {
    vtkDataArray* a = d->GetCellData()->GetArray(name);
    if (a == nullptr) {
        if (required) report(std::string("reader returned no '") + name + "'");
        return;
    }
    if (a->GetNumberOfComponents() != components ||
        a->GetNumberOfTuples() != d->GetNumberOfCells())
        report(std::string("reader returned '") + name + "' of the wrong shape");
}

// A valid four-quad solution with element ids 0..3, to match links against.
vtkSmartPointer<vtkPolyData> small_solution() {
    auto d = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> p;
    for (int i = 0; i < 4; ++i) p->InsertNextPoint(i, i & 1, 0);
    vtkNew<vtkCellArray> quads;
    vtkNew<vtkIntArray> ids;
    ids->SetName(schema::kElementId);
    for (int c = 0; c < 4; ++c) {
        const vtkIdType q[4] = {0, 1, 3, 2};
        quads->InsertNextCell(4, q);
        ids->InsertNextValue(c);
    }
    d->SetPoints(p);
    d->SetPolys(quads);
    d->GetCellData()->AddArray(ids);
    return d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    lcts::view::capture_vtk_messages();
    FuzzedDataProvider in(data, size);
    const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                       ("lcts_fuzz_" + std::to_string(getpid()) + ".vtp");
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out << polydata_file(in);
    }
    try {
        vtkSmartPointer<vtkPolyData> s = lcts::view::read_solution(file);
        check_cells(s, false);
        check_array(s, schema::kRadiosity, 3, true);
        for (const char* name : {schema::kEmission, schema::kReflectance})
            check_array(s, name, 3, false);
    } catch (const lcts::view::ViewerInputError&) {
    } catch (const std::exception& e) {
        report(std::string("unexpected exception reading a solution: ") + e.what());
    }
    try {
        vtkSmartPointer<vtkPolyData> l = lcts::view::read_links(file);
        check_cells(l, true);
        for (const char* name :
             {schema::kFormFactor, schema::kSourceElement, schema::kReceiverElement})
            check_array(l, name, 1, true);
        const std::string problem =
            lcts::view::hierarchy_problem(lcts::view::element_parents(l));
        if (!problem.empty()) report("reader returned a broken hierarchy: " + problem);
        lcts::view::check_links_match(file, l, small_solution());
    } catch (const lcts::view::ViewerInputError&) {
    } catch (const std::exception& e) {
        report(std::string("unexpected exception reading links: ") + e.what());
    }
    std::error_code ignored;
    std::filesystem::remove(file, ignored);
    return 0;
}

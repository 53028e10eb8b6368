#include "lcts/viewfactor/write.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "lcts/scene/error.h"
#include "lcts/scene/load_util.h"
#include "lcts/util/output_files.h"

namespace lcts {
namespace {

std::string number(double v, const char* format = "%.17g") {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

// CSV field: quoted when it holds a comma, a quote or a blank.
std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\" \t\r\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) {
        if (c == '"') out += '"';
        out += c;
    }
    return out + "\"";
}

void write_csv(std::ostream& f, const ViewFactorMatrix& m) {
    const std::size_t n = m.size();
    f << "surface";
    for (const std::string& name : m.names) f << ',' << csv_field(name);
    f << '\n';
    for (std::size_t i = 0; i < n; ++i) {
        f << csv_field(m.names[i]);
        for (std::size_t j = 0; j < n; ++j) f << ',' << number(m.f(i, j));
        f << '\n';
    }
}

void write_mtx(std::ostream& f, const ViewFactorMatrix& m) {
    const std::size_t n = m.size();
    std::size_t nnz = 0;
    for (double v : m.F) nnz += v != 0.0;
    f << "%%MatrixMarket matrix coordinate real general\n";
    f << "% view factors F(i,j) from surface i to surface j; surfaces in order:\n";
    for (std::size_t i = 0; i < n; ++i)
        f << "% " << (i + 1) << ' ' << m.names[i] << " area " << number(m.area[i])
          << '\n';
    f << n << ' ' << n << ' ' << nnz << '\n';
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j)
            if (m.f(i, j) != 0.0)
                f << (i + 1) << ' ' << (j + 1) << ' ' << number(m.f(i, j)) << '\n';
}

void write_view3d(std::ostream& f, const ViewFactorMatrix& m,
                  const ViewFactorRunInfo& info) {
    const std::size_t n = m.size();
    // Header: program, version, format 0 (text), enclosure flag, emittances
    // present, surface count.
    f << "View3D 3.2 0 " << (info.enclosure ? 1 : 0) << " 1 " << n << '\n';
    for (std::size_t i = 0; i < n; ++i) f << (i ? " " : "") << number(m.area[i], "%g");
    f << '\n';
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j)
            f << (j ? " " : "") << number(m.f(i, j), "%.6f");
        f << '\n';
    }
    for (std::size_t i = 0; i < n; ++i)
        f << (i ? " " : "") << number(m.emissivity[i], "%.3f");
    f << '\n';
}

}  // namespace

std::optional<ViewFactorFormat> format_for(const std::filesystem::path& path) {
    const std::string ext = detail::to_lower(path.extension().string());
    if (ext == ".csv") return ViewFactorFormat::Csv;
    if (ext == ".mtx") return ViewFactorFormat::Mtx;
    if (ext == ".json") return ViewFactorFormat::Json;
    if (ext == ".txt" || ext == ".vf") return ViewFactorFormat::View3d;
    return std::nullopt;
}

std::string view_factor_json(const ViewFactorMatrix& m, const ViewFactorReport& report,
                             const ViewFactorRunInfo& info) {
    const std::size_t n = m.size();
    nlohmann::json j;
    j["scene"] = info.scene;
    j["surfaces"] = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i)
        j["surfaces"].push_back(
            {{"name", m.names[i]},
             {"area", m.area[i]},
             {"emissivity", m.emissivity[i]},
             {"row_sum_before", report.row_sum_before[i]},
             {"row_sum_after", report.row_sum_after[i]},
             {"reciprocity_error_before", report.reciprocity_before[i]}});
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (std::size_t k = 0; k < n; ++k) row.push_back(m.f(i, k));
        rows.push_back(std::move(row));
    }
    j["F"] = std::move(rows);
    const ViewFactorStats& s = m.stats;
    nlohmann::json unclosable = nlohmann::json::array();
    for (std::size_t i : report.unclosable) unclosable.push_back(m.names[i]);
    j["report"] = {{"max_row_sum_error_before", report.max_row_sum_error_before},
                   {"max_reciprocity_error_before", report.max_reciprocity_error_before},
                   {"max_row_sum_error_after", report.max_row_sum_error_after},
                   {"max_reciprocity_error_after", report.max_reciprocity_error_after},
                   {"max_row_sum_bound_before", report.max_row_sum_bound},
                   {"enforce", std::string(enforcement_name(report.enforce))},
                   {"enclosure", info.enclosure},
                   {"unclosable", unclosable},
                   {"eps", info.eps},
                   {"visibility", info.visibility},
                   {"surfaces", info.surfaces},
                   {"seconds", info.seconds},
                   {"seconds_view_factors", s.seconds},
                   {"rays", s.rays},
                   {"piece_pairs", s.piece_pairs},
                   {"leaf_links", s.leaf_links},
                   {"oracle_queries", s.queries},
                   {"decided_without_rays", s.decided_without_rays},
                   {"pairs_above_eps", s.pairs_above_eps}};
    return j.dump(1) + "\n";
}

void write_view_factors(const std::filesystem::path& path, const ViewFactorMatrix& m,
                        const ViewFactorReport& report, const ViewFactorRunInfo& info) {
    const std::optional<ViewFactorFormat> format = format_for(path);
    if (!format)
        throw InputError(path.string(), 0,
                         "unknown view-factor output format '" +
                             path.extension().string() +
                             "' (expected .csv, .mtx, .json, .txt or .vf)");
    std::ostringstream f;
    switch (*format) {
        case ViewFactorFormat::Csv:
            write_csv(f, m);
            break;
        case ViewFactorFormat::Mtx:
            write_mtx(f, m);
            break;
        case ViewFactorFormat::Json:
            f << view_factor_json(m, report, info);
            break;
        case ViewFactorFormat::View3d:
            write_view3d(f, m, info);
            break;
    }
    write_file_atomically(path, f.str());
}

}  // namespace lcts

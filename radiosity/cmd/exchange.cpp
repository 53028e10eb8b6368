// `radiosity exchange SCENE --temperature NAME=K ... [--emissivity NAME=E ...]
// [--properties FILE.csv] [--ambient K] -o OUT.{csv,json}` plus the
// viewfactors options: net radiative heat flow per surface of a grey diffuse
// enclosure (net radiation method).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "lcts/scene/error.h"
#include "lcts/scene/load_util.h"
#include "lcts/util/output_files.h"
#include "lcts/util/threads.h"
#include "lcts/viewfactor/exchange.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/mpi_ranks.h"
#include "radiosity/cmd/viewfactor_common.h"

namespace radiosity::cmd {
namespace {

struct ExchangeOptions {
    ViewFactorInput input;
    std::vector<std::string> temperatures, emissivities;
    std::string properties;
    double ambient = 0.0;
    std::string output;
    bool quiet = false;
};

// "NAME=VALUE" → (NAME, VALUE); NAME "*" means every surface.
std::pair<std::string, double> assignment(const std::string& text, const char* option) {
    const auto eq = text.rfind('=');
    if (eq == std::string::npos || eq == 0)
        throw CLI::ValidationError(option, "expected NAME=VALUE, got '" + text + "'");
    std::size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(text.substr(eq + 1), &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size() - eq - 1 || !std::isfinite(v))
        throw CLI::ValidationError(option, "not a number in '" + text + "'");
    return {text.substr(0, eq), v};
}

// Sets values[i] for the surfaces called `name` (or all for "*").
void assign(const lcts::ViewFactorMatrix& m, std::vector<std::optional<double>>& values,
            const std::string& name, double v, const std::string& where) {
    bool found = false;
    for (std::size_t i = 0; i < m.size(); ++i) {
        if (name == "*" || m.names[i] == name) {
            values[i] = v;
            found = true;
        }
    }
    if (!found) throw lcts::InputError(where, 0, "no surface named '" + name + "'");
}

// CSV: a header line naming the columns `name`, `temperature` and/or
// `emissivity` (any order), then one line per surface.
void read_properties(const std::string& path, const lcts::ViewFactorMatrix& m,
                     std::vector<std::optional<double>>& temp,
                     std::vector<std::optional<double>>& emis) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw lcts::InputError(path, 0, "cannot open file");
    const std::string text = lcts::detail::read_all(in, path);
    int name_col = -1, t_col = -1, e_col = -1;
    std::size_t columns = 0;
    lcts::detail::for_each_line(text, [&](std::string_view line, int number) {
        std::vector<std::string> cells;
        std::string cell;
        for (char c : line) {
            if (c == ',') {
                cells.push_back(cell);
                cell.clear();
            } else if (c != ' ' && c != '\t') {
                cell += c;
            }
        }
        cells.push_back(cell);
        if (cells.size() == 1 && cells[0].empty()) return;
        if (number == 1) {
            for (std::size_t k = 0; k < cells.size(); ++k) {
                const std::string h = lcts::detail::to_lower(cells[k]);
                if (h == "name" || h == "surface")
                    name_col = static_cast<int>(k);
                else if (h == "temperature" || h == "temperature_k")
                    t_col = static_cast<int>(k);
                else if (h == "emissivity")
                    e_col = static_cast<int>(k);
                else
                    throw lcts::InputError(path, number,
                                           "unknown column '" + cells[k] + "'");
            }
            if (name_col < 0) throw lcts::InputError(path, number, "no 'name' column");
            columns = cells.size();
            return;
        }
        if (cells.size() != columns)
            throw lcts::InputError(path, number,
                                   "expected " + std::to_string(columns) + " fields");
        auto value = [&](int col, const char* what) {
            float v = 0.0f;
            if (lcts::detail::parse_float(cells[static_cast<std::size_t>(col)], v) !=
                lcts::detail::NumberStatus::Ok)
                throw lcts::InputError(path, number,
                                       std::string("bad ") + what + " '" +
                                           cells[static_cast<std::size_t>(col)] + "'");
            return std::stod(cells[static_cast<std::size_t>(col)]);
        };
        const std::string where = path + ":" + std::to_string(number);
        const std::string& name = cells[static_cast<std::size_t>(name_col)];
        if (t_col >= 0) assign(m, temp, name, value(t_col, "temperature"), where);
        if (e_col >= 0) assign(m, emis, name, value(e_col, "emissivity"), where);
    });
}

void run_exchange(const ExchangeOptions& opt) {
    const std::string ext =
        lcts::detail::to_lower(std::filesystem::path(opt.output).extension().string());
    if (ext != ".csv" && ext != ".json")
        throw CLI::ValidationError(
            "--output", "expected a .csv or .json file, not '" + opt.output + "'");
    if (!(opt.ambient >= 0.0))
        throw CLI::ValidationError("--ambient", "must be a temperature >= 0 K");
    std::vector<std::pair<std::string, double>> t_args, e_args;
    for (const std::string& s : opt.temperatures)
        t_args.push_back(assignment(s, "--temperature"));
    for (const std::string& s : opt.emissivities)
        e_args.push_back(assignment(s, "--emissivity"));

    const ComputedViewFactors vf = compute_view_factors_for(opt.input);
    const lcts::ViewFactorMatrix& m = vf.matrix;
    const std::size_t n = m.size();
    std::vector<std::optional<double>> temp(n), emis(n);
    if (!opt.properties.empty()) read_properties(opt.properties, m, temp, emis);
    for (const auto& [name, v] : t_args) assign(m, temp, name, v, "--temperature");
    for (const auto& [name, v] : e_args) assign(m, emis, name, v, "--emissivity");
    std::vector<double> t(n), e(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!temp[i])
            throw lcts::InputError(opt.input.scene, 0,
                                   "no temperature for surface '" + m.names[i] +
                                       "' (--temperature NAME=K, or '*=K' for all)");
        t[i] = *temp[i];
        e[i] = emis[i] ? *emis[i] : m.emissivity[i];
        if (!(t[i] >= 0.0))
            throw lcts::InputError(opt.input.scene, 0,
                                   "temperature of '" + m.names[i] + "' is below 0 K");
        if (!(e[i] >= 0.0 && e[i] <= 1.0))
            throw lcts::InputError(
                opt.input.scene, 0,
                "emissivity of '" + m.names[i] + "' is outside [0, 1]");
    }
    const lcts::ExchangeResult r = lcts::solve_exchange(m, t, e, opt.ambient);
    if (mpi_rank() != 0) return;  // under MPI, rank 0 writes

    {
        std::ostringstream f;
        char buf[512];
        if (ext == ".csv") {
            f << "surface,area_m2,temperature_K,emissivity,radiosity_W_m2,net_flux_W_m2,"
                 "net_flow_W\n";
            for (std::size_t i = 0; i < n; ++i) {
                std::snprintf(buf, sizeof buf, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                              m.area[i], t[i], e[i], r.radiosity[i], r.net_flux[i],
                              r.net_flow[i]);
                f << m.names[i] << buf;
            }
        } else {
            nlohmann::json j;
            j["surfaces"] = nlohmann::json::array();
            for (std::size_t i = 0; i < n; ++i)
                j["surfaces"].push_back({{"name", m.names[i]},
                                         {"area", m.area[i]},
                                         {"temperature", t[i]},
                                         {"emissivity", e[i]},
                                         {"radiosity", r.radiosity[i]},
                                         {"net_flux", r.net_flux[i]},
                                         {"net_flow", r.net_flow[i]}});
            j["net_flow_to_surroundings"] = r.to_surroundings;
            j["ambient"] = opt.ambient;
            j["view_factors"] = nlohmann::json::parse(
                lcts::view_factor_json(m, vf.report, vf.info))["report"];
            f << j.dump(1) << '\n';
        }
        lcts::write_file_atomically(opt.output, f.str());
    }
    if (opt.quiet) return;
    std::printf("%s: %zu surfaces (enforce %s)\n", opt.input.scene.c_str(), n,
                std::string(lcts::enforcement_name(vf.report.enforce)).c_str());
    for (std::size_t i = 0; i < n; ++i)
        std::printf("  %-24s Q = %14.6g W  J = %12.6g W/m2\n", m.names[i].c_str(),
                    r.net_flow[i], r.radiosity[i]);
    std::printf("sum of Q (to the surroundings): %.6g W\nwrote %s\n", r.to_surroundings,
                opt.output.c_str());
}

}  // namespace

void add_exchange_command(CLI::App& app) {
    auto opt = std::make_shared<ExchangeOptions>();
    CLI::App* sub = app.add_subcommand(
        "exchange", "Net radiative heat flow between the surfaces of a grey enclosure");
    add_view_factor_options(sub, opt->input);
    sub->add_option("--temperature", opt->temperatures,
                    "NAME=K: a surface's temperature ('*=K': every surface)");
    sub->add_option("--emissivity", opt->emissivities,
                    "NAME=E: a surface's emissivity in [0, 1] (default: the .vs3 "
                    "file's, else 1; '*=E': every surface)");
    sub->add_option("--properties", opt->properties,
                    "CSV with columns name, temperature and/or emissivity (options "
                    "given on the command line override it)");
    sub->add_option("--ambient", opt->ambient,
                    "Temperature (K) of whatever the surfaces do not see")
        ->capture_default_str();
    sub->add_option("-o,--output", opt->output, "Result file (.csv or .json)")
        ->required();
    sub->add_flag("-q,--quiet", opt->quiet, "No summary on stdout");
    sub->callback(
        [opt] { lcts::with_threads(opt->input.threads, [&] { run_exchange(*opt); }); });
}

}  // namespace radiosity::cmd

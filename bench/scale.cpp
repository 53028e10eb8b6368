// Scaling benchmark: `radiosity solve` on generated rooms from 10³ to 10⁵ input
// polygons (10⁶ with --million), with clustering on and, where the all-pairs
// linking fits in minutes, off; on one and two threads.
//
//   build/bin/bench_scale [--radiosity build/bin/radiosity] [--out docs/results]
//                         [--work out/bench-scale] [--quick] [--million]
//
// Every run is its own process (peak memory per run) at the solver's defaults
// but --clustering; the figures come from its stats JSON. Writes scale.md and
// scale.svg (log–log: wall time and peak memory against input polygons) into
// --out, keeping the file's hand-written "## Discussion" section, and the
// picture of the largest room as scale-room.png.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/discussion.h"
#include "bench/processes.h"

namespace fs = std::filesystem;

namespace {

struct Run {
    int boxes = 0;
    bool clustering = false;
    int threads = 1;
    double polygons = 0, patches = 0, seconds = 0, refine = 0, visibility = 0, solve = 0,
           other = 0, peak_mb = 0, links = 0, cluster_links = 0, rays = 0, leaves = 0,
           escaped = 0;
};

// "1.23 M", "45.6 k", "789".
std::string count(double x) {
    char b[32];
    if (x >= 1e6)
        std::snprintf(b, sizeof b, "%.2f M", x / 1e6);
    else if (x >= 1e4)
        std::snprintf(b, sizeof b, "%.0f k", x / 1e3);
    else
        std::snprintf(b, sizeof b, "%.0f", x);
    return b;
}

// The exponent of y ~ x^k between two runs.
double slope(const Run& a, const Run& b, double Run::*y) {
    return std::log(b.*y / a.*y) / std::log(b.polygons / a.polygons);
}

// One log–log panel of the plot: `series` of (x, y) lines with their colours,
// decade grid lines and labels, placed at (x0, y0) with size w × h.
struct Series {
    std::string label, colour;
    bool dashed = false;
    std::vector<std::pair<double, double>> points;
};

void panel(std::ostream& svg, double x0, double y0, double w, double h,
           const std::string& title, const std::string& unit,
           const std::vector<Series>& series) {
    double xlo = 1e300, xhi = 0, ylo = 1e300, yhi = 0;
    for (const Series& s : series)
        for (const auto& [x, y] : s.points) {
            xlo = std::min(xlo, x);
            xhi = std::max(xhi, x);
            ylo = std::min(ylo, y);
            yhi = std::max(yhi, y);
        }
    if (!(xhi > 0 && yhi > 0)) return;
    const double lx0 = std::floor(std::log10(xlo)), lx1 = std::ceil(std::log10(xhi));
    const double ly0 = std::floor(std::log10(ylo)), ly1 = std::ceil(std::log10(yhi));
    const auto px = [&](double x) {
        return x0 + w * (std::log10(x) - lx0) / std::max(1.0, lx1 - lx0);
    };
    const auto py = [&](double y) {
        return y0 + h - h * (std::log10(y) - ly0) / std::max(1.0, ly1 - ly0);
    };
    svg << "<text x='" << x0 + w / 2 << "' y='" << y0 - 10
        << "' text-anchor='middle' font-size='14'>" << title << "</text>\n";
    for (double e = lx0; e <= lx1; ++e) {
        const double x = px(std::pow(10.0, e));
        svg << "<line x1='" << x << "' y1='" << y0 << "' x2='" << x << "' y2='" << y0 + h
            << "' stroke='#ddd'/>\n<text x='" << x << "' y='" << y0 + h + 16
            << "' text-anchor='middle' font-size='11'>10<tspan dy='-5' font-size='8'>"
            << e << "</tspan></text>\n";
    }
    for (double e = ly0; e <= ly1; ++e) {
        const double y = py(std::pow(10.0, e));
        char label[32];
        std::snprintf(label, sizeof label, "%g", std::pow(10.0, e));
        svg << "<line x1='" << x0 << "' y1='" << y << "' x2='" << x0 + w << "' y2='" << y
            << "' stroke='#ddd'/>\n<text x='" << x0 - 6 << "' y='" << y + 4
            << "' text-anchor='end' font-size='11'>" << label << "</text>\n";
    }
    svg << "<rect x='" << x0 << "' y='" << y0 << "' width='" << w << "' height='" << h
        << "' fill='none' stroke='black'/>\n"
        << "<text x='" << x0 + w / 2 << "' y='" << y0 + h + 34
        << "' text-anchor='middle' font-size='12'>input polygons</text>\n"
        << "<text x='" << x0 - 44 << "' y='" << y0 + h / 2 << "' font-size='12' "
        << "text-anchor='middle' transform='rotate(-90 " << x0 - 44 << ' ' << y0 + h / 2
        << ")'>" << unit << "</text>\n";
    double ly = y0 + 14;
    for (const Series& s : series) {
        if (s.points.empty()) continue;
        svg << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='2'"
            << (s.dashed ? " stroke-dasharray='6 4'" : "") << " points='";
        for (const auto& [x, y] : s.points) svg << px(x) << ',' << py(y) << ' ';
        svg << "'/>\n";
        for (const auto& [x, y] : s.points)
            svg << "<circle cx='" << px(x) << "' cy='" << py(y) << "' r='3' fill='"
                << s.colour << "'/>\n";
        svg << "<line x1='" << x0 + 10 << "' y1='" << ly - 4 << "' x2='" << x0 + 34
            << "' y2='" << ly - 4 << "' stroke='" << s.colour << "' stroke-width='2'"
            << (s.dashed ? " stroke-dasharray='6 4'" : "") << "/>\n<text x='" << x0 + 40
            << "' y='" << ly << "' font-size='11'>" << s.label << "</text>\n";
        ly += 16;
    }
}

}  // namespace

int main(int argc, char** argv) {
    const auto args = lcts::bench::parse_driver_args(
        argc, argv, "bench_scale", "out/bench-scale", {"quick", "million"});
    if (!args) return 2;
    const fs::path &radiosity = args->radiosity, &out_dir = args->out, &work = args->work;
    const bool quick = args->has("quick"), million = args->has("million");
    fs::create_directories(work);
    fs::create_directories(out_dir);

    // About ten polygons an object: 10³ … 10⁵ (10⁶) input polygons.
    std::vector<int> boxes = {100, 300, 1000, 3000, 10000};
    if (million) boxes.push_back(100000);
    if (quick) boxes = {100, 300};
    const int largest_off = 300;  // all-pairs linking beyond this takes many minutes

    std::vector<Run> runs;
    fs::path largest_picture;
    std::string oracle;  // the default oracle, as the runs' stats name it
    for (const int n : boxes) {
        const fs::path scene = work / ("room" + std::to_string(n) + ".obj");
        if (lcts::bench::run(radiosity.string() + " scene room --boxes " +
                             std::to_string(n) + " --seed 1 -o " + scene.string() +
                             " >/dev/null"))
            return 1;
        for (const bool clustering : {true, false}) {
            if (!clustering && n > largest_off) continue;
            for (const int threads : {1, 2}) {
                if (n >= 100000 && threads == 1) continue;
                const std::string tag = "room" + std::to_string(n) + "-" +
                                        (clustering ? "on" : "off") + "-" +
                                        std::to_string(threads);
                const fs::path json = work / (tag + ".json"), png = work / (tag + ".png");
                std::ostringstream cmd;
                cmd << radiosity.string() << " solve " << scene << " -o "
                    << (work / (tag + ".vtp")) << " --stats " << json << " --image "
                    << png << " --clustering " << (clustering ? "on" : "off")
                    << " --threads " << threads << " --quiet >/dev/null";
                std::cerr << tag << "\n";
                if (lcts::bench::run(cmd.str())) return 1;
                fs::remove(work / (tag + ".vtp"));
                const nlohmann::json j =
                    nlohmann::json::parse(lcts::bench::read_file(json));
                Run r;
                r.boxes = n;
                r.clustering = clustering;
                r.threads = threads;
                r.polygons = 0;
                std::ifstream obj(scene);
                for (std::string line; std::getline(obj, line);)
                    r.polygons += line.rfind("f ", 0) == 0;
                r.patches = static_cast<double>(j["patches"].size());
                const auto& s = j["seconds"];
                r.seconds = s["total"];
                r.refine = s["refine"];
                r.visibility = s["visibility"];
                r.solve = s["solve"];
                r.other = r.seconds - r.refine - r.solve;
                r.peak_mb = j["peak_memory_mb"];
                r.links = j["links"];
                r.cluster_links = j["cluster_links"];
                r.rays = j["visibility_rays"];
                r.leaves = j["elements"];
                oracle = j["visibility"]["method"];
                r.escaped = static_cast<double>(j["energy"]["escaped"]) /
                            static_cast<double>(j["energy"]["emitted"]);
                runs.push_back(r);
                if (clustering) largest_picture = png;
            }
        }
    }

    std::ostringstream md;
    md << "# Scale: rooms from 10³ to "
       << (million ? "10⁶"
           : quick ? "3·10³"
                   : "10⁵")
       << " input polygons\n\n"
       << "Written by `bench_scale` (`build/bin/bench_scale" << (quick ? " --quick" : "")
       << (million ? " --million" : "")
       << "` from the project root). CPU: " << lcts::bench::cpu_model() << ".\n\n"
       << "Each row is one `radiosity solve` of `radiosity scene room --boxes N --seed "
          "1` at the defaults (eps 1e-4, 16 rays, "
       << oracle
       << " oracle) but `--clustering` and "
          "`--threads`, writing the `.vtp`, the stats and the picture. *Wall* is the "
          "stats' `seconds.total`; *other* is what is neither refinement nor "
          "iterations (loading, patches, kd-tree, cluster hierarchy, checks, leaf "
          "mesh, files). *Escaped* is the share of the emitted power that no "
          "surface receives, in a closed room. Peak memory is the whole process. "
          "Without clustering only the small rooms: the all-pairs initial linking "
          "grows as the square of the patches.\n\n"
       << "| objects | polygons | patches | clustering | threads | wall s | refine s "
          "(oracle) | iterations s | other s | peak MB | links (cluster links) | "
          "leaves | rays | escaped |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Run& r : runs) {
        char line[512];
        std::snprintf(
            line, sizeof line,
            "| %d | %s | %s | %s | %d | %.1f | %.1f (%.1f) | %.1f | %.1f | %.0f | "
            "%s (%s) | %s | %s | %.2f %% |\n",
            r.boxes, count(r.polygons).c_str(), count(r.patches).c_str(),
            r.clustering ? "on" : "off", r.threads, r.seconds, r.refine, r.visibility,
            r.solve, r.other, r.peak_mb, count(r.links).c_str(),
            count(r.cluster_links).c_str(), count(r.leaves).c_str(),
            count(r.rays).c_str(), 100.0 * r.escaped);
        md << line;
    }

    // Growth of the clustered runs on two threads between neighbouring sizes.
    std::vector<Run> on2;
    for (const Run& r : runs)
        if (r.clustering && r.threads == 2) on2.push_back(r);
    md << "\nGrowth with clustering on two threads, as the exponent k of "
          "x ~ polygons^k between neighbouring sizes:\n\n"
       << "| polygons | wall | links | rays | peak memory |\n|---|---|---|---|---|\n";
    for (std::size_t i = 1; i < on2.size(); ++i) {
        char line[256];
        std::snprintf(line, sizeof line, "| %s → %s | %.2f | %.2f | %.2f | %.2f |\n",
                      count(on2[i - 1].polygons).c_str(), count(on2[i].polygons).c_str(),
                      slope(on2[i - 1], on2[i], &Run::seconds),
                      slope(on2[i - 1], on2[i], &Run::links),
                      slope(on2[i - 1], on2[i], &Run::rays),
                      slope(on2[i - 1], on2[i], &Run::peak_mb));
        md << line;
    }

    // The plot.
    auto series_of = [&](double Run::*y) {
        std::vector<Series> out;
        for (const bool clustering : {true, false})
            for (const int threads : {1, 2}) {
                Series s;
                s.label = std::string(clustering ? "clustering on" : "clustering off") +
                          ", " + std::to_string(threads) +
                          (threads == 1 ? " thread" : " threads");
                s.colour = threads == 1 ? "#1f77b4" : "#d62728";
                s.dashed = !clustering;
                for (const Run& r : runs)
                    if (r.clustering == clustering && r.threads == threads)
                        s.points.emplace_back(r.polygons, r.*y);
                out.push_back(s);
            }
        return out;
    };
    std::ofstream svg(out_dir / "scale.svg");
    svg << "<svg xmlns='http://www.w3.org/2000/svg' width='900' height='380' "
           "font-family='sans-serif'>\n<rect width='900' height='380' fill='white'/>\n";
    panel(svg, 80, 40, 330, 270, "wall time", "seconds", series_of(&Run::seconds));
    panel(svg, 530, 40, 330, 270, "peak memory", "MB", series_of(&Run::peak_mb));
    svg << "</svg>\n";
    md << "\n![Wall time and peak memory against input polygons, log–log](scale.svg)\n";

    if (!largest_picture.empty()) {
        fs::copy_file(largest_picture, out_dir / "scale-room.png",
                      fs::copy_options::overwrite_existing);
        md << "\nThe largest clustered room, as `radiosity solve` pictures it:\n\n"
              "![The largest room](scale-room.png)\n";
    }
    const fs::path md_path = out_dir / "scale.md";
    const std::string discussion = lcts::bench::kept_discussion(md_path);
    std::ofstream(md_path) << md.str() << discussion;
    std::cerr << "wrote " << md_path << "\n";
    return 0;
}

// `radiosity-view`: shows a radiosity solution written by `radiosity solve`,
// interactively or as an offscreen screenshot.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderWindow.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <CLI/CLI.hpp>

#include "lcts/util/memory.h"
#include "lcts/util/numbers.h"
#include "viewer/camera.h"
#include "viewer/input.h"
#include "viewer/options.h"
#include "viewer/solution_view.h"

namespace {

namespace fs = std::filesystem;
using lcts::view::CameraSpec;
using lcts::view::ColourMode;

/// Everything the command line says, parsed once.
struct Options {
    fs::path solution;
    std::optional<fs::path> links;
    std::optional<fs::path> screenshot;
    int width = 512, height = 512;
    std::optional<std::string> camera;  // "scene" or ten numbers
    lcts::view::ViewOptions view;
    std::optional<long long> select_element;
    std::optional<long long> select_link;
    std::string keys;  // key presses replayed before showing
};

/// Failure that is not bad input (no display, rendering failed): exit 1.
struct RuntimeFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// A bad option value, "--option: problem" on one line: exit 2.
struct OptionError : std::runtime_error {
    OptionError(const std::string& option, const std::string& problem)
        : std::runtime_error(option + ": " + problem) {}
};

/// Multisamples of a screenshot's render window.
constexpr int k_screenshot_samples = 8;

/// Refuses a screenshot whose estimated memory exceeds `budget` (given by
/// --max-memory when `explicit_budget`), before anything is read or drawn.
void check_screenshot_memory(const Options& opt, std::uint64_t budget,
                             bool explicit_budget) {
    const std::uint64_t need =
        lcts::view::screenshot_bytes(opt.width, opt.height, k_screenshot_samples);
    if (need <= budget) return;
    throw OptionError(
        "--size",
        "a " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
            " screenshot needs about " + lcts::readable_bytes(need) +
            ", more than the memory budget of " + lcts::readable_bytes(budget) +
            (explicit_budget ? " (--max-memory)"
                             : " (half the available memory; see --max-memory)"));
}

/// "WxH" with both in [16, 8192].
std::pair<int, int> parse_size(const std::string& s) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 ||
        (x != 'x' && x != 'X') || w < 16 || h < 16 || w > 8192 || h > 8192)
        throw CLI::ValidationError(
            "--size", "expected WxH with 16 <= W, H <= 8192, got '" + s + "'");
    return {w, h};
}

/// Writes `bytes` to `target` through a temporary sibling and a rename.
void write_atomically(const fs::path& target, const unsigned char* bytes, std::size_t n) {
    const fs::path tmp = target.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(bytes), static_cast<std::streamsize>(n));
        out.close();
        if (!out) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw RuntimeFailure("cannot write " + target.string());
        }
    }
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw RuntimeFailure("cannot write " + target.string() + ": " + ec.message());
    }
}

/// Renders offscreen and writes a PNG of exactly width × height pixels.
void take_screenshot(lcts::view::SolutionView& view, const Options& opt) {
    vtkNew<vtkRenderWindow> window;
    window->SetOffScreenRendering(1);
    window->SetMultiSamples(k_screenshot_samples);
    window->SetSize(opt.width, opt.height);
    window->AddRenderer(view.renderer());
    window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    int dims[3];
    grab->GetOutput()->GetDimensions(dims);
    if (dims[0] != opt.width || dims[1] != opt.height)
        throw RuntimeFailure("rendered " + std::to_string(dims[0]) + "x" +
                             std::to_string(dims[1]) + " instead of the requested size");
    vtkNew<vtkPNGWriter> png;
    png->SetInputConnection(grab->GetOutputPort());
    png->WriteToMemoryOn();
    png->Write();
    vtkUnsignedCharArray* bytes = png->GetResult();
    if (bytes == nullptr || bytes->GetNumberOfValues() == 0)
        throw RuntimeFailure("PNG encoding failed");
    write_atomically(*opt.screenshot, bytes->GetPointer(0),
                     static_cast<std::size_t>(bytes->GetNumberOfValues()));
}

int run(const Options& opt) {
    lcts::view::capture_vtk_messages();
    vtkSmartPointer<vtkPolyData> solution = lcts::view::read_solution(opt.solution);
    vtkSmartPointer<vtkPolyData> links;
    if (opt.links) {
        links = lcts::view::read_links(*opt.links);
        lcts::view::check_links_match(*opt.links, links, solution);
    }

    // No --camera: the file's camera, else the Cornell box camera for data
    // that looks like it, else a fit; --camera scene: the file's camera, else
    // the Cornell box camera
    std::optional<CameraSpec> camera = lcts::view::scene_camera(solution);
    if (opt.camera && *opt.camera == "scene")
        camera = lcts::view::camera_from_field_data(solution).value_or(
            lcts::view::cornell_camera());
    if (opt.camera && *opt.camera != "scene") {
        try {
            camera = lcts::view::parse_camera(*opt.camera);
        } catch (const std::invalid_argument& e) {
            throw CLI::ValidationError("--camera", e.what());
        }
    }
    if (opt.select_link && !links)
        throw CLI::ValidationError("--select-link", "needs --links");

    lcts::view::ViewOptions view_options = opt.view;
    view_options.title = opt.solution.filename().string();
    if (opt.screenshot) view_options.annotations = false;
    lcts::view::SolutionView view(solution, links, view_options);
    view.set_home_camera(camera);
    if (opt.select_element && !view.select_element(*opt.select_element))
        throw CLI::ValidationError("--select",
                                   "no element " + std::to_string(*opt.select_element));
    if (opt.select_link && !view.select_link(*opt.select_link))
        throw CLI::ValidationError("--select-link",
                                   "no link " + std::to_string(*opt.select_link));

    for (const char key : opt.keys)
        if (!view.handle_key(key, ""))
            throw CLI::ValidationError("--keys", std::string("no key '") + key + "'");

    // Debian's VTK draws through X only; without a display it would abort
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0')
        throw RuntimeFailure(
            "no X display (DISPLAY is not set); run under "
            "xvfb-run -a for screenshots");
    if (opt.screenshot) {
        take_screenshot(view, opt);
        return 0;
    }
    vtkNew<vtkRenderWindow> window;
    window->SetSize(opt.width, opt.height);
    window->SetWindowName(
        ("radiosity-view: " + opt.solution.filename().string()).c_str());
    window->AddRenderer(view.renderer());
    lcts::view::run_interactive(view, window);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"radiosity-view: show a radiosity solution (.vtp/.vtu/.vtk)"};
    Options opt;
    std::string size_text, colour_text = "radiosity";
    bool flat = false;
    app.add_option("solution", opt.solution, "solution file from `radiosity solve`")
        ->required();
    app.add_option("--links", opt.links, "link graph from `radiosity solve --links`");
    app.add_option("--screenshot", opt.screenshot,
                   "render offscreen to this PNG and exit");
    app.add_option("--size", size_text, "window or image size WxH (default 512x512)");
    app.add_option("--camera", opt.camera,
                   "'scene' (the file's camera, else the Cornell box camera) or "
                   "fx,fy,fz,ax,ay,az,ux,uy,uz,fov (fov: vertical, degrees)");
    app.add_option("--colour,--color", colour_text, "radiosity, level or luminance")
        ->check(CLI::IsMember({"radiosity", "level", "luminance"}));
    std::string exposure_text, gamma_text, memory_text;
    CLI::Option* exposure =
        app.add_option("--exposure", exposure_text,
                       "linear exposure, a finite number > 0 (default: automatic)");
    CLI::Option* gamma =
        app.add_option("--gamma", gamma_text, "display gamma in [0.2, 10] (default 2.2)");
    CLI::Option* max_memory =
        app.add_option("--max-memory", memory_text,
                       "memory a screenshot may take, e.g. 512M or 2G (default: half "
                       "the available memory); larger --size is refused");
    app.add_flag("--edges", opt.view.edges, "draw element edges");
    app.add_flag("--flat", flat, "flat shading (cell radiosity) instead of Gouraud");
    app.add_option("--select", opt.select_element, "select this element_id at start");
    app.add_option("--select-link", opt.select_link,
                   "select this link (cell index in the links file) and show its shaft");
    app.add_option(
        "--keys", opt.keys,
        "replay these key presses (see the key help) before showing, e.g. 'ce+'");
    try {
        app.parse(argc, argv);
        if (!size_text.empty()) std::tie(opt.width, opt.height) = parse_size(size_text);
        auto number = [](const char* name, const std::string& text, double lo, double hi,
                         lcts::Bound low) {
            try {
                return lcts::parse_finite(text, lo, hi, low);
            } catch (const std::invalid_argument& e) {
                throw OptionError(name, e.what());
            }
        };
        if (exposure->count() > 0)
            opt.view.exposure =
                number("--exposure", exposure_text, 0.0,
                       std::numeric_limits<double>::max(), lcts::Bound::exclusive);
        if (gamma->count() > 0)
            opt.view.gamma =
                number("--gamma", gamma_text, 0.2, 10.0, lcts::Bound::inclusive);
        std::uint64_t budget = 0;
        try {
            budget = max_memory->count() > 0 ? lcts::parse_memory_size(memory_text)
                                             : lcts::default_memory_budget();
        } catch (const std::invalid_argument& e) {
            throw OptionError("--max-memory", e.what());
        }
        if (opt.screenshot) check_screenshot_memory(opt, budget, max_memory->count() > 0);
        opt.view.gouraud = !flat;
        static const std::map<std::string, ColourMode> modes = {
            {"radiosity", ColourMode::radiosity},
            {"level", ColourMode::level},
            {"luminance", ColourMode::luminance}};
        opt.view.colour = modes.at(colour_text);
        return run(opt);
    } catch (const CLI::Success& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "radiosity-view: %s\nRun with --help for usage.\n",
                     e.what());
        return 2;
    } catch (const OptionError& e) {
        std::fprintf(stderr, "radiosity-view: %s\n", e.what());
        return 2;
    } catch (const lcts::view::ViewerInputError& e) {
        std::fprintf(stderr, "radiosity-view: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "radiosity-view: error: %s\n", e.what());
        return 1;
    }
}

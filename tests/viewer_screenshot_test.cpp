// radiosity-view driven end to end: screenshots of a Cornell box
// (synthetic, and solved by `radiosity solve`) checked pixel by pixel, the
// three input formats, the camera options, links, shafts and the oracles'
// per-link details, the ancestors' links of a picked leaf, and bad input and
// options (exit status 2, one line). Under LCTS_VIEWER=OFF every case skips.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

#include "viewer_test_util.h"

using namespace viewer_test;

namespace {

// ------------------------------------------------------ running things ---

struct RunResult {
    int status = -1;
    std::string err;
};

std::string quote(const std::string& s) {
    std::string r = "'";
    for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return r + "'";
}

RunResult run(const std::string& command) {
    static int counter = 0;
    const fs::path err = temp_dir() / ("stderr-" + std::to_string(counter++) + ".txt");
    const int rc =
        std::system((command + " >/dev/null 2>" + quote(err.string())).c_str());
    RunResult r;
    r.status = rc != -1 && WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
}

#ifdef LCTS_VIEWER_EXE
constexpr const char* k_viewer = LCTS_VIEWER_EXE;
constexpr const char* k_radiosity = LCTS_RADIOSITY_EXE;
#else
constexpr const char* k_viewer = "";
constexpr const char* k_radiosity = "";
#endif

#define LCTS_REQUIRE_VIEWER()                                                \
    do {                                                                     \
        if (*k_viewer == '\0' || !fs::exists(k_viewer))                      \
            GTEST_SKIP() << "radiosity-view is not built (LCTS_VIEWER=OFF)"; \
    } while (0)

#define LCTS_REQUIRE_XVFB()                                                    \
    do {                                                                       \
        LCTS_REQUIRE_VIEWER();                                                 \
        if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)           \
            GTEST_SKIP() << "xvfb-run is not installed (Debian package xvfb)"; \
    } while (0)

/// Runs the viewer under a virtual X server; retries when the server itself
/// failed to start (parallel xvfb-run -a instances race for display numbers).
RunResult run_viewer_x(const std::string& args) {
    RunResult r;
    for (int attempt = 0; attempt < 4; ++attempt) {
        r = run("xvfb-run -a -s '-screen 0 1280x1024x24' " + quote(k_viewer) + " " +
                args);
        if (r.err.find("Xvfb failed to start") == std::string::npos) break;
    }
    return r;
}

/// Runs the viewer without any X display: bad input must fail before a window.
RunResult run_viewer_no_x(const std::string& args) {
    return run("env -u DISPLAY " + quote(k_viewer) + " " + args);
}

struct Image {
    int w = 0, h = 0;
    std::vector<unsigned char> rgb;
    std::array<double, 3> mean(int cx, int cy, int r) const {
        std::array<double, 3> s{0, 0, 0};
        int n = 0;
        for (int y = std::max(0, cy - r); y <= std::min(h - 1, cy + r); ++y)
            for (int x = std::max(0, cx - r); x <= std::min(w - 1, cx + r); ++x, ++n)
                for (int k = 0; k < 3; ++k) s[k] += rgb[3 * (y * w + x) + k];
        for (double& v : s) v /= std::max(n, 1);
        return s;
    }
};

Image read_png(const fs::path& file) {
    Image img;
    int comps = 0;
    unsigned char* data = stbi_load(file.string().c_str(), &img.w, &img.h, &comps, 3);
    if (data == nullptr) return {};
    img.rgb.assign(data, data + 3 * img.w * img.h);
    stbi_image_free(data);
    return img;
}

double luma(const std::array<double, 3>& c) {
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

/// Pixel (column, row from top) of a world point seen by the Cornell box
/// camera: eye (278, 273, −800) looking +z, up +y, vertical angle
/// 2·atan(0.0125/0.035); +x points left on screen.
std::array<int, 2> cornell_pixel(const Point3& p, int w, int h) {
    const double t = 0.0125 / 0.035, dz = p[2] + 800.0;
    const double u = (278.0 - p[0]) / dz / t, v = (p[1] - 273.0) / dz / t;
    return {static_cast<int>((u * h / w + 1.0) * 0.5 * w),
            static_cast<int>((1.0 - v) * 0.5 * h)};
}

/// The checks of a Cornell box screenshot: size, not uniform, red on the
/// left, green on the right, the light brightest.
void check_cornell_screenshot(const fs::path& png, int w, int h) {
    const Image img = read_png(png);
    ASSERT_EQ(img.w, w) << png;
    ASSERT_EQ(img.h, h) << png;
    // Not uniform: a real spread of pixel luminance
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < img.rgb.size(); i += 3) {
        const double l =
            luma({double(img.rgb[i]), double(img.rgb[i + 1]), double(img.rgb[i + 2])});
        sum += l;
        sum2 += l * l;
    }
    const double npx = img.rgb.size() / 3.0,
                 sd = std::sqrt(sum2 / npx - (sum / npx) * (sum / npx));
    EXPECT_GT(sd, 20.0) << "image looks uniform";

    const int r = std::max(2, h / 64);
    auto at = [&](const Point3& p) {
        const auto px = cornell_pixel(p, w, h);
        return img.mean(px[0], px[1], r);
    };
    const auto left = at({554.0, 420.0, 300.0});   // red wall
    const auto right = at({0.0, 420.0, 300.0});    // green wall
    const auto light = at({278.0, 548.5, 279.5});  // ceiling light
    const auto back = at({278.0, 420.0, 559.2});   // back wall
    // Both side walls, all over (no block hides these points from the eye)
    for (const double y : {120.0, 275.0, 430.0})
        for (const double z : {100.0, 280.0, 460.0}) {
            const auto red = at({554.0 + 2.0 * y / 548.8, y, z});
            EXPECT_GT(red[0], 1.5 * red[1])
                << "left wall not red at y " << y << ", z " << z << ": " << red[0] << ","
                << red[1] << "," << red[2];
            EXPECT_GT(red[0], 1.5 * red[2]) << "y " << y << ", z " << z;
            const auto green = at({0.0, y, z});
            EXPECT_GT(green[1], 1.3 * green[0])
                << "right wall not green at y " << y << ", z " << z << ": " << green[0]
                << "," << green[1] << "," << green[2];
            EXPECT_GT(green[1], 1.3 * green[2]) << "y " << y << ", z " << z;
        }
    // The light: the brightest region of the image (walls near it may
    // saturate too at the automatic exposure; check_light_stands_out() looks
    // at a darker picture)
    const double light_l = luma(light);
    EXPECT_GT(light_l, 240.0);
    for (const auto& c : {left, right, back}) EXPECT_GE(light_l, luma(c) - 1.0);
    double brightest = 0;
    for (int y = r; y < h - r; y += r)
        for (int x = r; x < w - r; x += r)
            brightest = std::max(brightest, luma(img.mean(x, y, r)));
    EXPECT_GE(light_l, brightest - 1.0) << "something is brighter than the light";
}

/// With the exposure lowered (keys "----": a quarter), the light still
/// saturates while the walls do not: it is clearly the brightest.
void check_light_stands_out(const fs::path& png, int w, int h) {
    const Image img = read_png(png);
    ASSERT_EQ(img.w, w) << png;
    const int r = std::max(2, h / 64);
    auto at = [&](const Point3& p) {
        const auto px = cornell_pixel(p, w, h);
        return luma(img.mean(px[0], px[1], r));
    };
    const double light = at({278.0, 548.5, 279.5});
    EXPECT_GT(light, 240.0);
    for (const Point3& p : std::vector<Point3>{{554.0, 420.0, 300.0},
                                               {0.0, 420.0, 300.0},
                                               {278.0, 420.0, 559.2},
                                               {278.0, 540.0, 100.0},
                                               {150.0, 0.0, 400.0}})
        EXPECT_GT(light, at(p) + 30.0) << p[0] << "," << p[1] << "," << p[2];
}

double mean_abs_diff(const Image& a, const Image& b) {
    if (a.rgb.size() != b.rgb.size() || a.rgb.empty()) return 1e9;
    double s = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i)
        s += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
    return s / a.rgb.size();
}

// ---------------------------------------------------------- screenshots ---

TEST(ViewerScreenshot, SyntheticCornellBox) {
    LCTS_REQUIRE_XVFB();
    const fs::path vtp = temp_dir() / "synthetic.vtp", png = temp_dir() / "synthetic.png";
    write_mesh(vtp, synthetic_cornell_box(), Format::vtp);
    const RunResult r = run_viewer_x(quote(vtp.string()) + " --screenshot " +
                                     quote(png.string()) + " --size 320x256");
    ASSERT_EQ(r.status, 0) << r.err;
    check_cornell_screenshot(png, 320, 256);
    const fs::path dark = temp_dir() / "synthetic-dark.png";
    const RunResult d =
        run_viewer_x(quote(vtp.string()) + " --screenshot " + quote(dark.string()) +
                     " --size 320x256 --keys ----");
    ASSERT_EQ(d.status, 0) << d.err;
    check_light_stands_out(dark, 320, 256);
}

TEST(ViewerScreenshot, VtuAndLegacyVtkLookTheSame) {
    LCTS_REQUIRE_XVFB();
    const Mesh m = synthetic_cornell_box();
    std::vector<Image> images;
    for (const auto& [format, ext] :
         {std::pair{Format::vtp, ".vtp"}, std::pair{Format::vtu, ".vtu"},
          std::pair{Format::legacy, ".vtk"}}) {
        const fs::path in = temp_dir() / (std::string("formats") + ext),
                       png = temp_dir() / (std::string("formats") + ext + ".png");
        write_mesh(in, m, format);
        const RunResult r = run_viewer_x(quote(in.string()) + " --screenshot " +
                                         quote(png.string()) + " --size 200x200");
        ASSERT_EQ(r.status, 0) << ext << ": " << r.err;
        check_cornell_screenshot(png, 200, 200);
        images.push_back(read_png(png));
    }
    EXPECT_LT(mean_abs_diff(images[0], images[1]), 0.5);
    EXPECT_LT(mean_abs_diff(images[0], images[2]), 0.5);
}

TEST(ViewerScreenshot, CameraFromFileAndFromOption) {
    LCTS_REQUIRE_XVFB();
    // The file's camera looks straight at the red wall from inside the box
    const fs::path vtp = temp_dir() / "camera.vtp", png = temp_dir() / "camera.png";
    write_mesh(vtp, synthetic_cornell_box(), Format::vtp, true,
               {100, 420, 300, 554, 420, 300, 0, 1, 0, 20});
    RunResult r = run_viewer_x(quote(vtp.string()) + " --camera scene --screenshot " +
                               quote(png.string()) + " --size 64x64");
    ASSERT_EQ(r.status, 0) << r.err;
    Image img = read_png(png);
    auto c = img.mean(32, 32, 20);
    EXPECT_GT(c[0], 2.0 * c[1]) << "file camera does not see the red wall";
    // --camera overrides it: look at the green wall
    r = run_viewer_x(quote(vtp.string()) +
                     " --camera 450,420,300,0,420,300,0,1,0,20 --screenshot " +
                     quote(png.string()) + " --size 64x64");
    ASSERT_EQ(r.status, 0) << r.err;
    img = read_png(png);
    c = img.mean(32, 32, 20);
    EXPECT_GT(c[1], 1.5 * c[0]) << "--camera does not see the green wall";
    // A malformed camera is a usage error
    r = run_viewer_no_x(quote(vtp.string()) + " --camera 1,2,3 --screenshot " +
                        quote(png.string()));
    EXPECT_EQ(r.status, 2) << r.err;
}

TEST(ViewerScreenshot, ColourModesLinksAndShaft) {
    LCTS_REQUIRE_XVFB();
    const Mesh m = synthetic_cornell_box();
    const fs::path vtp = temp_dir() / "modes.vtp", links = temp_dir() / "modes.links.vtp";
    write_mesh(vtp, m, Format::vtp);
    write_links(links, m);
    auto shot = [&](const std::string& name, const std::string& extra) {
        const fs::path png = temp_dir() / (name + ".png");
        const RunResult r =
            run_viewer_x(quote(vtp.string()) + " --screenshot " + quote(png.string()) +
                         " --size 160x160 " + extra);
        EXPECT_EQ(r.status, 0) << name << ": " << r.err;
        return read_png(png);
    };
    const Image base = shot("base", "");
    const Image level = shot("level", "--colour level");
    const Image lum = shot("luminance", "--colour luminance --edges");
    const Image link =
        shot("link", "--links " + quote(links.string()) + " --select-link 1");
    const Image element =
        shot("element", "--links " + quote(links.string()) + " --select 0");
    ASSERT_EQ(base.w, 160);
    for (const Image* img : {&level, &lum, &link, &element}) {
        ASSERT_EQ(img->w, 160);
        EXPECT_GT(mean_abs_diff(base, *img), 0.2) << "option changed nothing";
    }
    // The shaft of link 1 (light → floor element 2) is drawn between them
    EXPECT_GT(mean_abs_diff(link, element), 0.2);
    // Keys do what the options do; '+' raises the exposure
    EXPECT_LT(mean_abs_diff(level, shot("keys-c", "--keys c")), 0.5);
    EXPECT_LT(mean_abs_diff(lum, shot("keys-cce", "--keys cce")), 0.5);
    const Image brighter = shot("keys-plus", "--keys ++");
    double base_sum = 0, brighter_sum = 0;
    for (std::size_t i = 0; i < base.rgb.size() && i < brighter.rgb.size(); ++i) {
        base_sum += base.rgb[i];
        brighter_sum += brighter.rgb[i];
    }
    EXPECT_GT(brighter_sum, base_sum * 1.05);
    // Selecting unknown things, or a link without links, is a usage error
    for (const std::string& bad : std::vector<std::string>{
             "--select 9999", "--select-link 0", "--keys cz",
             "--links " + quote(links.string()) + " --select-link 4"}) {
        const RunResult r =
            run_viewer_no_x(quote(vtp.string()) + " --screenshot " +
                            quote((temp_dir() / "bad.png").string()) + " " + bad);
        EXPECT_EQ(r.status, 2) << bad << ": " << r.err;
    }
}

// `radiosity solve` on the Cornell box, then the same checks on its picture.
TEST(ViewerScreenshot, SolvedCornellBox) {
    LCTS_REQUIRE_XVFB();
    // With the viewer built, `radiosity` is built too: a missing or broken
    // solve fails here rather than skipping
    ASSERT_TRUE(fs::exists(k_radiosity)) << k_radiosity;
    const fs::path scene = fs::path(LCTS_SOURCE_DIR) / "scenes" / "cornell-box.obj";
    ASSERT_TRUE(fs::exists(scene)) << scene;
    const fs::path vtp = temp_dir() / "solved.vtp", png = temp_dir() / "solved.png";
    const RunResult s = run(quote(k_radiosity) + " solve " + quote(scene.string()) +
                            " -o " + quote(vtp.string()) + " --stats " +
                            quote((temp_dir() / "solved.json").string()) + " --image " +
                            quote((temp_dir() / "solved-render.png").string()) +
                            " --quiet --eps 1e-4 --min-area 1e-3");
    ASSERT_EQ(s.status, 0) << s.err;
    const RunResult r =
        run_viewer_x(quote(vtp.string()) + " --screenshot " + quote(png.string()) +
                     " --size 256x256 --camera scene");
    ASSERT_EQ(r.status, 0) << r.err;
    check_cornell_screenshot(png, 256, 256);
    const fs::path dark = temp_dir() / "solved-dark.png";
    const RunResult d =
        run_viewer_x(quote(vtp.string()) + " --screenshot " + quote(dark.string()) +
                     " --size 256x256 --camera scene --keys ----");
    ASSERT_EQ(d.status, 0) << d.err;
    check_light_stands_out(dark, 256, 256);
}

/// The link of a links file with the most entries `weight` counts in its
/// range of field-data array `flat` (e.g. leaf cells of its HLCTS), or -1.
template <class Weight>
vtkIdType richest_link(const fs::path& links, const char* flat, Weight weight) {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(links.string().c_str());
    reader->Update();
    vtkPolyData* data = reader->GetOutput();
    vtkDataArray* first = data->GetCellData()->GetArray(schema::kDetailFirst);
    vtkDataArray* count = data->GetCellData()->GetArray(schema::kDetailCount);
    vtkFieldData* fd = data->GetFieldData();
    if (!first || !count || !fd->GetArray(flat)) return -1;
    vtkIdType best = -1;
    int best_weight = 0;
    for (vtkIdType l = 0; l < data->GetNumberOfCells(); ++l) {
        int w = 0;
        const auto f = static_cast<vtkIdType>(first->GetComponent(l, 0));
        for (vtkIdType i = f; i < f + static_cast<vtkIdType>(count->GetComponent(l, 0));
             ++i)
            w += weight(fd, i);
        if (w > best_weight) {
            best_weight = w;
            best = l;
        }
    }
    return best;
}

// The same solution solved with kd, hlcts and shaft (the solutions are
// identical, so are the links' order): a picked link shows its HLCTS cells or
// its shaft candidates on top of what the kd links file (no details) shows.
TEST(ViewerScreenshot, OracleDetailsOfAPickedLink) {
    LCTS_REQUIRE_XVFB();
    const fs::path scene = fs::path(LCTS_SOURCE_DIR) / "scenes" / "cornell-box.obj";
    ASSERT_TRUE(fs::exists(scene));
    auto solve = [&](const std::string& method) {
        const fs::path stem = temp_dir() / ("details-" + method);
        const RunResult s = run(
            quote(k_radiosity) + " solve " + quote(scene.string()) + " --visibility " +
            method + " --eps 1e-3 --min-area 1e-3 --quiet --resolution 16 -o " +
            quote(stem.string() + ".vtp") + " --stats " + quote(stem.string() + ".json") +
            " --image " + quote(stem.string() + ".png") + " --links " +
            quote(stem.string() + ".links.vtp"));
        EXPECT_EQ(s.status, 0) << method << ": " << s.err;
        return stem;
    };
    const fs::path kd = solve("kd"), hlcts = solve("hlcts"), shaft = solve("shaft");
    auto shot = [&](const fs::path& stem, const std::string& name,
                    const std::string& extra) {
        const fs::path png = temp_dir() / ("details-" + name + ".png");
        const RunResult r = run_viewer_x(
            quote(kd.string() + ".vtp") + " --links " +
            quote(stem.string() + ".links.vtp") + " --camera scene --screenshot " +
            quote(png.string()) + " --size 200x200 " + extra);
        EXPECT_EQ(r.status, 0) << name << ": " << r.err;
        return read_png(png);
    };
    // The link whose cut holds the most leaves with primitives, and the one
    // with the most shaft candidates
    const vtkIdType cut_link = richest_link(
        hlcts.string() + ".links.vtp", schema::kDetailCellBoxes,
        [](vtkFieldData* fd, vtkIdType i) {
            return fd->GetArray(schema::kDetailCellKinds)->GetComponent(i, 0) == 1.0;
        });
    const vtkIdType shaft_link =
        richest_link(shaft.string() + ".links.vtp", schema::kDetailPrimitives,
                     [](vtkFieldData*, vtkIdType) { return 1; });
    ASSERT_GE(cut_link, 0) << "no hlcts link with a non-empty leaf in its cut";
    ASSERT_GE(shaft_link, 0) << "no shaft link with candidates";

    // A kd links file has no details and still works: the shaft is drawn
    const Image none = shot(kd, "none", "");
    const std::string pick_cut = "--select-link " + std::to_string(cut_link);
    const std::string pick_shaft = "--select-link " + std::to_string(shaft_link);
    const Image kd_cut = shot(kd, "kd-cut", pick_cut);
    const Image kd_shaft = shot(kd, "kd-shaft", pick_shaft);
    ASSERT_EQ(none.w, 200);
    EXPECT_GT(mean_abs_diff(none, kd_cut), 0.2) << "selecting a kd link drew nothing";
    // The HLCTS cells and the candidates add to the kd picture
    const Image with_cells = shot(hlcts, "hlcts", pick_cut);
    const Image with_candidates = shot(shaft, "shaft", pick_shaft);
    EXPECT_GT(mean_abs_diff(kd_cut, with_cells), 0.2) << "no HLCTS cells drawn";
    EXPECT_GT(mean_abs_diff(kd_shaft, with_candidates), 0.2) << "no candidates drawn";
    // Candidates are tinted magenta or violet (blue well above green): where
    // the pictures differ, blue gains on green
    std::size_t changed = 0, tinted = 0;
    for (std::size_t i = 0;
         i + 2 < kd_shaft.rgb.size() && i + 2 < with_candidates.rgb.size(); i += 3) {
        const unsigned char* a = &kd_shaft.rgb[i];
        const unsigned char* b = &with_candidates.rgb[i];
        if (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) < 30)
            continue;
        ++changed;
        tinted += (b[2] - b[1]) > (a[2] - a[1]) + 20;
    }
    EXPECT_GT(changed, 100u);
    EXPECT_GT(tinted, changed * 3 / 4)
        << tinted << " of " << changed << " changed pixels";
}

// The leaf whose ancestors send it the most links: they are drawn by
// default, `l` hides them, and a links file without `element_parent` (an
// older one) still loads and shows the own links only.
TEST(ViewerScreenshot, PickedLeafShowsItsAncestorsLinks) {
    LCTS_REQUIRE_XVFB();
    const SolvedCornell& c = solved_cornell();
    const LinkIndex index = index_of_file(c.links);
    std::uint32_t leaf = 0;
    std::size_t most = 0;
    for (const std::uint32_t e : c.sol.leaves())
        if (const std::size_t n = index.select(e).ancestor_links(); n > most) {
            most = n;
            leaf = e;
        }
    ASSERT_GT(most, 5u);
    const fs::path old = temp_dir() / "hierarchy-old.links.vtp";
    {
        auto data = read_polydata(c.links);
        data->GetFieldData()->RemoveArray(schema::kElementParent);
        vtkNew<vtkXMLPolyDataWriter> writer;
        writer->SetFileName(old.string().c_str());
        writer->SetInputData(data);
        ASSERT_EQ(writer->Write(), 1);
    }
    auto shot = [&](const std::string& name, const fs::path& links,
                    const std::string& extra) {
        const fs::path png = temp_dir() / ("hierarchy-" + name + ".png");
        const RunResult r = run_viewer_x(
            quote(c.vtp.string()) + " --links " + quote(links.string()) +
            " --camera scene --size 200x200 --screenshot " + quote(png.string()) +
            " --select " + std::to_string(leaf) + " " + extra);
        EXPECT_EQ(r.status, 0) << name << ": " << r.err;
        return read_png(png);
    };
    const Image all = shot("all", c.links, "");
    const Image own = shot("own", c.links, "--keys l");
    const Image again = shot("again", c.links, "--keys ll");
    const Image old_own = shot("old", old, "");
    const Image old_toggled = shot("old-l", old, "--keys l");
    ASSERT_EQ(all.w, 200);
    EXPECT_GT(mean_abs_diff(all, own), 0.2) << "the ancestors' links are not drawn";
    EXPECT_LT(mean_abs_diff(all, again), 0.5) << "'l' twice is not the default";
    EXPECT_LT(mean_abs_diff(own, old_own), 0.5) << "an old links file draws more";
    EXPECT_LT(mean_abs_diff(own, old_toggled), 0.5);
}

// ------------------------------------------------------------ bad input ---

/// Exit status 2, one line on stderr naming the file, no VTK trace.
void expect_clean_failure(const RunResult& r, const fs::path& file) {
    EXPECT_EQ(r.status, 2) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line:\n" << r.err;
    EXPECT_NE(r.err.find(file.filename().string()), std::string::npos) << r.err;
    for (const char* trace : {"ERROR: In", "ERR|", "vtkXML", "0x", "Warning"})
        EXPECT_EQ(r.err.find(trace), std::string::npos) << r.err;
}

/// The bad links files of bad_links() over `m` (those about the hierarchy
/// when `hierarchy`, else those about oracle details) make the viewer fail
/// cleanly with `vtp`.
void expect_bad_links_refused(const fs::path& vtp, const Mesh& m, bool hierarchy) {
    const fs::path d = vtp.parent_path();
    for (const LinksCase& c : bad_links(m.cells.size())) {
        if ((c.name.rfind("parents-", 0) == 0) != hierarchy) continue;
        SCOPED_TRACE(c.name);
        const fs::path f = d / (c.name + ".links.vtp");
        write_links(f, m, c.extra);
        expect_clean_failure(
            run_viewer_no_x(quote(vtp.string()) + " --links " + quote(f.string()) +
                            " --screenshot " + quote((d / "never.png").string())),
            f);
        EXPECT_FALSE(fs::exists(d / "never.png"));
    }
}

/// The good links files of good_links() (selected as above) get past
/// reading, to the missing display (status 1).
void expect_good_links_accepted(const fs::path& vtp, const Mesh& m, bool hierarchy) {
    const fs::path d = vtp.parent_path();
    for (const LinksCase& c : good_links(m.cells.size())) {
        if ((c.name.rfind("parents-", 0) == 0) != hierarchy) continue;
        SCOPED_TRACE(c.name);
        const fs::path f = d / (c.name + ".links.vtp");
        write_links(f, m, c.extra);
        EXPECT_EQ(run_viewer_no_x(quote(vtp.string()) + " --links " + quote(f.string()) +
                                  " --screenshot " + quote((d / "never.png").string()))
                      .status,
                  1);
    }
}

TEST(ViewerBadInput, MissingEmptyCorruptOrNotASolution) {
    LCTS_REQUIRE_VIEWER();
    const fs::path d = temp_dir();
    for (const fs::path& f : write_bad_solutions(d, synthetic_cornell_box())) {
        SCOPED_TRACE(f.filename().string());
        expect_clean_failure(run_viewer_no_x(quote(f.string()) + " --screenshot " +
                                             quote((d / "never.png").string())),
                             f);
        EXPECT_FALSE(fs::exists(d / "never.png"));
    }
}

TEST(ViewerBadInput, BadLinksFile) {
    LCTS_REQUIRE_VIEWER();
    const fs::path d = temp_dir(), vtp = d / "ok.vtp", links = d / "not-links.vtp";
    const Mesh m = synthetic_cornell_box();
    write_mesh(vtp, m, Format::vtp);
    write_mesh(links, m, Format::vtp);  // polygons, no form factors
    expect_clean_failure(
        run_viewer_no_x(quote(vtp.string()) + " --links " + quote(links.string()) +
                        " --screenshot " + quote((d / "never.png").string())),
        links);
    // Oracle ranges must lie inside their flat array, and that array must exist
    expect_bad_links_refused(vtp, m, false);
    // The consistent one gets past reading (to the missing display)
    expect_good_links_accepted(vtp, m, false);
    // A good file without any display: one clear line, status 1, no crash
    const RunResult r = run_viewer_no_x(quote(vtp.string()) + " --screenshot " +
                                        quote((d / "never.png").string()));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
}

// Field data `element_parent` that is not the hierarchy of these elements:
// one clear line, status 2, before any window.
TEST(ViewerBadInput, BadElementParent) {
    LCTS_REQUIRE_VIEWER();
    const fs::path vtp = temp_dir() / "parents.vtp";
    const Mesh m = synthetic_cornell_box();
    write_mesh(vtp, m, Format::vtp);
    expect_bad_links_refused(vtp, m, true);
    // A good one gets past reading, to the missing display
    expect_good_links_accepted(vtp, m, true);
}

// Non-finite or out-of-range numbers are refused in one readable line,
// status 2, before any input is read or window opened.
TEST(ViewerBadInput, NonFiniteAndOutOfRangeOptions) {
    LCTS_REQUIRE_VIEWER();
    const fs::path d = temp_dir(), vtp = d / "options.vtp", png = d / "never.png";
    write_mesh(vtp, synthetic_cornell_box(), Format::vtp);
    for (const std::string& bad : std::vector<std::string>{
             "--gamma nan", "--gamma inf", "--gamma -inf", "--gamma 1e300", "--gamma 0.1",
             "--gamma ''", "--exposure nan", "--exposure inf", "--exposure -inf",
             "--exposure 0", "--exposure -2", "--exposure 1e999", "--exposure ''",
             "--exposure 1e308x", "--max-memory nan", "--max-memory 0",
             "--max-memory ''"}) {
        SCOPED_TRACE(bad);
        const RunResult r = run_viewer_no_x(quote(vtp.string()) + " --screenshot " +
                                            quote(png.string()) + " " + bad);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line:\n" << r.err;
        EXPECT_NE(r.err.find(bad.substr(0, bad.find(' '))), std::string::npos) << r.err;
        EXPECT_LT(r.err.size(), 160u) << r.err;
        EXPECT_EQ(r.err.find("17976931348623157"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(png));
    }
    // Good values get past the options (to the missing display)
    EXPECT_EQ(
        run_viewer_no_x(quote(vtp.string()) + " --screenshot " + quote(png.string()) +
                        " --gamma 10 --exposure 1e-3 --max-memory 2G")
            .status,
        1);
}

// A screenshot whose estimated memory exceeds the budget is refused with the
// estimate, before the input is read; within the budget it is taken.
TEST(ViewerBadInput, ScreenshotOverTheMemoryBudget) {
    LCTS_REQUIRE_XVFB();
    const fs::path d = temp_dir(), vtp = d / "memory.vtp", png = d / "memory.png";
    write_mesh(vtp, synthetic_cornell_box(), Format::vtp);
    RunResult r =
        run_viewer_no_x(quote(vtp.string()) + " --screenshot " + quote(png.string()) +
                        " --size 8192x8192 --max-memory 1G");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
    EXPECT_NE(r.err.find("8192x8192"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("5.06 GB"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("1 GB"), std::string::npos) << r.err;
    // Before reading: a missing solution is not even looked at
    r = run_viewer_no_x(quote((d / "no-such.vtp").string()) + " --screenshot " +
                        quote(png.string()) + " --size 4096x4096 --max-memory 100M");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(png));
    // Within the budget
    r = run_viewer_x(quote(vtp.string()) + " --screenshot " + quote(png.string()) +
                     " --size 64x64 --max-memory 100M");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(read_png(png).w, 64);
}

}  // namespace

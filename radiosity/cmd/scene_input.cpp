#include "radiosity/cmd/scene_input.h"

#include <filesystem>
#include <stdexcept>

#include "lcts/scene/emission.h"
#include "lcts/scene/error.h"
#include "lcts/scene/load.h"
#include "lcts/util/numbers.h"
#include "radiosity/cmd/suggest.h"

namespace radiosity::cmd {
namespace {

struct LightSpec {
    std::string name;
    lcts::Vec3 emission;
};

// `NAME=R,G,B` or `NAME=W` (radiant exitance, each value in [0, 1e15]).
LightSpec parse_light(const std::string& text) {
    const std::size_t eq = text.rfind('=');
    if (eq == std::string::npos || eq == 0)
        throw std::invalid_argument("expected NAME=R,G,B or NAME=W, got " +
                                    lcts::quoted_text(text));
    LightSpec spec{text.substr(0, eq), lcts::Vec3::Zero()};
    std::vector<double> values;
    std::size_t start = eq + 1;
    while (true) {
        const std::size_t comma = text.find(',', start);
        values.push_back(lcts::parse_finite(
            text.substr(start, comma == std::string::npos ? std::string::npos
                                                          : comma - start),
            0.0, 1e15));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (values.size() != 1 && values.size() != 3)
        throw std::invalid_argument("expected one or three emission values in " +
                                    lcts::quoted_text(text));
    for (int c = 0; c < 3; ++c)
        spec.emission[c] = static_cast<float>(values[values.size() == 1 ? 0 : c]);
    return spec;
}

std::string count_text(std::uint64_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

void add_scene_input_options(CLI::App* sub, SceneInput& input, bool builtin_default,
                             bool with_two_sided) {
    CLI::Option* files = sub->add_option(
        "scene", input.files,
        builtin_default
            ? "Scene files (.obj, .nff, .ply), loaded into one scene (default: the "
              "built-in Cornell box)"
            : "Scene files (.obj, .nff, .ply), loaded into one scene");
    if (!builtin_default) files->required();
    sub->add_flag("--strict", input.strict,
                  "Refuse degenerate, non-planar and duplicate faces (by default they "
                  "are dropped, cut into triangles and dropped, with a warning)");
    sub->add_option("--light", input.lights,
                    "NAME=R,G,B or NAME=W: emission (radiant exitance) for the material, "
                    "object or group NAME (several files: NAME or FILESTEM:NAME)")
        ->check(CLI::Validator(
            [](const std::string& text) -> std::string {
                try {
                    parse_light(text);
                } catch (const std::invalid_argument& e) {
                    return e.what();
                }
                return {};
            },
            "NAME=R,G,B"));
    if (with_two_sided)
        sub->add_flag("--two-sided", input.two_sided,
                      "Every surface emits and receives on both sides (one element per "
                      "side); otherwise only on its front, the counter-clockwise side");
}

lcts::Scene load_input(const SceneInput& input) {
    lcts::LoadOptions options;
    options.repair = !input.strict;
    std::vector<std::filesystem::path> paths(input.files.begin(), input.files.end());
    lcts::Scene scene =
        paths.empty() ? lcts::builtin_cornell_box() : lcts::load_scenes(paths, options);
    for (const std::string& text : input.lights) {
        const LightSpec spec = parse_light(text);
        if (lcts::set_emission(scene, spec.name, spec.emission) > 0) continue;
        std::string message =
            "--light: no material, object or group named '" + spec.name + "'";
        const std::string near = closest_name(spec.name, lcts::emission_targets(scene));
        if (!near.empty()) message += " (did you mean '" + near + "'?)";
        throw lcts::InputError(scene.source, 0, message);
    }
    if (input.two_sided)
        for (lcts::Material& m : scene.materials) m.two_sided = true;
    return scene;
}

std::string input_stem(const SceneInput& input) {
    return input.files.empty() ? "cornell-box"
                               : std::filesystem::path(input.files[0]).stem().string();
}

std::vector<std::string> repair_warnings(const lcts::Scene& scene) {
    const lcts::LoadRepairs& r = scene.repairs;
    struct Repair {
        std::uint64_t count;
        const char *done, *one, *many, *note;
    };
    const Repair repairs[] = {
        {r.merged_vertices, "merged", "duplicate vertex", "duplicate vertices",
         "(repeated in a row in a face)"},
        {r.degenerate_faces, "dropped", "degenerate face", "degenerate faces",
         "(zero area; --strict refuses them)"},
        {r.nonplanar_faces, "cut", "non-planar face", "non-planar faces",
         "into triangles (--strict refuses them)"},
        {r.duplicate_faces, "dropped", "duplicate face", "duplicate faces",
         "(the same vertices as an earlier face, same side; --strict refuses them)"},
    };
    std::vector<std::string> out;
    for (const Repair& k : repairs)
        if (k.count > 0)
            out.push_back(std::string(k.done) + " " + count_text(k.count, k.one, k.many) +
                          " " + k.note);
    return out;
}

}  // namespace radiosity::cmd

#pragma once
// The input side shared by `solve` and `info`: scene files (several load into
// one scene), tolerant or strict loading, lights by name and two-sided
// surfaces.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "lcts/scene/scene.h"

namespace radiosity::cmd {

/// The scene as the command line asks for it.
struct SceneInput {
    std::vector<std::string> files;   ///< empty: the built-in Cornell box
    bool strict = false;              ///< refuse what a tolerant load repairs
    bool two_sided = false;           ///< every material two-sided
    std::vector<std::string> lights;  ///< `NAME=R,G,B` or `NAME=W`, in order
};

/// Adds the positional scene files (required unless `builtin_default`),
/// --strict, --light and, with `with_two_sided`, --two-sided to `sub`.
void add_scene_input_options(CLI::App* sub, SceneInput& input, bool builtin_default,
                             bool with_two_sided);

/// Loads the scene: the files (or the built-in Cornell box), then each
/// --light in order, then --two-sided. Throws lcts::InputError for a bad file
/// and for a --light name that matches nothing (naming it, with the closest
/// name when there is one).
lcts::Scene load_input(const SceneInput& input);

/// The name of the input for default output files: the first file's stem, or
/// "cornell-box".
std::string input_stem(const SceneInput& input);

/// One warning line per kind of repair the load made (empty when none).
std::vector<std::string> repair_warnings(const lcts::Scene& scene);

}  // namespace radiosity::cmd

#include "lcts/scene/emission.h"

#include <map>

namespace lcts {
namespace {

// `candidate` is `name`, or `name` after a file prefix (`stem:name`) in a
// merged scene.
bool names(const Scene& scene, const std::string& candidate, const std::string& name) {
    if (candidate == name) return true;
    if (scene.files.empty() || candidate.size() <= name.size()) return false;
    const std::size_t cut = candidate.size() - name.size();
    return candidate[cut - 1] == ':' && candidate.compare(cut, name.size(), name) == 0 &&
           candidate.find(':') == cut - 1;
}

// Primitives whose entry in `prim_name` is one of `matched`, relit: each
// gets a copy of its material with the emission, one copy per material.
void relight_primitives(Scene& scene, const std::vector<std::uint32_t>& prim_name,
                        const std::vector<bool>& matched, const std::string& name,
                        const Vec3& emission) {
    std::map<std::uint32_t, std::uint32_t> copy_of;
    for (std::uint32_t p = 0; p < prim_name.size(); ++p) {
        if (prim_name[p] == kNoName || !matched[prim_name[p]]) continue;
        const std::uint32_t m = scene.prim_material[p];
        auto it = copy_of.find(m);
        if (it == copy_of.end()) {
            Material lit = scene.materials[m];
            lit.name += "@" + name;
            lit.emission = emission;
            it = copy_of.emplace(m, static_cast<std::uint32_t>(scene.materials.size()))
                     .first;
            scene.materials.push_back(std::move(lit));
        }
        scene.prim_material[p] = it->second;
    }
}

}  // namespace

int set_emission(Scene& scene, const std::string& name, const Vec3& emission) {
    int matches = 0;
    for (Material& m : scene.materials)
        if (names(scene, m.name, name)) {
            m.emission = emission;
            ++matches;
        }
    auto match_names = [&](const std::vector<std::string>& list,
                           const std::vector<std::uint32_t>& prim_name) {
        std::vector<bool> matched(list.size(), false);
        bool any = false;
        for (std::size_t i = 0; i < list.size(); ++i)
            if (names(scene, list[i], name)) {
                matched[i] = true;
                any = true;
                ++matches;
            }
        if (any) relight_primitives(scene, prim_name, matched, name, emission);
    };
    match_names(scene.object_names, scene.prim_object);
    match_names(scene.group_names, scene.prim_group);
    return matches;
}

std::vector<std::string> emission_targets(const Scene& scene) {
    std::vector<std::string> out;
    for (const Material& m : scene.materials) out.push_back(m.name);
    out.insert(out.end(), scene.object_names.begin(), scene.object_names.end());
    out.insert(out.end(), scene.group_names.begin(), scene.group_names.end());
    return out;
}

}  // namespace lcts

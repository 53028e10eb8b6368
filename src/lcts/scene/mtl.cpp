// MTL reader: only what the radiosity solver needs (Kd, Ke). OpenMesh's OBJ
// reader does not read Ke, so materials are parsed here.

#include <set>

#include "lcts/scene/load.h"
#include "lcts/scene/load_util.h"

namespace lcts {
namespace {

// The name of a newmtl/usemtl statement: the rest of the line, trimmed.
std::string rest_of_line(const std::vector<std::string_view>& words) {
    std::string out;
    for (std::size_t i = 1; i < words.size(); ++i) {
        if (i > 1) out += ' ';
        out += words[i];
    }
    return out;
}

// `Kd r [g b]`: one value means grey.
Vec3 read_rgb(const std::vector<std::string_view>& words, const std::string& name,
              int line) {
    const std::string what(words[0]);
    if (words.size() > 1 && (words[1] == "spectral" || words[1] == "xyz"))
        throw InputError(name, line,
                         what + " " + std::string(words[1]) + " is not supported");
    if (words.size() != 2 && words.size() != 4)
        throw InputError(name, line, what + " needs 1 or 3 values");
    Vec3 c;
    for (std::size_t i = 1; i < words.size(); ++i) {
        float v = 0.0f;
        const detail::NumberStatus s = detail::parse_float(words[i], v);
        if (s == detail::NumberStatus::NotFinite)
            throw InputError(name, line, "non-finite " + what + " value");
        if (s != detail::NumberStatus::Ok)
            throw InputError(name, line,
                             "expected a number in " + what + ", got '" +
                                 detail::printable(words[i]) + "'");
        c[static_cast<int>(i) - 1] = v;
    }
    if (words.size() == 2) c = Vec3::Constant(c.x());
    return c;
}

}  // namespace

std::vector<Material> load_mtl(std::istream& in, const std::string& name) {
    const std::string text = detail::read_all(in, name);
    std::vector<Material> materials;
    std::set<std::string> names;
    detail::for_each_line(text, [&](std::string_view line, int number) {
        const auto hash = line.find('#');
        if (hash != std::string_view::npos) line = line.substr(0, hash);
        const std::vector<std::string_view> words = detail::split_words(line);
        if (words.empty()) return;
        const std::string_view key = words[0];
        if (key == "newmtl") {
            const std::string mname = rest_of_line(words);
            if (mname.empty()) throw InputError(name, number, "newmtl without a name");
            if (!names.insert(mname).second)
                throw InputError(
                    name, number,
                    "material '" + detail::printable(mname) + "' defined twice");
            Material m = detail::default_material();
            m.name = mname;
            materials.push_back(m);
        } else if (key == "Kd" || key == "Ke") {
            if (materials.empty())
                throw InputError(name, number, std::string(key) + " before any newmtl");
            const Vec3 c = read_rgb(words, name, number);
            if (key == "Kd") {
                if ((c.array() < 0.0f).any() || (c.array() > 1.0f).any())
                    throw InputError(name, number, "Kd outside [0, 1]");
                materials.back().color = c;
                materials.back().reflectance = c;
            } else {
                if ((c.array() < 0.0f).any())
                    throw InputError(name, number, "negative Ke");
                if ((c.array() > detail::kMaxEmission).any())
                    throw InputError(name, number,
                                     "Ke above 1e15 (radiosity would overflow single "
                                     "precision)");
                materials.back().emission = c;
            }
        }
        // Every other statement (Ka, Ks, Ns, d, illum, maps, ...) is ignored.
    });
    return materials;
}

}  // namespace lcts

#include "scenes/lit/lit_spd.h"

#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "lcts/scene/load.h"
#include "lcts/util/output_files.h"

namespace lcts::scenes {

void write_lit_spd(spd::SpdScene scene, int size, const std::filesystem::path& obj_path) {
    std::stringstream nff;
    spd::write_spd(scene, size, nff);
    const std::string name(spd::spd_name(scene));
    const Scene parsed = load_nff(nff, name + ".nff");
    const Geometry& g = parsed.geometry;

    // Polygons and patches only; the "up" of the light is the camera's up.
    Aabb box;
    std::vector<std::uint32_t> faces;
    for (std::uint32_t p = 0; p < g.size(); ++p) {
        if (g.type(p) != PrimType::Polygon && g.type(p) != PrimType::Patch) continue;
        faces.push_back(p);
        box.extend(g.bounds(p));
    }
    if (faces.empty())
        throw InputError("", 0,
                         "SPD " + name + " has no polygons to light (use mount, tetra, "
                                         "gears or teapot)");
    const Vec3 up = parsed.camera ? Vec3(parsed.camera->up.normalized()) : Vec3::UnitZ();
    int axis = 0;
    up.cwiseAbs().maxCoeff(&axis);
    const float sign = up[axis] > 0 ? 1.0f : -1.0f;
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const Vec3 c = box.center(), e = box.extent();
    const float half = 0.25f * std::max(e[a1], e[a2]);
    const float level =
        (sign > 0 ? box.hi[axis] : box.lo[axis]) + sign * 0.2f * e.maxCoeff();
    std::array<Vec3, 4> light;
    for (int i = 0; i < 4; ++i) {
        Vec3 v = c;
        v[axis] = level;
        v[a1] += (i == 1 || i == 2) ? half : -half;
        v[a2] += (i >= 2) ? half : -half;
        light[i] = v;
    }
    // Counter-clockwise seen from below (facing −up) when the axes are right-handed.
    if (sign > 0) std::swap(light[1], light[3]);

    std::filesystem::path mtl_path = obj_path;
    mtl_path.replace_extension(".mtl");
    // The OBJ and its MTL are committed together.
    OutputFiles files;
    std::map<std::uint32_t, std::string> material_names;
    {
        std::ostringstream out;
        out << "# Materials of SPD " << name << " (size " << size
            << "): NFF colour x Kd as diffuse reflectance; an added area light.\n";
        for (std::uint32_t p : faces) {
            const std::uint32_t m = parsed.prim_material[p];
            if (material_names.count(m)) continue;
            const std::string mname = "m" + std::to_string(material_names.size());
            material_names[m] = mname;
            const Vec3 r = parsed.materials[m].reflectance.cwiseMin(0.95f);
            out << "newmtl " << mname << "\nKd " << r.x() << ' ' << r.y() << ' ' << r.z()
                << "\n\n";
        }
        out << "newmtl light\nKd 0.5 0.5 0.5\nKe 30 30 30\n";
        files.stage(mtl_path, out.str());
    }
    {
        std::ostringstream out;
        out.precision(9);
        out << "# SPD " << name << " (size " << size << ") with an area light; "
            << faces.size() + 1 << " polygons.\n";
        if (parsed.camera) {
            const Camera& cam = *parsed.camera;
            out << "# camera from " << cam.from.x() << ' ' << cam.from.y() << ' '
                << cam.from.z() << " at " << cam.at.x() << ' ' << cam.at.y() << ' '
                << cam.at.z() << " up " << cam.up.x() << ' ' << cam.up.y() << ' '
                << cam.up.z() << " angle " << cam.angle << '\n';
        }
        out << "mtllib " << mtl_path.filename().string() << '\n';
        std::size_t next = 1;
        std::uint32_t current = kNoPrimitive;
        for (std::uint32_t p : faces) {
            const auto verts = g.polygon_vertices(p);
            for (const Vec3& v : verts)
                out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
            const std::uint32_t m = parsed.prim_material[p];
            if (m != current) {
                current = m;
                out << "usemtl " << material_names[m] << '\n';
            }
            out << 'f';
            for (std::size_t i = 0; i < verts.size(); ++i) out << ' ' << next + i;
            out << '\n';
            next += verts.size();
        }
        for (const Vec3& v : light)
            out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
        out << "usemtl light\nf " << next << ' ' << next + 1 << ' ' << next + 2 << ' '
            << next + 3 << '\n';
        files.stage(obj_path, out.str());
    }
    files.commit();
}

}  // namespace lcts::scenes

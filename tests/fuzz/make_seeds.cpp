// Writes the fuzzers' seed corpus from the project's scenes: the Cornell box,
// the test data, a small generated room and lit SPD scene, every SPD scene at
// its smallest size, and PLY versions of the room in all three formats with
// the extra elements and properties a PLY file may carry.
//
// Also command lines for the CLI target and the choices of a valid solution
// and links file for the structure-aware `.vtp` target.
//
// Usage: fuzz_make_seeds SOURCE_DIR OUT_DIR
//        (writes OUT_DIR/{obj,mtl,nff,ply,cli,vtp})

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>

#include "lcts/scene/load.h"
#include "scenes/lit/lit_spd.h"
#include "scenes/room/room.h"
#include "scenes/spd/spd.h"

namespace fs = std::filesystem;

namespace {

// Seeds stay small: libFuzzer mutates short inputs far faster.
constexpr std::uintmax_t kMaxSeedBytes = 64 * 1024;

void copy_seed(const fs::path& from, const fs::path& dir) {
    if (fs::file_size(from) <= kMaxSeedBytes)
        fs::copy_file(from, dir / from.filename(), fs::copy_options::overwrite_existing);
}

template <typename T>
void put(std::string& out, T value, bool big_endian) {
    std::string bytes(reinterpret_cast<const char*>(&value), sizeof value);
    if (big_endian) std::reverse(bytes.begin(), bytes.end());
    out += bytes;
}

// The scene's triangles and polygons as PLY: vertices with normals and an
// index list of their own, faces with a texture coordinate list, a flag and a
// colour, and an element no reader knows.
std::string to_ply(const lcts::Scene& scene, const std::string& format) {
    using lcts::PrimType;
    std::vector<lcts::Vec3> verts;
    std::vector<std::vector<std::int32_t>> faces;
    for (std::uint32_t p = 0; p < scene.primitive_count(); ++p) {
        std::vector<lcts::Vec3> loop;
        if (scene.geometry.type(p) == PrimType::Triangle) {
            const lcts::Triangle& t = scene.geometry.triangle(p);
            loop = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        } else if (scene.geometry.type(p) == PrimType::Polygon) {
            const auto span = scene.geometry.polygon_vertices(p);
            loop.assign(span.begin(), span.end());
        } else {
            continue;
        }
        faces.emplace_back();
        for (const lcts::Vec3& v : loop) {
            faces.back().push_back(static_cast<std::int32_t>(verts.size()));
            verts.push_back(v);
        }
    }
    std::ostringstream head;
    head << "ply\nformat " << format << " 1.0\ncomment fuzz seed\n"
         << "element vertex " << verts.size()
         << "\nproperty float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
         << "element face " << faces.size()
         << "\nproperty list uchar int vertex_indices\n"
            "property list uchar float texcoord\nproperty uchar flags\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "element camera 1\nproperty double view_px\nend_header\n";
    std::string out = head.str();
    const bool ascii = format == "ascii", big = format == "binary_big_endian";
    std::ostringstream text;
    for (const lcts::Vec3& v : verts) {
        if (ascii) {
            text << v.x() << ' ' << v.y() << ' ' << v.z() << " 0 1 0\n";
            continue;
        }
        for (float x : {v.x(), v.y(), v.z(), 0.0f, 1.0f, 0.0f}) put(out, x, big);
    }
    for (std::size_t f = 0; f < faces.size(); ++f) {
        const auto n = static_cast<std::uint8_t>(faces[f].size());
        const std::uint8_t colour = static_cast<std::uint8_t>(40 * (f % 6));
        if (ascii) {
            text << int(n);
            for (std::int32_t i : faces[f]) text << ' ' << i;
            text << ' ' << 2 * int(n);
            for (int i = 0; i < 2 * n; ++i) text << ' ' << 0.25 * (i % 4);
            text << " 1 " << int(colour) << " 128 200\n";
            continue;
        }
        put(out, n, big);
        for (std::int32_t i : faces[f]) put(out, i, big);
        put(out, static_cast<std::uint8_t>(2 * n), big);
        for (int i = 0; i < 2 * n; ++i) put(out, 0.25f * static_cast<float>(i % 4), big);
        for (std::uint8_t b :
             {std::uint8_t(1), colour, std::uint8_t(128), std::uint8_t(200)})
            put(out, b, big);
    }
    if (ascii)
        out += text.str() + "35.5\n";
    else
        put(out, 35.5, big);
    return out;
}

void write(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

// Command lines for fuzz_cli, one argument per line.
std::string argument_lines(std::initializer_list<const char*> args) {
    std::string out;
    for (const char* a : args) out += std::string(out.empty() ? "" : "\n") + a;
    return out;
}

// Bytes from which FuzzedDataProvider returns `choices` in order: it consumes
// from the end, one byte per choice among at most 256 options.
std::string provider_bytes(std::initializer_list<int> choices) {
    std::string out;
    for (int c : choices) out.insert(out.begin(), static_cast<char>(c));
    return out;
}

// fuzz_vtp's choices (see polydata_file there) for a solution of one unit
// quad and for a links file of one line, both valid.
std::string vtp_seed(bool links) {
    std::string s = provider_bytes({4, 1, 1, 1, 1, links ? 1 : 0, 1, 0, 0});
    // Cell data: radiosity (0.5, 0.5, 0.5) for the quad; form factor 0.5 and
    // source and receiver element 0 for the line (Int32 ids).
    std::string arrays = links ? provider_bytes({3, 1, 8, 0, 0, 3,  8, 0, 1, 10, 2,
                                                 0, 3, 0, 0, 1, 11, 2, 0, 3, 0,  0})
                               : provider_bytes({1, 1, 0, 0, 2, 3, 8, 8, 8, 0});
    // Points (0,0,0) (1,0,0) (1,1,0) (0,1,0) in ASCII, then the cell.
    std::string points;
    for (int v : {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0})
        points.insert(0, provider_bytes({0, v}));
    points.insert(0, provider_bytes({0}));
    const std::string cell = links ? provider_bytes({1, 1, 0, 1, 1, 0})
                                   : provider_bytes({3, 1, 0, 1, 1, 1, 2, 1, 3, 0});
    return cell + points + arrays + s;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s SOURCE_DIR OUT_DIR\n", argv[0]);
        return 2;
    }
    const fs::path src = argv[1], out = argv[2];
    try {
        for (const char* dir : {"obj", "mtl", "nff", "ply", "cli", "vtp"})
            fs::create_directories(out / dir);

        // OBJ and MTL: the Cornell box, the test data, a room and a lit SPD
        // scene. The OBJ target resolves `mtllib` names in the MTL folder.
        copy_seed(src / "scenes" / "cornell-box.obj", out / "obj");
        copy_seed(src / "scenes" / "cornell-box.mtl", out / "mtl");
        copy_seed(src / "tests" / "data" / "simple.mtl", out / "mtl");
        lcts::scenes::write_room({3, 1}, out / "obj" / "room.obj");
        lcts::scenes::write_lit_spd(lcts::spd::SpdScene::Tetra, 1,
                                    out / "obj" / "tetra.obj");
        for (const char* mtl : {"room.mtl", "tetra.mtl"})
            fs::rename(out / "obj" / mtl, out / "mtl" / mtl);

        // NFF: the test scene and every SPD scene at its smallest size.
        copy_seed(src / "tests" / "data" / "small.nff", out / "nff");
        for (const lcts::spd::SpdScene s : lcts::spd::kAllSpdScenes) {
            std::ostringstream nff;
            lcts::spd::write_spd(s, lcts::spd::min_size(s), nff);
            if (nff.str().size() <= kMaxSeedBytes)
                write(out / "nff" / (std::string(lcts::spd::spd_name(s)) + ".nff"),
                      nff.str());
        }

        // PLY: the test cube, and the room in every format.
        copy_seed(src / "tests" / "data" / "cube.ply", out / "ply");
        lcts::scenes::write_room({1, 2}, out / "ply-room.obj");
        const lcts::Scene room = lcts::load_scene(out / "ply-room.obj");
        for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"})
            write(out / "ply" / (std::string("room-") + format + ".ply"),
                  to_ply(room, format));
        fs::remove(out / "ply-room.obj");
        fs::remove(out / "ply-room.mtl");

        // The command line: each subcommand with typical options.
        const std::pair<const char*, std::string> lines[] = {
            {"solve", argument_lines({"solve", "scenes/cornell-box.obj", "-o", "out.vtp",
                                      "--stats", "out.json", "--visibility", "hlcts",
                                      "--eps", "1e-3", "--max-memory", "512M", "-q"})},
            {"render", argument_lines({"render", "out.vtp", "--resolution", "64"})},
            {"info", argument_lines({"info", "scenes/cornell-box.obj"})},
            {"spd", argument_lines({"spd", "balls", "--size", "2", "-o", "b.nff"})},
            {"scene", argument_lines({"scene", "room", "--boxes", "8"})},
            {"viewfactors", argument_lines({"viewfactors", "--help"})},
            {"exchange", argument_lines({"exchange", "--help"})},
            {"version", argument_lines({"--version"})}};
        for (const auto& [name, text] : lines) write(out / "cli" / name, text);

        // The viewer's readers: a valid solution and a valid links file.
        write(out / "vtp" / "solution", vtp_seed(false));
        write(out / "vtp" / "links", vtp_seed(true));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}

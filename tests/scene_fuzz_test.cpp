// Every loader, fed truncated and randomly mutated versions of real files,
// either returns a consistent scene with finite geometry or throws
// lcts::InputError — no other exception, no crash (run under ASan/UBSan too).

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "lcts/scene/load.h"
#include "test_util.h"

namespace lcts {
namespace {

namespace fs = std::filesystem;

enum class Format { Nff, Obj, Mtl, Ply };

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A binary little-endian PLY: a square pyramid (one quad, four triangles).
std::string binary_pyramid_ply() {
    std::string out =
        "ply\nformat binary_little_endian 1.0\ncomment fuzz input\nelement vertex 5\n"
        "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
        "element face 5\nproperty list uchar int vertex_indices\nend_header\n";
    const float verts[5][3] = {
        {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, 1}};
    const std::vector<std::vector<int>> faces = {
        {0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
    for (const auto& v : verts) {
        out.append(reinterpret_cast<const char*>(v), sizeof v);
        out.push_back(char(200));
    }
    for (const auto& f : faces) {
        out.push_back(static_cast<char>(f.size()));
        for (int i : f) out.append(reinterpret_cast<const char*>(&i), 4);
    }
    return out;
}

// Loads `bytes` with `options`; returns an empty string when the outcome is
// allowed (a consistent scene or InputError), else a description of what went
// wrong.
std::string check_load_with(Format format, const std::string& bytes,
                            const LoadOptions& options) {
    std::istringstream in(bytes);
    try {
        if (format == Format::Mtl) {
            const std::vector<Material> mats = load_mtl(in, "fuzz.mtl");
            for (const Material& m : mats)
                if (!m.reflectance.allFinite() || !m.emission.allFinite())
                    return "non-finite material accepted";
            return "";
        }
        Scene s;
        switch (format) {
            case Format::Nff:
                s = load_nff(in, "fuzz.nff", options);
                break;
            case Format::Obj:
                s = load_obj(in, "fuzz.obj", test::source_dir() / "scenes", options);
                break;
            case Format::Ply:
                s = load_ply(in, "fuzz.ply", options);
                break;
            case Format::Mtl:
                break;
        }
        if (s.prim_material.size() != s.primitive_count() ||
            s.prim_line.size() != s.primitive_count())
            return "inconsistent scene";
        for (std::uint32_t p = 0; p < s.primitive_count(); ++p) {
            if (s.prim_material[p] >= s.materials.size()) return "bad material index";
            if (!s.geometry.bounds(p).finite()) return "non-finite primitive accepted";
        }
        return "";
    } catch (const InputError&) {
        return "";
    } catch (const std::exception& e) {
        return std::string("unexpected exception: ") + e.what();
    } catch (...) {
        return "unexpected non-standard exception";
    }
}

// check_load_with, strict and then tolerant; the first fault found.
std::string check_load(Format format, const std::string& bytes) {
    for (const bool repair : {false, true}) {
        const std::string fault = check_load_with(format, bytes, LoadOptions{repair});
        if (!fault.empty()) return (repair ? "tolerant: " : "strict: ") + fault;
    }
    return "";
}

// One random edit: overwrite, insert or delete a byte, or duplicate a chunk.
void mutate(std::string& s, std::mt19937& rng) {
    static const char kInteresting[] = {'\0', '\n', ' ', '#', '-',    '+',
                                        '.',  'e',  '/', '0', '9',    'n',
                                        'i',  'f',  'p', 'v', '\xff', '\x80'};
    auto pick = [&](std::size_t n) {
        return std::uniform_int_distribution<std::size_t>(0, n)(rng);
    };
    if (s.empty()) {
        s.push_back(kInteresting[pick(sizeof kInteresting - 1)]);
        return;
    }
    const std::size_t pos = pick(s.size() - 1);
    const char byte = pick(1) ? static_cast<char>(pick(255))
                              : kInteresting[pick(sizeof kInteresting - 1)];
    switch (pick(3)) {
        case 0:
            s[pos] = byte;
            break;
        case 1:
            s.insert(s.begin() + static_cast<std::ptrdiff_t>(pos), byte);
            break;
        case 2:
            s.erase(pos, 1);
            break;
        default: {
            const std::size_t len = std::min<std::size_t>(pick(64), s.size() - pos);
            s.insert(pick(s.size()), s.substr(pos, len));
            break;
        }
    }
}

struct FuzzInput {
    const char* label;
    Format format;
    std::string bytes;
};

std::vector<FuzzInput> inputs() {
    const fs::path src = test::source_dir();
    return {
        {"cornell-box.obj", Format::Obj, read_file(src / "scenes" / "cornell-box.obj")},
        {"cornell-box.mtl", Format::Mtl, read_file(src / "scenes" / "cornell-box.mtl")},
        {"small.nff", Format::Nff, read_file(src / "tests" / "data" / "small.nff")},
        {"cube.ply", Format::Ply, read_file(src / "tests" / "data" / "cube.ply")},
        {"pyramid binary ply", Format::Ply, binary_pyramid_ply()},
    };
}

TEST(SceneFuzz, OriginalsLoad) {
    for (const FuzzInput& in : inputs()) {
        ASSERT_FALSE(in.bytes.empty()) << in.label;
        std::istringstream stream(in.bytes);
        // The unmodified inputs are valid: they must load without error.
        EXPECT_NO_THROW({
            switch (in.format) {
                case Format::Nff:
                    load_nff(stream, in.label);
                    break;
                case Format::Obj:
                    load_obj(stream, in.label, test::source_dir() / "scenes");
                    break;
                case Format::Mtl:
                    load_mtl(stream, in.label);
                    break;
                case Format::Ply:
                    load_ply(stream, in.label);
                    break;
            }
        }) << in.label;
    }
}

TEST(SceneFuzz, TruncatedAtEveryOffset) {
    for (const FuzzInput& in : inputs()) {
        for (std::size_t n = 0; n < in.bytes.size(); ++n) {
            const std::string result = check_load(in.format, in.bytes.substr(0, n));
            if (!result.empty()) {
                ADD_FAILURE() << in.label << " truncated to " << n
                              << " bytes: " << result;
                break;
            }
        }
    }
}

TEST(SceneFuzz, RandomMutations) {
    constexpr unsigned kCases = 2000;
    for (const FuzzInput& in : inputs()) {
        int failures = 0;
        for (unsigned seed = 1; seed <= kCases && failures < 5; ++seed) {
            std::mt19937 rng(seed);
            std::string bytes = in.bytes;
            const int edits = std::uniform_int_distribution<int>(1, 6)(rng);
            for (int e = 0; e < edits; ++e) mutate(bytes, rng);
            const std::string result = check_load(in.format, bytes);
            if (!result.empty()) {
                ADD_FAILURE() << in.label << " mutated with seed " << seed << ": "
                              << result;
                ++failures;
            }
        }
    }
}

// Inputs the libFuzzer targets once failed on (tests/fuzz/regressions/FORMAT/),
// so that the normal and sanitizer builds replay them too.
TEST(SceneFuzz, FuzzerRegressionInputs) {
    const fs::path root = test::source_dir() / "tests" / "fuzz" / "regressions";
    int inputs = 0;
    for (const auto& [dir, format] :
         {std::pair{"obj", Format::Obj}, std::pair{"mtl", Format::Mtl},
          std::pair{"nff", Format::Nff}, std::pair{"ply", Format::Ply}}) {
        if (!fs::is_directory(root / dir)) continue;
        for (const auto& entry : fs::directory_iterator(root / dir)) {
            ++inputs;
            EXPECT_EQ(check_load(format, read_file(entry.path())), "")
                << entry.path().string();
        }
    }
    EXPECT_GT(inputs, 0) << "no regression inputs under " << root.string();
}

}  // namespace
}  // namespace lcts

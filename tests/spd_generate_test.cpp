// The SPD generators against the published reference files (../shared/data/spd)
// and against the closed-form primitive counts at other sizes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "scenes/spd/spd.h"
#include "test_util.h"

namespace {

using lcts::spd::SpdScene;

// One NFF primitive: its keyword and its numbers (for p / pp: the vertex
// rows, `row` numbers each).
struct Prim {
    std::string kind;
    int row = 0;
    std::vector<double> v;
};

struct Nff {
    std::map<std::string, std::vector<double>> view;  // from, at, up, angle, hither
    std::vector<double> background;
    int lights = 0;
    int materials = 0;
    std::vector<Prim> prims;
};

// A token reader for the NFF subset the generators write.
Nff parse_nff(std::istream& in) {
    Nff nff;
    std::string t;
    auto nums = [&](int n) {
        std::vector<double> v(n);
        for (double& x : v) in >> x;
        return v;
    };
    while (in >> t) {
        if (t == "v" || t == "resolution") {
            if (t == "resolution") nums(2);
        } else if (t == "from" || t == "at" || t == "up") {
            nff.view[t] = nums(3);
        } else if (t == "angle" || t == "hither") {
            nff.view[t] = nums(1);
        } else if (t == "b") {
            nff.background = nums(3);
        } else if (t == "l") {
            nums(3);
            ++nff.lights;
        } else if (t == "f") {
            nums(8);
            ++nff.materials;
        } else if (t == "s") {
            nff.prims.push_back({"s", 4, nums(4)});
        } else if (t == "c") {
            nff.prims.push_back({"c", 8, nums(8)});
        } else if (t == "p" || t == "pp") {
            int n = 0;
            in >> n;
            const int row = t == "p" ? 3 : 6;
            nff.prims.push_back({t, row, nums(n * row)});
        } else {
            ADD_FAILURE() << "unexpected NFF token '" << t << "'";
            break;
        }
    }
    return nff;
}

Nff generate(SpdScene scene, int size) {
    std::stringstream out;
    lcts::spd::write_spd(scene, size, out);
    return parse_nff(out);
}

Nff load_reference(SpdScene scene) {
    std::ifstream in(lcts::test::shared_dir() / "data" / "spd" /
                     (std::string(lcts::spd::spd_name(scene)) + ".nff"));
    EXPECT_TRUE(in) << "cannot open reference for " << lcts::spd::spd_name(scene);
    return parse_nff(in);
}

// Numbers printed with "%g" carry 6 significant digits: compare with 1e-5,
// relative above magnitude 1.
double deviation(double a, double b) {
    return std::abs(a - b) / std::max(1.0, std::max(std::abs(a), std::abs(b)));
}

// The largest deviation between a and b, with b's vertex cycle rotated by
// `shift` rows.
double prim_deviation(const Prim& a, const Prim& b, int shift) {
    const int rows = static_cast<int>(a.v.size()) / a.row;
    double worst = 0;
    for (int r = 0; r < rows; ++r) {
        const int rb = (r + shift) % rows;
        for (int k = 0; k < a.row; ++k)
            worst = std::max(worst, deviation(a.v[r * a.row + k], b.v[rb * a.row + k]));
    }
    return worst;
}

// Best deviation over rotations of a polygon's vertex cycle.
double best_deviation(const Prim& a, const Prim& b) {
    if (a.kind != b.kind || a.v.size() != b.v.size()) return INFINITY;
    const bool cyclic = a.kind == "p" || a.kind == "pp";
    const int rows = cyclic ? static_cast<int>(a.v.size()) / a.row : 1;
    double best = INFINITY;
    for (int s = 0; s < rows && best > 1e-5; ++s)
        best = std::min(best, prim_deviation(a, b, s));
    return best;
}

struct MatchResult {
    int unmatched_generated = 0;
    int unmatched_reference = 0;
    double max_deviation = 0;  // over matched pairs
};

// Multiset comparison: every reference primitive must be matched by a distinct
// generated primitive within 1e-5. Candidates are found through a hash on the
// rounded centroid (the 27 neighbouring cells, so rounding never hides a match).
MatchResult match_prims(const std::vector<Prim>& gen, const std::vector<Prim>& ref) {
    constexpr double kCell = 1e-2;
    auto centroid_cell = [&](const Prim& p) {
        const int rows = static_cast<int>(p.v.size()) / p.row;
        std::array<double, 3> c{0, 0, 0};
        for (int r = 0; r < rows; ++r)
            for (int k = 0; k < 3; ++k) c[k] += p.v[r * p.row + k] / rows;
        return std::array<long, 3>{std::lround(c[0] / kCell), std::lround(c[1] / kCell),
                                   std::lround(c[2] / kCell)};
    };
    auto key = [](const std::array<long, 3>& c) {
        return (c[0] * 73856093L) ^ (c[1] * 19349663L) ^ (c[2] * 83492791L);
    };
    std::unordered_multimap<long, int> grid;
    for (int i = 0; i < static_cast<int>(gen.size()); ++i)
        grid.emplace(key(centroid_cell(gen[i])), i);
    std::vector<bool> used(gen.size(), false);
    MatchResult result;
    for (const Prim& r : ref) {
        const auto c = centroid_cell(r);
        int found = -1;
        double found_dev = INFINITY;
        for (long dx = -1; dx <= 1 && found < 0; ++dx)
            for (long dy = -1; dy <= 1 && found < 0; ++dy)
                for (long dz = -1; dz <= 1 && found < 0; ++dz) {
                    const auto range =
                        grid.equal_range(key({c[0] + dx, c[1] + dy, c[2] + dz}));
                    for (auto it = range.first; it != range.second; ++it) {
                        if (used[it->second]) continue;
                        const double d = best_deviation(gen[it->second], r);
                        if (d <= 1e-5) {
                            found = it->second;
                            found_dev = d;
                            break;
                        }
                    }
                }
        if (found < 0) {
            ++result.unmatched_reference;
        } else {
            used[found] = true;
            result.max_deviation = std::max(result.max_deviation, found_dev);
        }
    }
    result.unmatched_generated =
        static_cast<int>(std::count(used.begin(), used.end(), false));
    return result;
}

std::map<std::string, int> kind_counts(const Nff& nff) {
    std::map<std::string, int> counts;
    for (const Prim& p : nff.prims) ++counts[p.kind];
    return counts;
}

void expect_same_view(const Nff& gen, const Nff& ref) {
    for (const auto& [name, values] : ref.view) {
        ASSERT_EQ(gen.view.count(name), 1u) << name;
        for (std::size_t k = 0; k < values.size(); ++k)
            EXPECT_LE(deviation(gen.view.at(name)[k], values[k]), 1e-5) << name;
    }
    ASSERT_EQ(gen.background.size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(gen.background[k], ref.background[k]);
    EXPECT_EQ(gen.lights, ref.lights);
}

class SpdReference : public testing::TestWithParam<SpdScene> {};

TEST_P(SpdReference, SamePrimitivesAsPublishedFile) {
    LCTS_REQUIRE_SHARED();
    const SpdScene scene = GetParam();
    const Nff ref = load_reference(scene);
    const Nff gen = generate(scene, lcts::spd::default_size(scene));
    expect_same_view(gen, ref);
    EXPECT_EQ(kind_counts(gen), kind_counts(ref));
    const MatchResult m = match_prims(gen.prims, ref.prims);
    EXPECT_EQ(m.unmatched_reference, 0) << lcts::spd::spd_name(scene);
    EXPECT_EQ(m.unmatched_generated, 0) << lcts::spd::spd_name(scene);
    EXPECT_LE(m.max_deviation, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(AllScenes, SpdReference,
                         testing::ValuesIn(lcts::spd::kAllSpdScenes),
                         [](const testing::TestParamInfo<SpdScene>& info) {
                             return std::string(lcts::spd::spd_name(info.param));
                         });

long ipow(long b, int e) {
    long r = 1;
    while (e-- > 0) r *= b;
    return r;
}

// Closed-form counts per scene and size: {spheres, polygons, patches, cones}.
std::array<long, 4> expected_counts(SpdScene scene, int sf) {
    switch (scene) {
        case SpdScene::Balls: {
            long s = 0;
            for (int i = 0; i <= sf; ++i) s += ipow(9, i);
            return {s, 1, 0, 0};
        }
        case SpdScene::Gears:
            return {0, 146 * ipow(sf, 3) + 1, 0, 0};
        case SpdScene::Lattice:
            return {ipow(sf + 1, 3), 0, 0, 3L * sf * (sf + 1) * (sf + 1)};
        case SpdScene::Mount:
            return {4, 2 * ipow(4, sf), 0, 0};
        case SpdScene::Rings: {
            long groups = 0;
            for (int k = 1; k <= sf; ++k) groups += static_cast<long>(k) * k;
            return {30 * groups, 1, 0, 30 * groups};
        }
        case SpdScene::Teapot:
            return {0, 144, 64L * sf * sf - 8L * sf, 0};
        case SpdScene::Tetra:
            return {0, ipow(4, sf), 0, 0};
        case SpdScene::Tree:
            return {ipow(2, sf + 1) - 1, 1, 0, ipow(2, sf + 1) - 1};
    }
    return {};
}

TEST(SpdCounts, MatchClosedFormsAtOtherSizes) {
    for (const SpdScene scene : lcts::spd::kAllSpdScenes) {
        for (int sf = lcts::spd::min_size(scene); sf <= lcts::spd::min_size(scene) + 2;
             ++sf) {
            const auto counts = kind_counts(generate(scene, sf));
            auto get = [&](const char* k) {
                const auto it = counts.find(k);
                return it == counts.end() ? 0L : static_cast<long>(it->second);
            };
            const std::array<long, 4> got = {get("s"), get("p"), get("pp"), get("c")};
            EXPECT_EQ(got, expected_counts(scene, sf))
                << lcts::spd::spd_name(scene) << " size " << sf;
        }
    }
}

TEST(SpdCounts, DefaultSizesGiveTable1) {
    for (const SpdScene scene : lcts::spd::kAllSpdScenes) {
        const auto e = expected_counts(scene, lcts::spd::default_size(scene));
        const long total = e[0] + e[1] + e[2] + e[3];
        const std::map<SpdScene, long> table1 = {
            {SpdScene::Balls, 7382}, {SpdScene::Gears, 9345}, {SpdScene::Lattice, 8281},
            {SpdScene::Mount, 8196}, {SpdScene::Rings, 8401}, {SpdScene::Teapot, 9264},
            {SpdScene::Tetra, 4096}, {SpdScene::Tree, 8191}};
        EXPECT_EQ(total, table1.at(scene)) << lcts::spd::spd_name(scene);
    }
}

TEST(SpdGenerate, Deterministic) {
    for (const SpdScene scene : lcts::spd::kAllSpdScenes) {
        std::stringstream a, b;
        const int sf = lcts::spd::min_size(scene) + 1;
        lcts::spd::write_spd(scene, sf, a);
        lcts::spd::write_spd(scene, sf, b);
        EXPECT_EQ(a.str(), b.str()) << lcts::spd::spd_name(scene);
        EXPECT_FALSE(a.str().empty());
    }
}

TEST(SpdGenerate, NamesRoundTripAndSizesAreChecked) {
    for (const SpdScene scene : lcts::spd::kAllSpdScenes) {
        EXPECT_EQ(lcts::spd::spd_from_name(lcts::spd::spd_name(scene)), scene);
        std::stringstream out;
        EXPECT_THROW(lcts::spd::write_spd(scene, lcts::spd::min_size(scene) - 1, out),
                     std::invalid_argument);
        EXPECT_THROW(lcts::spd::write_spd(scene, lcts::spd::max_size(scene) + 1, out),
                     std::invalid_argument);
    }
    EXPECT_FALSE(lcts::spd::spd_from_name("Balls"));
    EXPECT_FALSE(lcts::spd::spd_from_name("fluid"));
    EXPECT_FALSE(lcts::spd::spd_from_name(""));
}

// Teapot normals are unit length and the checkerboard is 12 x 12.
TEST(SpdGenerate, TeapotNormalsAreUnit) {
    const Nff gen = generate(SpdScene::Teapot, 4);
    for (const Prim& p : gen.prims) {
        if (p.kind != "pp") continue;
        for (int r = 0; r < 3; ++r) {
            const double* n = &p.v[6 * r + 3];
            ASSERT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-5);
        }
    }
}

}  // namespace

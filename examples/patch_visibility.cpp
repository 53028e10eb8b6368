// Asks a liblcts visibility oracle how much of one patch sees another.
//
//   example_patch_visibility SCENE MATERIAL_A MATERIAL_B [METHOD] [SAMPLES]
//
// Loads SCENE (.obj/.nff/.ply), builds the kd-tree, takes the first convex
// polygon of each named material as a patch and prints the visibility between
// them: the unblocked share of the form factor over SAMPLES segments (METHOD:
// kd, rope, shaft, hlcts or embree).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/load.h"
#include "lcts/visibility/oracle.h"

namespace {

// The first polygon or triangle primitive whose material is `name`.
std::uint32_t find_patch(const lcts::Scene& scene, const std::string& name) {
    for (std::uint32_t p = 0; p < scene.primitive_count(); ++p) {
        const lcts::PrimType type = scene.geometry.type(p);
        if (scene.material_of(p).name == name &&
            (type == lcts::PrimType::Polygon || type == lcts::PrimType::Triangle))
            return p;
    }
    throw std::runtime_error("no polygon with material '" + name + "'");
}

std::vector<lcts::Vec3> corners(const lcts::Geometry& g, std::uint32_t p) {
    if (g.type(p) == lcts::PrimType::Triangle) {
        const lcts::Triangle& t = g.triangle(p);
        return {t.v0, lcts::Vec3(t.v0 + t.e1), lcts::Vec3(t.v0 + t.e2)};
    }
    const auto v = g.polygon_vertices(p);
    return {v.begin(), v.end()};
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4 || argc > 6) {
        std::fprintf(stderr, "usage: %s SCENE MATERIAL_A MATERIAL_B [METHOD] [SAMPLES]\n",
                     argv[0]);
        return 2;
    }
    try {
        const lcts::Scene scene = lcts::load_scene(argv[1]);
        const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
        const auto method = lcts::parse_method(argc > 4 ? argv[4] : "shaft");
        if (!method) {
            std::fprintf(stderr, "unknown method '%s'\n", argv[4]);
            return 2;
        }
        const int samples = argc > 5 ? std::atoi(argv[5]) : 256;
        if (samples < 1) {
            std::fprintf(stderr, "SAMPLES must be a positive integer\n");
            return 2;
        }
        const auto oracle = lcts::make_visibility_oracle(*method, scene.geometry, &tree);

        const std::uint32_t a = find_patch(scene, argv[2]),
                            b = find_patch(scene, argv[3]);
        const std::vector<lcts::Vec3> pa = corners(scene.geometry, a);
        const std::vector<lcts::Vec3> pb = corners(scene.geometry, b);
        lcts::VisibilityQuery query;
        query.receiver = {pa, a};
        query.source = {pb, b};
        query.samples = samples;
        query.seed = 1;
        lcts::OracleCounters counters;
        const lcts::VisibilityAnswer answer = oracle->query(query, counters);
        std::printf("visibility %s -> %s: %.6f (%s, %llu rays cast)\n", argv[2], argv[3],
                    answer.visibility, std::string(lcts::method_name(*method)).c_str(),
                    static_cast<unsigned long long>(counters.rays));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    }
    return 0;
}

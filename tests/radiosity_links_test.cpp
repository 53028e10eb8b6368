// The links file's oracle details: recorded only when asked for, changing no
// answer; top-level links carry exactly the cut or candidate list a fresh
// query builds; every recorded cell or candidate meets the link's shaft; and
// the file holds consistent ranges into in-range flat arrays.
#include <gtest/gtest.h>
#include <unistd.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "lcts/scene/load.h"
#include "lcts/visibility/hlcts_oracle.h"
#include "lcts/visibility/shaft_oracle.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/vtp_writer.h"
#include "radiosity_test_util.h"

namespace radiosity {
namespace {

namespace fs = std::filesystem;
using lcts::VisibilityMethod;

struct Cornell {
    lcts::Scene scene =
        lcts::load_scene(fs::path(LCTS_SOURCE_DIR) / "scenes" / "cornell-box.obj");
    lcts::KdTree tree{scene.geometry, lcts::KdBuildParams::standard()};

    Solution solve(VisibilityMethod method, bool details) const {
        SolverParams p;
        p.visibility = method;
        p.eps = 1e-3;  // coarse: a few thousand links, some still between patches
        p.min_area = 1e-3;
        p.keep_link_details = details;
        return radiosity::solve(scene, p, &tree);
    }
};

const Cornell& cornell() {
    static const Cornell c;
    return c;
}

// This process's scratch directory (each test removes it when done).
fs::path temp_dir() {
    const fs::path d = fs::temp_directory_path() /
                       ("radiosity_links_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

std::string vtp_bytes(const Solution& sol, const std::string& name) {
    const fs::path path = temp_dir() / name;
    write_vtp(path, cornell().scene, sol, build_leaf_mesh(sol));
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

lcts::LinkPolygon polygon(const Solution& sol, std::uint32_t element) {
    const Element& e = sol.elements[element];
    return {e.corners(), sol.patches[e.patch].prim};
}

lcts::Aabb link_box(const Solution& sol, std::uint32_t r, std::uint32_t s) {
    lcts::Aabb box;
    for (std::uint32_t id : {r, s})
        for (const lcts::Vec3& v : sol.elements[id].corners()) box.extend(v);
    return box;
}

bool overlap(const lcts::Aabb& a, const lcts::Aabb& b, float slack) {
    return (a.lo.array() <= b.hi.array() + slack).all() &&
           (b.lo.array() <= a.hi.array() + slack).all();
}

TEST(LinkDetails, KeptOnlyWhenAskedAndTheSolutionDoesNotChange) {
    const Solution kd = cornell().solve(VisibilityMethod::Kd, true);
    const std::string reference = vtp_bytes(kd, "kd.vtp");
    ASSERT_FALSE(reference.empty());
    for (const auto& l : kd.links)
        for (const Link& link : l) EXPECT_EQ(link.detail, nullptr) << "kd keeps none";
    for (VisibilityMethod m : {VisibilityMethod::Hlcts, VisibilityMethod::Shaft}) {
        const std::string name(lcts::method_name(m));
        SCOPED_TRACE(name);
        const Solution plain = cornell().solve(m, false);
        const Solution kept = cornell().solve(m, true);
        std::size_t with = 0, total = 0;
        for (const auto& l : plain.links)
            for (const Link& link : l) EXPECT_EQ(link.detail, nullptr);
        for (const auto& l : kept.links)
            for (const Link& link : l) {
                ++total;
                with += link.detail != nullptr;
                if (m == VisibilityMethod::Hlcts && link.detail) {
                    EXPECT_FALSE(link.detail->cells.empty()) << "a cut has an entry";
                }
            }
        EXPECT_EQ(with, total) << "every link has its details";
        EXPECT_GT(total, 100u);
        EXPECT_EQ(kept.stats.links, plain.stats.links);
        EXPECT_EQ(kept.stats.visibility.rays, plain.stats.visibility.rays);
        EXPECT_EQ(kept.stats.visibility.construction_steps,
                  plain.stats.visibility.construction_steps);
        EXPECT_TRUE(vtp_bytes(plain, name + "-plain.vtp") == reference)
            << "the solution differs from kd's";
        EXPECT_TRUE(vtp_bytes(kept, name + "-kept.vtp") == reference)
            << "keeping details changed the solution";
    }
    fs::remove_all(temp_dir());
}

// A link between two patches (root elements) has no parent link, so its cut
// is what HlctsOracle::build gives from scratch, and its candidates what
// ShaftOracle::candidates gives. Every other link's cells and candidates must
// at least meet the box of its two elements (a cut is made of the cells the
// shaft's boundary segments pass through; blockers meet the shaft).
TEST(LinkDetails, MatchAFreshQueryAndMeetTheShaft) {
    const Cornell& c = cornell();
    const float slack = 1e-3f * c.tree.bounds().extent().maxCoeff();
    {
        const Solution sol = c.solve(VisibilityMethod::Hlcts, true);
        const lcts::HlctsOracle oracle(c.tree);
        std::size_t top = 0;
        for (std::uint32_t r = 0; r < sol.links.size(); ++r)
            for (const Link& l : sol.links[r]) {
                ASSERT_NE(l.detail, nullptr);
                const lcts::Aabb box = link_box(sol, r, l.source);
                EXPECT_TRUE(l.detail->primitives.empty());
                for (const lcts::DetailCell& cell : l.detail->cells) {
                    ASSERT_LT(cell.node, c.tree.nodes().size());
                    ASSERT_LT(cell.last, c.tree.nodes().size());
                    EXPECT_TRUE(overlap(c.tree.cell(cell.node), box, slack))
                        << "link " << r << " <- " << l.source << ": node " << cell.node;
                    lcts::Aabb expected = c.tree.cell(cell.node);
                    if (cell.last != cell.node)
                        expected.extend(c.tree.leaf_cell(cell.last));
                    EXPECT_TRUE(cell.box.lo == expected.lo && cell.box.hi == expected.hi)
                        << "node " << cell.node << ": the box is not the kd cell";
                }
                if (r >= sol.patches.size() || l.source >= sol.patches.size()) continue;
                ++top;
                lcts::OracleCounters counters;
                const auto fresh = oracle.build(polygon(sol, r), polygon(sol, l.source),
                                                nullptr, counters);
                const auto entries = fresh->cut.entries();
                ASSERT_EQ(entries.size(), l.detail->cells.size())
                    << "link " << r << " <- " << l.source;
                for (std::size_t i = 0; i < entries.size(); ++i) {
                    EXPECT_EQ(entries[i].node, l.detail->cells[i].node) << "entry " << i;
                    EXPECT_EQ(entries[i].last, l.detail->cells[i].last) << "entry " << i;
                }
            }
        EXPECT_GT(top, 10u) << "too few links between patches to compare";
    }
    {
        const Solution sol = c.solve(VisibilityMethod::Shaft, true);
        const lcts::ShaftOracle oracle(c.tree, lcts::ShaftKind::Polygon);
        std::size_t top = 0, candidates = 0;
        for (std::uint32_t r = 0; r < sol.links.size(); ++r)
            for (const Link& l : sol.links[r]) {
                ASSERT_NE(l.detail, nullptr);
                const lcts::OracleDetail& d = *l.detail;
                EXPECT_TRUE(d.cells.empty());
                std::vector<std::uint32_t> ids;
                std::size_t blockers = 0;
                for (const lcts::DetailPrimitive& p : d.primitives) {
                    ids.push_back(p.prim);
                    if (p.role == lcts::DetailPrimitiveRole::Blocker) {
                        EXPECT_EQ(blockers, ids.size() - 1) << "blockers come first";
                        ++blockers;
                    }
                }
                candidates += ids.size();
                const lcts::Aabb box = link_box(sol, r, l.source);
                for (std::uint32_t p : ids) {
                    ASSERT_LT(p, c.scene.geometry.size());
                    EXPECT_TRUE(overlap(c.scene.geometry.bounds(p), box, slack))
                        << "link " << r << " <- " << l.source << ": primitive " << p;
                }
                if (r >= sol.patches.size() || l.source >= sol.patches.size()) continue;
                ++top;
                lcts::OracleCounters counters;
                const lcts::ShaftCandidates fresh =
                    oracle.candidates(polygon(sol, r), polygon(sol, l.source), counters);
                std::vector<std::uint32_t> expected = fresh.blockers;
                expected.insert(expected.end(), fresh.boundary.begin(),
                                fresh.boundary.end());
                EXPECT_EQ(ids, expected) << "link " << r << " <- " << l.source;
                EXPECT_EQ(blockers, fresh.blockers.size());
            }
        EXPECT_GT(top, 10u);
        EXPECT_GT(candidates, 0u) << "the blocks must be candidates of some links";
    }
}

vtkSmartPointer<vtkPolyData> read_vtp(const fs::path& path) {
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(path.string().c_str());
    reader->Update();
    return reader->GetOutput();
}

std::string method_of(vtkPolyData* data) {
    auto* a = vtkStringArray::SafeDownCast(
        data->GetFieldData()->GetAbstractArray("visibility_method"));
    return a && a->GetNumberOfValues() == 1 ? a->GetValue(0) : "";
}

// Ranges consecutive and inside the flat array, counts equal to the links'.
void expect_ranges(vtkPolyData* data, const Solution& sol, vtkIdType flat_size,
                   bool hlcts) {
    vtkDataArray* first = data->GetCellData()->GetArray("oracle_first");
    vtkDataArray* count = data->GetCellData()->GetArray("oracle_count");
    ASSERT_NE(first, nullptr);
    ASSERT_NE(count, nullptr);
    vtkIdType l = 0, next = 0;
    for (const auto& list : sol.links)
        for (const Link& link : list) {
            const auto f = static_cast<vtkIdType>(first->GetComponent(l, 0));
            const auto n = static_cast<vtkIdType>(count->GetComponent(l, 0));
            EXPECT_EQ(f, next) << "link " << l;
            EXPECT_EQ(static_cast<std::size_t>(n),
                      hlcts ? link.detail->cells.size() : link.detail->primitives.size())
                << "link " << l;
            next = f + n;
            ++l;
        }
    EXPECT_EQ(l, data->GetNumberOfCells());
    EXPECT_EQ(next, flat_size);
}

TEST(LinksFile, OracleArraysAreConsistent) {
    const Cornell& c = cornell();
    const lcts::Aabb scene_box = c.scene.geometry.bounds();
    {
        const Solution sol = c.solve(VisibilityMethod::Hlcts, true);
        const fs::path path = temp_dir() / "hlcts.links.vtp";
        write_links_vtp(path, sol);
        const auto data = read_vtp(path);
        ASSERT_EQ(data->GetNumberOfCells(), static_cast<vtkIdType>(sol.stats.links));
        EXPECT_EQ(method_of(data), "hlcts");
        vtkFieldData* fd = data->GetFieldData();
        vtkDataArray* cells = fd->GetArray("hlcts_cells");
        vtkDataArray* nodes = fd->GetArray("hlcts_node");
        vtkDataArray* kinds = fd->GetArray("hlcts_kind");
        ASSERT_NE(cells, nullptr);
        ASSERT_NE(nodes, nullptr);
        ASSERT_NE(kinds, nullptr);
        EXPECT_EQ(fd->GetArray("shaft_candidates"), nullptr);
        ASSERT_EQ(cells->GetNumberOfComponents(), 6);
        ASSERT_EQ(nodes->GetNumberOfTuples(), cells->GetNumberOfTuples());
        ASSERT_EQ(kinds->GetNumberOfTuples(), cells->GetNumberOfTuples());
        expect_ranges(data, sol, cells->GetNumberOfTuples(), true);
        int seen[3] = {0, 0, 0};
        for (vtkIdType i = 0; i < cells->GetNumberOfTuples(); ++i) {
            double b[6];
            cells->GetTuple(i, b);
            for (int k = 0; k < 3; ++k) {
                EXPECT_LE(b[k], b[3 + k]) << "cell " << i;
                EXPECT_GE(b[k], scene_box.lo[k]) << "cell " << i;
                EXPECT_LE(b[3 + k], scene_box.hi[k]) << "cell " << i;
            }
            const auto node = static_cast<std::uint32_t>(nodes->GetComponent(i, 0));
            ASSERT_LT(node, c.tree.nodes().size());
            const lcts::KdNode& kd = c.tree.node(node);
            const int kind = static_cast<int>(kinds->GetComponent(i, 0));
            EXPECT_EQ(kind, !kd.is_leaf() ? 0 : kd.leaf_count() > 0 ? 1 : 2);
            ++seen[std::clamp(kind, 0, 2)];
        }
        EXPECT_GT(seen[0], 0) << "no interior node in any cut";
        EXPECT_GT(seen[1], 0) << "no leaf with primitives in any cut";
    }
    {
        const Solution sol = c.solve(VisibilityMethod::Shaft, true);
        const fs::path path = temp_dir() / "shaft.links.vtp";
        write_links_vtp(path, sol);
        const auto data = read_vtp(path);
        EXPECT_EQ(method_of(data), "shaft");
        vtkFieldData* fd = data->GetFieldData();
        vtkDataArray* prims = fd->GetArray("shaft_candidates");
        vtkDataArray* boundary = fd->GetArray("shaft_boundary");
        ASSERT_NE(prims, nullptr);
        ASSERT_NE(boundary, nullptr);
        EXPECT_EQ(fd->GetArray("hlcts_cells"), nullptr);
        ASSERT_EQ(boundary->GetNumberOfTuples(), prims->GetNumberOfTuples());
        expect_ranges(data, sol, prims->GetNumberOfTuples(), false);
        for (vtkIdType i = 0; i < prims->GetNumberOfTuples(); ++i) {
            EXPECT_GE(prims->GetComponent(i, 0), 0.0);
            EXPECT_LT(prims->GetComponent(i, 0),
                      static_cast<double>(c.scene.geometry.size()));
        }
        // The solution names each leaf's primitive, for the viewer's highlight
        const fs::path vtp = temp_dir() / "shaft.vtp";
        write_vtp(vtp, c.scene, sol, build_leaf_mesh(sol));
        const auto mesh = read_vtp(vtp);
        vtkDataArray* prim = mesh->GetCellData()->GetArray("primitive_id");
        vtkDataArray* patch = mesh->GetCellData()->GetArray("patch_id");
        ASSERT_NE(prim, nullptr);
        ASSERT_NE(patch, nullptr);
        for (vtkIdType i = 0; i < mesh->GetNumberOfCells(); ++i)
            EXPECT_EQ(
                prim->GetComponent(i, 0),
                sol.patches[static_cast<std::size_t>(patch->GetComponent(i, 0))].prim);
    }
    {
        const Solution sol = c.solve(VisibilityMethod::Kd, true);
        const fs::path path = temp_dir() / "kd.links.vtp";
        write_links_vtp(path, sol);
        const auto data = read_vtp(path);
        EXPECT_EQ(method_of(data), "kd");
        EXPECT_EQ(data->GetCellData()->GetArray("oracle_first"), nullptr);
        EXPECT_EQ(data->GetFieldData()->GetArray("hlcts_cells"), nullptr);
        EXPECT_EQ(data->GetFieldData()->GetArray("shaft_candidates"), nullptr);
    }
    fs::remove_all(temp_dir());
}

// Field data `element_parent`: the solver's hierarchy, one entry per element.
TEST(LinksFile, ElementParentIsTheSolversHierarchy) {
    const Solution sol = cornell().solve(VisibilityMethod::Kd, false);
    const fs::path path = temp_dir() / "parents.links.vtp";
    write_links_vtp(path, sol);
    const auto data = read_vtp(path);
    vtkDataArray* parent = data->GetFieldData()->GetArray("element_parent");
    ASSERT_NE(parent, nullptr);
    ASSERT_EQ(parent->GetNumberOfComponents(), 1);
    ASSERT_EQ(parent->GetNumberOfTuples(), static_cast<vtkIdType>(sol.elements.size()));
    std::size_t roots = 0, interior_receivers = 0;
    for (std::size_t e = 0; e < sol.elements.size(); ++e) {
        const auto p = static_cast<std::int32_t>(parent->GetComponent(e, 0));
        EXPECT_EQ(p, sol.elements[e].parent) << "element " << e;
        roots += p < 0;
        if (!sol.elements[e].leaf() && !sol.links[e].empty()) ++interior_receivers;
    }
    EXPECT_EQ(roots, sol.patches.size()) << "one root per patch";
    EXPECT_GT(interior_receivers, 0u) << "no interior element receives links";
    fs::remove_all(temp_dir());
}

}  // namespace
}  // namespace radiosity

#include "radiosity/output.h"

#include <tbb/parallel_for.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <unordered_map>

#include "lcts/traverse/traverse.h"
#include "lcts/util/atomic_file.h"
#include "lcts/visibility/oracle.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using lcts::Vec3d;

std::uint64_t param_key(std::uint32_t u, std::uint32_t v) {
    return (static_cast<std::uint64_t>(u) << 32) | v;
}

// T-vertex resolution along the edge a–b of a leaf: every pool vertex at a
// dyadic midpoint of the edge takes the linear interpolation of the ends.
void resolve_edge(std::uint32_t ua, std::uint32_t va, std::uint32_t ub, std::uint32_t vb,
                  const std::unordered_map<std::uint64_t, std::uint32_t>& index,
                  std::vector<Vec3>& value, std::uint32_t ia, std::uint32_t ib) {
    if (((ua + ub) & 1u) != 0 || ((va + vb) & 1u) != 0) return;
    const std::uint32_t um = (ua + ub) / 2, vm = (va + vb) / 2;
    const auto it = index.find(param_key(um, vm));
    if (it == index.end()) return;
    const std::uint32_t im = it->second;
    value[im] = 0.5f * (value[ia] + value[ib]);
    resolve_edge(ua, va, um, vm, index, value, ia, im);
    resolve_edge(um, vm, ub, vb, index, value, im, ib);
}

void write_polydata(const std::filesystem::path& path, vtkPolyData* data) {
    lcts::write_file_atomically(path, [&](const std::filesystem::path& tmp) {
        vtkNew<vtkXMLPolyDataWriter> writer;
        writer->SetFileName(tmp.string().c_str());
        writer->SetInputData(data);
        writer->SetDataModeToAppended();
        writer->SetCompressorTypeToZLib();
        if (writer->Write() != 1)
            throw std::runtime_error("cannot write VTK file " + path.string());
    });
}

vtkNew<vtkFloatArray> float_array(const char* name, int components, vtkIdType n) {
    vtkNew<vtkFloatArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(n);
    return a;
}

vtkNew<vtkIntArray> int_array(const char* name, vtkIdType n) {
    vtkNew<vtkIntArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(1);
    a->SetNumberOfTuples(n);
    return a;
}

// How far inside the convex polygon (about `normal`) the point lies: the
// smallest signed distance to an edge line (negative outside).
float inside_measure(std::span<const Vec3> poly, const Vec3& normal, const Vec3& x) {
    float m = lcts::kInfinity;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec3 e = poly[(i + 1) % poly.size()] - poly[i];
        const float len = e.norm();
        if (len <= 0.0f) continue;
        m = std::min(m, normal.dot(e.cross(x - poly[i])) / len);
    }
    return m;
}

// Barycentric interpolation of three vertex values at x in triangle (a, b, c);
// `quality` receives the smallest barycentric coordinate.
Vec3 interpolate(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& va,
                 const Vec3& vb, const Vec3& vc, const Vec3& x, float& quality) {
    const Vec3 n = (b - a).cross(c - a);
    const float d = n.squaredNorm();
    if (d <= 0.0f) {
        quality = -1.0f;
        return va;
    }
    float wb = n.dot((x - a).cross(c - a)) / d;
    float wc = n.dot((b - a).cross(x - a)) / d;
    float wa = 1.0f - wb - wc;
    quality = std::min({wa, wb, wc});
    wa = std::max(wa, 0.0f);
    wb = std::max(wb, 0.0f);
    wc = std::max(wc, 0.0f);
    const float s = wa + wb + wc;
    return (wa * va + wb * vb + wc * vc) / s;
}

vtkNew<vtkUnsignedCharArray> byte_array(const char* name, vtkIdType n) {
    vtkNew<vtkUnsignedCharArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(n);
    return a;
}

// The links' details (Link::detail) as per-link ranges `oracle_first`,
// `oracle_count` into flat field-data arrays (see write_links_vtp); nothing
// when no link has details.
void add_link_details(vtkPolyData* data, const Solution& sol, const lcts::KdTree* tree) {
    std::size_t links = 0, with = 0, cut = 0, candidates = 0;
    for (const auto& list : sol.links)
        for (const Link& l : list) {
            ++links;
            if (!l.detail) continue;
            ++with;
            cut += l.detail->cut.size();
            candidates += l.detail->candidates.size();
        }
    if (with == 0) return;
    const bool hlcts = sol.visibility == lcts::VisibilityMethod::Hlcts;
    if (hlcts && tree == nullptr)
        throw std::invalid_argument("write_links_vtp: hlcts details need the kd-tree");
    vtkNew<vtkTypeInt64Array> first;
    first->SetName("oracle_first");
    first->SetNumberOfTuples(static_cast<vtkIdType>(links));
    auto count = int_array("oracle_count", static_cast<vtkIdType>(links));
    const auto n_cells = static_cast<vtkIdType>(cut);
    auto cells = float_array("hlcts_cells", 6, n_cells);
    vtkNew<vtkIntArray> nodes;
    nodes->SetName("hlcts_node");
    nodes->SetNumberOfComponents(2);
    nodes->SetNumberOfTuples(n_cells);
    auto kinds = byte_array("hlcts_kind", n_cells);
    auto prims = int_array("shaft_candidates", static_cast<vtkIdType>(candidates));
    auto boundary = byte_array("shaft_boundary", static_cast<vtkIdType>(candidates));
    vtkIdType link = 0, cell = 0, cand = 0;
    for (const auto& list : sol.links) {
        for (const Link& l : list) {
            const LinkDetail* d = l.detail.get();
            first->SetValue(link, hlcts ? cell : cand);
            count->SetValue(
                link, d ? static_cast<int>(d->cut.size() + d->candidates.size()) : 0);
            ++link;
            if (d == nullptr) continue;
            for (const auto& [node, last] : d->cut) {
                lcts::Aabb box = tree->cell(node);
                if (last != node) box.extend(tree->leaf_cell(last));
                for (int k = 0; k < 3; ++k) {
                    cells->SetComponent(cell, k, box.lo[k]);
                    cells->SetComponent(cell, 3 + k, box.hi[k]);
                }
                nodes->SetComponent(cell, 0, static_cast<double>(node));
                nodes->SetComponent(cell, 1, static_cast<double>(last));
                const lcts::KdNode& kd = tree->node(node);
                kinds->SetValue(cell, !kd.is_leaf() ? 0 : kd.leaf_count() > 0 ? 1 : 2);
                ++cell;
            }
            for (std::size_t i = 0; i < d->candidates.size(); ++i) {
                prims->SetValue(cand, static_cast<int>(d->candidates[i]));
                boundary->SetValue(cand, i < d->blockers ? 0 : 1);
                ++cand;
            }
        }
    }
    data->GetCellData()->AddArray(first);
    data->GetCellData()->AddArray(count);
    vtkFieldData* fd = data->GetFieldData();
    if (hlcts) {
        fd->AddArray(cells);
        fd->AddArray(nodes);
        fd->AddArray(kinds);
    } else {
        fd->AddArray(prims);
        fd->AddArray(boundary);
    }
}

}  // namespace

LeafMesh build_leaf_mesh(const Solution& sol) {
    LeafMesh m;
    m.leaves = sol.leaves();
    m.cell_of_element.assign(sol.elements.size(), -1);
    m.cells.resize(m.leaves.size());
    std::size_t begin = 0;
    std::vector<Vec3d> acc;
    std::vector<double> weight;
    while (begin < m.leaves.size()) {
        // One patch at a time: leaves() lists them patch by patch.
        const std::uint32_t patch = sol.elements[m.leaves[begin]].patch;
        std::size_t end = begin;
        while (end < m.leaves.size() && sol.elements[m.leaves[end]].patch == patch) ++end;
        const auto offset = static_cast<std::uint32_t>(m.points.size());
        std::unordered_map<std::uint64_t, std::uint32_t> index;
        for (std::size_t c = begin; c < end; ++c) {
            const std::uint32_t id = m.leaves[c];
            const Element& e = sol.elements[id];
            m.cell_of_element[id] = static_cast<std::int32_t>(c);
            for (int k = 0; k < e.count; ++k) {
                const auto [it, fresh] =
                    index.try_emplace(param_key(e.pu[k], e.pv[k]),
                                      static_cast<std::uint32_t>(m.points.size()));
                if (fresh) {
                    m.points.push_back(e.v[k]);
                    acc.emplace_back(Vec3d::Zero());
                    weight.push_back(0.0);
                }
                m.cells[c][k] = it->second;
                acc[it->second] += e.area * e.radiosity.cast<double>();
                weight[it->second] += e.area;
            }
        }
        for (std::size_t i = offset; i < m.points.size(); ++i)
            m.point_radiosity.push_back(
                (weight[i] > 0.0 ? Vec3d(acc[i] / weight[i]) : Vec3d::Zero())
                    .cast<float>());
        // T-vertices: coarsest leaves first (a vertex inside a level-L edge is
        // a corner of finer leaves only, so the edge ends are final).
        std::vector<std::uint32_t> order(end - begin);
        for (std::size_t i = 0; i < order.size(); ++i)
            order[i] = static_cast<std::uint32_t>(begin + i);
        std::stable_sort(
            order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
                return sol.elements[m.leaves[a]].level < sol.elements[m.leaves[b]].level;
            });
        std::unordered_map<std::uint64_t, std::uint32_t> local;
        for (const auto& [key, id] : index) local.emplace(key, id);
        for (std::uint32_t c : order) {
            const Element& e = sol.elements[m.leaves[c]];
            for (int k = 0; k < e.count; ++k) {
                const int k1 = (k + 1) % e.count;
                resolve_edge(e.pu[k], e.pv[k], e.pu[k1], e.pv[k1], local,
                             m.point_radiosity, m.cells[c][k], m.cells[c][k1]);
            }
        }
        begin = end;
    }
    return m;
}

void write_vtp(const std::filesystem::path& path, const Solution& sol,
               const LeafMesh& mesh, const std::optional<lcts::Camera>& camera) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.points.size()));
    auto prad = float_array("radiosity", 3, static_cast<vtkIdType>(mesh.points.size()));
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        const Vec3& p = mesh.points[i];
        points->SetPoint(static_cast<vtkIdType>(i), p.x(), p.y(), p.z());
        for (int c = 0; c < 3; ++c)
            prad->SetComponent(static_cast<vtkIdType>(i), c, mesh.point_radiosity[i][c]);
    }
    const auto n = static_cast<vtkIdType>(mesh.leaves.size());
    vtkNew<vtkCellArray> polys;
    auto rad = float_array("radiosity", 3, n);
    auto emi = float_array("emission", 3, n);
    auto rho = float_array("reflectance", 3, n);
    auto level = int_array("level", n);
    auto patch = int_array("patch_id", n);
    auto prim = int_array("primitive_id", n);
    auto elem = int_array("element_id", n);
    for (vtkIdType c = 0; c < n; ++c) {
        const std::uint32_t id = mesh.leaves[static_cast<std::size_t>(c)];
        const Element& e = sol.elements[id];
        const InputPatch& p = sol.patches[e.patch];
        vtkIdType ids[4];
        for (int k = 0; k < e.count; ++k)
            ids[k] = mesh.cells[static_cast<std::size_t>(c)][k];
        polys->InsertNextCell(e.count, ids);
        for (int k = 0; k < 3; ++k) {
            rad->SetComponent(c, k, e.radiosity[k]);
            emi->SetComponent(c, k, p.emission[k]);
            rho->SetComponent(c, k, p.reflectance[k]);
        }
        level->SetValue(c, e.level);
        patch->SetValue(c, static_cast<int>(e.patch));
        prim->SetValue(c, static_cast<int>(p.prim));
        elem->SetValue(c, static_cast<int>(id));
    }
    vtkNew<vtkPolyData> data;
    data->SetPoints(points);
    data->SetPolys(polys);
    data->GetCellData()->AddArray(rad);
    data->GetCellData()->AddArray(emi);
    data->GetCellData()->AddArray(rho);
    data->GetCellData()->AddArray(level);
    data->GetCellData()->AddArray(patch);
    data->GetCellData()->AddArray(prim);
    data->GetCellData()->AddArray(elem);
    data->GetPointData()->AddArray(prad);
    if (camera) {
        // Field data `camera`: from, at, up, full angle in degrees.
        auto cam = float_array("camera", 10, 1);
        for (int k = 0; k < 3; ++k) {
            cam->SetComponent(0, k, camera->from[k]);
            cam->SetComponent(0, 3 + k, camera->at[k]);
            cam->SetComponent(0, 6 + k, camera->up[k]);
        }
        cam->SetComponent(0, 9, camera->angle);
        data->GetFieldData()->AddArray(cam);
    }
    write_polydata(path, data);
}

void write_links_vtp(const std::filesystem::path& path, const Solution& sol,
                     const lcts::KdTree* tree) {
    std::size_t count = 0;
    for (const auto& l : sol.links) count += l.size();
    const auto n = static_cast<vtkIdType>(count);
    vtkNew<vtkPoints> points;
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(2 * n);
    vtkNew<vtkCellArray> lines;
    auto ff = float_array("form_factor", 1, n);
    auto vis = float_array("visibility", 1, n);
    auto src = int_array("source_element", n);
    auto rcv = int_array("receiver_element", n);
    // The two elements' corners (a triangle's fourth corner is NaN), so that a
    // viewer can draw the shaft of a link between interior elements too.
    auto src_poly = float_array("source_polygon", 12, n);
    auto rcv_poly = float_array("receiver_polygon", 12, n);
    auto set_polygon = [](vtkFloatArray* a, vtkIdType cell, const Element& e) {
        for (int k = 0; k < 4; ++k)
            for (int d = 0; d < 3; ++d)
                a->SetComponent(
                    cell, 3 * k + d,
                    k < e.count ? e.v[k][d] : std::numeric_limits<float>::quiet_NaN());
    };
    vtkIdType c = 0;
    for (std::size_t r = 0; r < sol.links.size(); ++r) {
        for (const Link& l : sol.links[r]) {
            const Vec3& a = sol.elements[l.source].centre;
            const Vec3& b = sol.elements[r].centre;
            points->SetPoint(2 * c, a.x(), a.y(), a.z());
            points->SetPoint(2 * c + 1, b.x(), b.y(), b.z());
            const vtkIdType ids[2] = {2 * c, 2 * c + 1};
            lines->InsertNextCell(2, ids);
            ff->SetValue(c, l.form_factor);
            vis->SetValue(c, l.visibility);
            src->SetValue(c, static_cast<int>(l.source));
            rcv->SetValue(c, static_cast<int>(r));
            set_polygon(src_poly, c, sol.elements[l.source]);
            set_polygon(rcv_poly, c, sol.elements[r]);
            ++c;
        }
    }
    vtkNew<vtkPolyData> data;
    data->SetPoints(points);
    data->SetLines(lines);
    data->GetCellData()->AddArray(ff);
    data->GetCellData()->AddArray(vis);
    data->GetCellData()->AddArray(src);
    data->GetCellData()->AddArray(rcv);
    data->GetCellData()->AddArray(src_poly);
    data->GetCellData()->AddArray(rcv_poly);
    vtkNew<vtkStringArray> method;
    method->SetName("visibility_method");
    method->InsertNextValue(std::string(lcts::method_name(sol.visibility)));
    data->GetFieldData()->AddArray(method);
    // The element hierarchy, so that a viewer can gather the links of a
    // leaf's ancestors: most of what a leaf receives arrives through them.
    auto parent =
        int_array("element_parent", static_cast<vtkIdType>(sol.elements.size()));
    for (std::size_t e = 0; e < sol.elements.size(); ++e)
        parent->SetValue(static_cast<vtkIdType>(e), sol.elements[e].parent);
    data->GetFieldData()->AddArray(parent);
    add_link_details(data, sol, tree);
    write_polydata(path, data);
}

lcts::Image render_solution(const lcts::Scene& scene, const Solution& sol,
                            const LeafMesh& mesh, const lcts::KdTree& tree,
                            int resolution) {
    lcts::Camera cam;
    if (scene.camera) {
        cam = *scene.camera;
    } else {
        const lcts::Aabb box = scene.geometry.bounds();
        const Vec3 c = box.center();
        const float diag = box.extent().norm();
        cam.at = c;
        cam.from = c - Vec3(0, 0, 1.6f * diag);
        cam.angle = 40.0f;
    }
    const int res = resolution > 0 ? resolution : cam.resolution;
    std::vector<std::vector<std::uint32_t>> prim_patches(scene.geometry.size());
    for (std::uint32_t p = 0; p < sol.patches.size(); ++p)
        prim_patches[sol.patches[p].prim].push_back(p);

    // Radiosity seen through sub-pixel (sx, sy) of a 2res × 2res grid; `lit`
    // tells whether it is a non-emitting patch (for the exposure).
    auto shade = [&](int sx, int sy, bool& lit) -> Vec3 {
        lit = false;
        const lcts::Ray ray = cam.primary_ray(sx, sy, 2 * res);
        lcts::TraversalCounters tc;
        const lcts::Hit hit = lcts::closest_hit(tree, ray, tc);
        if (!hit.valid()) return scene.background;
        const Vec3 x = ray.at(hit.t);
        const auto& candidates = prim_patches[hit.prim];
        if (candidates.empty()) return Vec3::Constant(0.02f);
        std::uint32_t best = candidates[0];
        float best_in = -lcts::kInfinity;
        for (std::uint32_t p : candidates) {
            const InputPatch& ip = sol.patches[p];
            const float in = inside_measure(std::span<const Vec3>(ip.v.data(), ip.count),
                                            ip.normal, x);
            if (in > best_in) {
                best_in = in;
                best = p;
            }
        }
        const Vec3& n = sol.patches[best].normal;
        std::uint32_t id = best;
        while (!sol.elements[id].leaf()) {
            const auto c0 = static_cast<std::uint32_t>(sol.elements[id].first_child);
            std::uint32_t pick = c0;
            float pick_in = -lcts::kInfinity;
            for (std::uint32_t c = c0; c < c0 + 4; ++c) {
                const float in = inside_measure(sol.elements[c].corners(), n, x);
                if (in > pick_in) {
                    pick_in = in;
                    pick = c;
                }
            }
            id = pick;
        }
        const Element& e = sol.elements[id];
        const auto& cell = mesh.cells[static_cast<std::size_t>(mesh.cell_of_element[id])];
        const auto& pr = mesh.point_radiosity;
        float q0 = 0.0f, q1 = -1.0f;
        Vec3 b = interpolate(e.v[0], e.v[1], e.v[2], pr[cell[0]], pr[cell[1]],
                             pr[cell[2]], x, q0);
        if (e.count == 4) {
            const Vec3 b1 = interpolate(e.v[0], e.v[2], e.v[3], pr[cell[0]], pr[cell[2]],
                                        pr[cell[3]], x, q1);
            if (q1 > q0) b = b1;
        }
        lit = sol.patches[best].emission.maxCoeff() <= 0.0f;
        return b;
    };

    lcts::Image img(res, res);
    std::vector<float> lum(static_cast<std::size_t>(res) * res, -1.0f);
    tbb::parallel_for(0, res, [&](int y) {
        for (int x = 0; x < res; ++x) {
            Vec3 sum = Vec3::Zero();
            float lsum = 0.0f;
            int lit_count = 0;
            for (int k = 0; k < 4; ++k) {
                bool lit = false;
                const Vec3 c = shade(2 * x + (k & 1), 2 * y + (k >> 1), lit);
                sum += c;
                if (lit) {
                    lsum += 0.2126f * c.x() + 0.7152f * c.y() + 0.0722f * c.z();
                    ++lit_count;
                }
            }
            img.at(x, y) = 0.25f * sum;
            if (lit_count > 0)
                lum[static_cast<std::size_t>(y) * res + x] = lsum / lit_count;
        }
    });
    std::vector<float> lit;
    for (float l : lum)
        if (l >= 0.0f) lit.push_back(l);
    float scale = 1.0f;
    if (!lit.empty()) {
        const std::size_t k = std::min(lit.size() - 1, lit.size() * 99 / 100);
        std::nth_element(lit.begin(), lit.begin() + static_cast<std::ptrdiff_t>(k),
                         lit.end());
        if (lit[k] > 0.0f) scale = 0.9f / lit[k];
    }
    for (Vec3& p : img.pixels) p *= scale;
    return img;
}

void write_png_atomically(const std::filesystem::path& path, const lcts::Image& image) {
    lcts::write_file_atomically(
        path, [&](const std::filesystem::path& tmp) { lcts::write_png(tmp, image); });
}

double peak_memory_mb() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    }
    return 0.0;
}

nlohmann::json stats_json(const lcts::Scene& scene, const Solution& sol,
                          const SolverParams& params, double seconds_output,
                          double seconds_total) {
    const SolveStats& st = sol.stats;
    nlohmann::json j;
    j["scene"] = scene.source;
    j["elements"] = st.leaves;
    j["elements_total"] = st.elements;
    j["links"] = st.links;
    j["links_per_element"] =
        st.leaves > 0 ? static_cast<double>(st.links) / static_cast<double>(st.leaves)
                      : 0.0;
    j["refinement_rounds"] = st.refinement_rounds;
    j["iterations"] = st.iterations;
    j["final_change"] = st.final_change;
    j["visibility_rays"] = st.visibility.rays;
    j["seconds"] = {{"setup", st.seconds_setup},
                    {"refine", st.seconds_refine},
                    {"visibility", st.seconds_visibility},
                    {"solve", st.seconds_solve},
                    {"output", seconds_output},
                    {"total", seconds_total}};
    j["visibility"] = {{"method", std::string(lcts::method_name(params.visibility))},
                       {"links", st.visibility.links},
                       {"rays", st.visibility.rays},
                       {"traversal_steps", st.visibility.traversal_steps},
                       {"intersections", st.visibility.intersections},
                       {"links_without_rays", st.visibility.links_without_rays},
                       {"boundary_rays", st.visibility.boundary_rays},
                       {"construction_steps", st.visibility.construction_steps},
                       {"state_entries", st.visibility.state_entries},
                       {"state_bytes", st.visibility.state_bytes}};
    j["energy"] = {
        {"emitted", st.emitted}, {"absorbed", st.absorbed}, {"escaped", st.escaped}};
    j["peak_memory_mb"] = peak_memory_mb();
    j["threads"] = st.threads;
    j["eps"] = params.eps;
    j["receiver_variation"] = params.receiver_variation;
    j["source_variation"] = params.source_variation;
    j["min_area"] = params.min_area;
    j["tolerance"] = params.tolerance;
    j["rays_per_link"] = params.rays;
    j["form_factor_points"] = params.ff_points;
    nlohmann::json patches = nlohmann::json::array();
    for (std::uint32_t p = 0; p < sol.patches.size(); ++p) {
        const InputPatch& ip = sol.patches[p];
        const Vec3& b = sol.elements[p].radiosity;
        patches.push_back({{"id", p},
                           {"primitive", ip.prim},
                           {"material", scene.materials[ip.material].name},
                           {"area", ip.area},
                           {"radiosity_avg", {b.x(), b.y(), b.z()}}});
    }
    j["patches"] = std::move(patches);
    return j;
}

}  // namespace radiosity

#pragma once
// The view-factor matrix between named surfaces: exact unoccluded exchange
// areas between convex pieces (polygon_form_factor.h) times a visibility term
// refined hierarchically through a visibility oracle until its error bound is
// below an absolute tolerance on F_ij; the reciprocity and closure report; and
// the enforcement of reciprocity or closure by least squares.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/util/enum_names.h"
#include "lcts/viewfactor/surfaces.h"
#include "lcts/visibility/oracle.h"

namespace lcts {

/// What is enforced on the computed matrix.
enum class Enforcement : std::uint8_t {
    None,         ///< the matrix as computed
    Reciprocity,  ///< A_i F_ij = A_j F_ji (exchange areas averaged)
    Closure,      ///< reciprocity and Σ_j F_ij = 1, F >= 0 (least squares)
};

/// The names of the enforcements on the command line and in reports.
inline constexpr NameTable<Enforcement, 3> kEnforcementNames{{
    {Enforcement::None, "none"},
    {Enforcement::Reciprocity, "reciprocity"},
    {Enforcement::Closure, "closure"},
}};

/// "none", "reciprocity", "closure".
std::string_view enforcement_name(Enforcement e);
/// The enforcement called `name`, or nullopt.
std::optional<Enforcement> parse_enforcement(std::string_view name);

struct ViewFactorParams {
    VisibilityMethod visibility = VisibilityMethod::Shaft;
    /// Target error bound on each F_ij (absolute) of the visibility term.
    double eps = 1e-4;
    /// Sample segments per oracle query (and points per exact-shadow pair),
    /// >= 1. 64: fewer, larger queries than the solver's 16 pay off here,
    /// where a partly visible pair needs thousands of samples whatever their
    /// split (docs/results/viewfactors.md).
    int rays = 64;
    int max_depth = 10;  ///< binary subdivisions of one piece pair, >= 0
};

/// Work counters of a computation.
struct ViewFactorStats {
    std::uint64_t piece_pairs = 0;  ///< pairs with a non-zero unoccluded exchange
    std::uint64_t leaf_links = 0;   ///< piece pairs after subdivision
    std::uint64_t rays = 0;         ///< visibility segments cast
    std::uint64_t decided_without_rays = 0;  ///< oracle queries decided exactly
    std::uint64_t queries = 0;               ///< oracle queries
    std::uint64_t pairs_above_eps = 0;       ///< surface pairs whose bound stayed > eps
    double seconds = 0.0;
};

/// The view-factor matrix. Exchange areas E_ij = A_i F_ij are stored
/// symmetric (the computation is symmetric: one visibility estimate per pair).
struct ViewFactorMatrix {
    std::vector<std::string> names;
    std::vector<double> area;
    std::vector<double> emissivity;
    /// F(i, j) row-major, n×n: the fraction of energy leaving i that reaches j.
    std::vector<double> F;
    /// Estimated error of F(i, j) from visibility (the root sum of squares of
    /// its pairs' standard errors, see compute_view_factors).
    std::vector<double> bound;
    ViewFactorStats stats;

    std::size_t size() const { return names.size(); }
    double& f(std::size_t i, std::size_t j) { return F[i * size() + j]; }
    double f(std::size_t i, std::size_t j) const { return F[i * size() + j]; }
};

/// Distributed computation (e.g. over MPI ranks, implemented by the caller):
/// every rank computes the unoccluded exchange areas, then the visibility of
/// its share of the piece rows, balanced by estimated cost (the number of
/// pairs with a non-zero exchange in each row, greedy largest first), and the
/// ranks' results are gathered so every rank assembles the same matrix, in
/// the same order as a single process: the result is bit-identical.
class RowExchange {
  public:
    virtual ~RowExchange() = default;
    virtual int rank() const = 0;  ///< this process, in [0, size())
    virtual int size() const = 0;  ///< number of processes, >= 1
    /// Every rank's `mine`, concatenated in rank order, on every rank.
    virtual std::vector<double> all_gather(const std::vector<double>& mine) const = 0;
};

/// Computes the view factors between the surfaces of `set` with occlusion by
/// every primitive of `geometry` (which must hold the pieces' primitives;
/// pieces are ignored as their own occluders by primitive id). `tree` is the
/// kd-tree over `geometry` for kd-based oracles (null: the kd oracle builds
/// its own, others throw std::invalid_argument).
///
/// Per pair of pieces (p, q), the exact unoccluded exchange area G_pq is
/// multiplied by the oracle's visibility V. With `tree`, a pair none of whose
/// polygon-shaft candidates reaches into the pair's convex hull (each
/// candidate clipped to it exactly; spheres, cones and concave polygons are
/// not clipped) is visible without a query. A pair the oracle decides without
/// rays has error 0. Otherwise the error is the standard error G·√(V(1−V)/m)
/// with m the effective sample size (Σw)²/Σw² of the segments' kernel
/// weights; when all segments agree, the pair is exact if they met no other
/// primitive (no intersection tests but OracleCounters::end_plane_tests),
/// else V(1−V) is taken from the Laplace
/// estimate (k+1)/(m+2) and the query repeated with 4× the segments. A pair
/// whose error exceeds its share of eps·min(A_i, A_j) (shares add in
/// quadrature to the whole; halved within one surface) is split in two (its
/// larger piece, across its longest extent), the halves' exact G recomputed,
/// the first half given half the squared budget and the second what the
/// first left (at least half), and so on until the errors fit or max_depth
/// is reached (counted in stats.pairs_above_eps); accepted leaves are
/// estimated again from fresh segments. A pair at max_depth over which the
/// kernel varies (its value between the centroids, times the areas, off G by
/// more than 2 %) and whose possible blockers (those candidates, clipped to
/// the hull) are at most four convex polygons is estimated from their exact
/// shadows instead (hidden_exchange, `rays` points of its smaller piece);
/// other pairs at max_depth from one query of 2 × `rays` segments. Blockers
/// no sample comes near can be missed, as with any sampled visibility.
/// Deterministic for a given input and parameters, whatever the thread count.
/// With `ranks` (not null), the work is shared as described at RowExchange
/// and every rank returns the whole matrix.
ViewFactorMatrix compute_view_factors(const SurfaceSet& set, const Geometry& geometry,
                                      const KdTree* tree, const ViewFactorParams& params,
                                      const RowExchange* ranks = nullptr);

/// Row sums, reciprocity errors and what enforcement changed.
struct ViewFactorReport {
    std::vector<double> row_sum_before, row_sum_after;
    /// Per surface: max_j |A_i F_ij − A_j F_ji| / max(A_i F_ij, A_j F_ji).
    std::vector<double> reciprocity_before, reciprocity_after;
    double max_row_sum_error_before = 0.0, max_row_sum_error_after = 0.0;
    double max_reciprocity_error_before = 0.0, max_reciprocity_error_after = 0.0;
    /// Bound on |row sum − 1| before enforcement from the visibility bounds.
    double max_row_sum_bound = 0.0;
    Enforcement enforce = Enforcement::None;
    /// Closure: surfaces whose row could not be closed (they see nothing).
    std::vector<std::size_t> unclosable;
};

/// Enforces `e` on `m` in place and reports before and after. Closure solves
///   min Σ_ij (E_ij − E⁰_ij)² / E⁰_ij  subject to  E = Eᵀ, Σ_j E_ij = A_i,
/// (E = A_i F_ij) whose solution is E_ij = E⁰_ij (1 + λ_i + λ_j) with λ from
/// a sparse symmetric system; entries that would turn negative are fixed at 0
/// and the system solved again, so F >= 0 and zeros stay zeros. Rows that see
/// nothing stay 0 (listed in `unclosable`).
ViewFactorReport enforce_view_factors(ViewFactorMatrix& m, Enforcement e);

}  // namespace lcts

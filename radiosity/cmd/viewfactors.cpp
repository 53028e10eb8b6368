// `radiosity viewfactors SCENE -o OUT.{csv,mtx,json,txt} [-o ...]
// [--surfaces object|group|material|polygon] [--visibility M] [--eps E]
// [--rays N] [--max-depth D] [--enforce none|reciprocity|closure]
// [--enclosure] [--threads N] [--quiet]`: the view-factor matrix between the
// named surfaces of a scene (.obj, .nff, .ply or View3D .vs3).
#include <cstdio>
#include <string>
#include <vector>

#include "lcts/util/threads.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/mpi_ranks.h"
#include "radiosity/cmd/viewfactor_common.h"

namespace radiosity::cmd {
namespace {

struct ViewFactorOptions {
    ViewFactorInput input;
    std::vector<std::string> outputs;
    bool quiet = false;
};

void run_viewfactors(const ViewFactorOptions& opt) {
    for (const std::string& out : opt.outputs)
        if (!lcts::format_for(out))
            throw CLI::ValidationError(
                "--output",
                "unknown format of '" + out + "' (.csv, .mtx, .json, .txt, .vf)");
    const ComputedViewFactors vf = compute_view_factors_for(opt.input);
    // Under MPI every rank holds the whole matrix; rank 0 writes it.
    if (mpi_rank() != 0) return;
    for (const std::string& out : opt.outputs)
        lcts::write_view_factors(out, vf.matrix, vf.report, vf.info);
    if (opt.quiet) return;
    if (const lcts::RowExchange* ranks = mpi_ranks())
        std::printf("rows shared over %d MPI ranks\n", ranks->size());
    const lcts::ViewFactorMatrix& m = vf.matrix;
    const lcts::ViewFactorReport& r = vf.report;
    std::printf(
        "%s: %zu surfaces, %llu piece pairs, %llu rays (%s), %.2f s\n"
        "row sums: max |sum - 1| %.3g before (estimated error %.3g), %.3g after "
        "(enforce %s)\n"
        "reciprocity: max error %.3g before, %.3g after\n",
        vf.info.scene.c_str(), m.size(),
        static_cast<unsigned long long>(m.stats.piece_pairs),
        static_cast<unsigned long long>(m.stats.rays), vf.info.visibility.c_str(),
        vf.info.seconds, r.max_row_sum_error_before, r.max_row_sum_bound,
        r.max_row_sum_error_after, std::string(lcts::enforcement_name(r.enforce)).c_str(),
        r.max_reciprocity_error_before, r.max_reciprocity_error_after);
    if (!r.unclosable.empty())
        std::printf("%zu surfaces see nothing (their rows stay 0)\n",
                    r.unclosable.size());
    if (m.stats.pairs_above_eps > 0)
        std::printf(
            "warning: %llu surface pairs kept an estimated error above eps %.3g "
            "(raise --max-depth)\n",
            static_cast<unsigned long long>(m.stats.pairs_above_eps), vf.info.eps);
    for (const std::string& out : opt.outputs) std::printf("wrote %s\n", out.c_str());
}

}  // namespace

void add_viewfactors_command(CLI::App& app) {
    auto opt = std::make_shared<ViewFactorOptions>();
    CLI::App* sub = app.add_subcommand(
        "viewfactors", "View factors between the named surfaces of a scene");
    add_view_factor_options(sub, opt->input);
    sub->add_option("-o,--output", opt->outputs,
                    "Output file(s): .csv (dense), .mtx (MatrixMarket), .json (with the "
                    "report), .txt or .vf (View3D text)")
        ->required();
    sub->add_flag("-q,--quiet", opt->quiet, "No summary on stdout");
    sub->callback([opt] {
        lcts::with_threads(opt->input.threads, [&] { run_viewfactors(*opt); });
    });
}

}  // namespace radiosity::cmd

#include "radiosity/cmd/suggest.h"

#include <algorithm>

namespace radiosity::cmd {
namespace {

// Optimal string alignment distance: insertions, deletions, substitutions
// and swaps of neighbouring letters, each 1.
std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::vector<std::size_t>> d(a.size() + 1,
                                            std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
        for (std::size_t j = 1; j <= b.size(); ++j) {
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1,
                                d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[a.size()][b.size()];
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        names.push_back(sub->get_name());
    return names;
}

// The options of `app` as written on a command line ("--eps", "-o").
std::vector<std::string> option_names(const CLI::App& app) {
    std::vector<std::string> names;
    for (const CLI::Option* o : app.get_options()) {
        for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
        for (const std::string& s : o->get_snames()) names.push_back("-" + s);
    }
    return names;
}

}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& names) {
    std::string best;
    std::size_t best_distance = std::max<std::size_t>(1, word.size() / 3) + 1;
    for (const std::string& n : names) {
        const std::size_t d = edit_distance(word, n);
        if (d < best_distance) {
            best_distance = d;
            best = n;
        }
    }
    return best;
}

std::string parse_error_message(const CLI::App& app, const std::vector<std::string>& args,
                                const CLI::ParseError& error) {
    // Walk the subcommands the line names; the first unknown word explains.
    const CLI::App* at = &app;
    for (const std::string& a : args) {
        if (a == "--") break;
        if (!a.empty() && a[0] == '-') {
            const std::string name = a.substr(0, a.find('='));
            const std::vector<std::string> known = option_names(*at);
            if (std::find(known.begin(), known.end(), name) != known.end()) continue;
            const std::string close = closest_name(name, known);
            if (!close.empty()) return error.what() + (" (did you mean " + close + "?)");
            continue;
        }
        const std::vector<std::string> subs = subcommand_names(*at);
        if (std::find(subs.begin(), subs.end(), a) != subs.end()) {
            at = at->get_subcommand(a);
            continue;
        }
        if (!subs.empty() && at->get_require_subcommand_min() > 0) {
            const std::string close = closest_name(a, subs);
            return "unknown command '" + a + "'" +
                   (close.empty() ? "" : " (did you mean '" + close + "'?)");
        }
    }
    return error.what();
}

}  // namespace radiosity::cmd

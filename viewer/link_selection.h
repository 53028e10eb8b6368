#pragma once
// Which links a picked element shows: its own (either end) and the links its
// ancestors receive. In hierarchical radiosity a link may attach anywhere in
// the element hierarchy, and what an interior element gathers is pushed down
// to its children (Hanrahan, Salzman & Aupperle 1991, §4), so most of the
// energy a leaf receives arrives through its ancestors' links. Plain C++
// without VTK so that it can be tested on its own.

#include <algorithm>
#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

namespace lcts::view {

/// Why `parent` (the parent element id of every element id, −1 for a root)
/// is not a forest: "" when it is, else one line naming the first bad
/// element — a parent outside [−1, parent.size()), or an element that is its
/// own ancestor (a cycle).
inline std::string hierarchy_problem(const std::vector<long long>& parent) {
    const auto n = static_cast<long long>(parent.size());
    for (long long e = 0; e < n; ++e)
        if (parent[e] < -1 || parent[e] >= n)
            return "element " + std::to_string(e) + " has parent " +
                   std::to_string(parent[e]) + ", not an element id below " +
                   std::to_string(n) + " or -1";
    // Walk up from every element; a walk that meets itself is a cycle
    enum : unsigned char { unseen, on_walk, done };
    std::vector<unsigned char> state(parent.size(), unseen);
    std::vector<long long> walk;
    for (long long e = 0; e < n; ++e) {
        walk.clear();
        long long a = e;
        while (a >= 0 && state[a] == unseen) {
            state[a] = on_walk;
            walk.push_back(a);
            a = parent[a];
        }
        if (a >= 0 && state[a] == on_walk)
            return "element " + std::to_string(a) + " is its own ancestor";
        for (const long long w : walk) state[w] = done;
    }
    return "";
}

/// The links shown for one element, as indices into the links file.
struct LinkSelection {
    /// Links with the element at either end, ascending.
    std::vector<std::size_t> own;
    /// One entry per ancestor, the parent first and the root last: the links
    /// that ancestor receives (ascending), without those already in `own`.
    /// The root is level 0, so entry k is at level ancestors.size() − 1 − k.
    std::vector<std::vector<std::size_t>> ancestors;
    /// False when the hierarchy is unknown (`ancestors` is then empty).
    bool hierarchy = false;

    std::size_t ancestor_links() const {
        std::size_t n = 0;
        for (const auto& a : ancestors) n += a.size();
        return n;
    }
};

/// The links of a links file indexed by element.
class LinkIndex {
  public:
    LinkIndex() = default;
    /// Link l goes from element source[l] to element receiver[l] (vectors of
    /// equal length). `parent` is the hierarchy (hierarchy_problem() empty),
    /// or empty when unknown.
    LinkIndex(const std::vector<long long>& source,
              const std::vector<long long>& receiver, std::vector<long long> parent)
        : m_parent(std::move(parent)) {
        for (std::size_t l = 0; l < source.size() && l < receiver.size(); ++l) {
            m_received[receiver[l]].push_back(l);
            if (source[l] != receiver[l]) m_sent[source[l]].push_back(l);
        }
    }

    bool has_hierarchy() const { return !m_parent.empty(); }

    /// The links of `element` and those its ancestors receive. An element
    /// outside the hierarchy has no ancestors.
    LinkSelection select(long long element) const {
        LinkSelection s;
        s.hierarchy = has_hierarchy();
        const std::vector<std::size_t>& in = links(m_received, element);
        const std::vector<std::size_t>& out = links(m_sent, element);
        s.own.resize(in.size() + out.size());
        std::merge(in.begin(), in.end(), out.begin(), out.end(), s.own.begin());
        if (element < 0 || element >= static_cast<long long>(m_parent.size())) return s;
        for (long long a = m_parent[element]; a >= 0; a = m_parent[a]) {
            std::vector<std::size_t> received;
            for (const std::size_t l : links(m_received, a))
                if (!std::binary_search(s.own.begin(), s.own.end(), l))
                    received.push_back(l);
            s.ancestors.push_back(std::move(received));
        }
        return s;
    }

  private:
    using Lists = std::unordered_map<long long, std::vector<std::size_t>>;
    static const std::vector<std::size_t>& links(const Lists& lists, long long element) {
        static const std::vector<std::size_t> none;
        const auto it = lists.find(element);
        return it == lists.end() ? none : it->second;
    }

    std::vector<long long> m_parent;
    Lists m_received, m_sent;
};

/// One line about a selection: with `with_ancestors`, e.g. "52 links: 9 own,
/// 43 from 4 ancestors (level 0: 20, 1: 15, 2: 8, 3: 0)"; otherwise the own
/// links and what the ancestors would add.
inline std::string describe(const LinkSelection& s, bool with_ancestors) {
    auto count = [](std::size_t n, const char* one, const char* many) {
        return std::to_string(n) + " " + (n == 1 ? one : many);
    };
    const std::size_t inherited = s.ancestor_links();
    if (!s.hierarchy)
        return count(s.own.size(), "own link", "own links") +
               " (no element_parent in the links file: ancestors' links unknown)";
    if (!with_ancestors)
        return count(s.own.size(), "own link", "own links") + " (l adds " +
               std::to_string(inherited) + " from " +
               count(s.ancestors.size(), "ancestor", "ancestors") + ")";
    std::string line = count(s.own.size() + inherited, "link", "links") + ": " +
                       std::to_string(s.own.size()) + " own, ";
    if (s.ancestors.empty()) return line + "no ancestors (a patch)";
    line += std::to_string(inherited) + " from " +
            count(s.ancestors.size(), "ancestor", "ancestors") + " (level ";
    for (std::size_t level = 0; level < s.ancestors.size(); ++level) {
        if (level > 0) line += ", ";
        line += std::to_string(level) + ": " +
                std::to_string(s.ancestors[s.ancestors.size() - 1 - level].size());
    }
    return line + ")";
}

}  // namespace lcts::view

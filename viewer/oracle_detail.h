#pragma once
// The visibility oracle's per-link details of a links file, drawn by kind
// (radiosity/file_schema.h): a file holds either cells — kd-tree boxes, each
// with a kind (interior node, leaf with primitives, empty) — or primitives —
// scene primitive ids, each with a role (blocker, boundary). Cells are drawn
// as wireframe boxes, primitives as translucent tints over their leaf
// elements, each entry coloured by its kind or role. Which oracle wrote the
// details does not matter; its name (field data `visibility_method`) only
// labels the status line.

#include <string>
#include <unordered_map>
#include <vector>

#include <vtkActor.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace lcts::view {

/// What a links file's details are.
enum class DetailKind { none, cells, primitives };

/// Draws one link's details at a time.
class OracleDetailView {
  public:
    /// `links` satisfies read_links() or is null (no details); `solution`
    /// (read_solution()) gives the elements of primitives through its
    /// `primitive_id`. Both are shared, not copied.
    OracleDetailView(vtkSmartPointer<vtkPolyData> links,
                     vtkSmartPointer<vtkPolyData> solution);

    DetailKind kind() const { return m_kind; }
    /// The actor drawing the details (hidden until show()); not pickable.
    vtkActor* actor() const { return m_actor; }

    /// Draws the details of link cell `link` (in range) and returns one
    /// status line about them, e.g. "hlcts: 7 cells (2 interior nodes,
    /// 3 leaves, 2 empty)" or "shaft: 5 primitives (4 blockers, 1
    /// boundary), 9 elements"; "" when the file has neither details nor a
    /// visibility method.
    std::string show(vtkIdType link);
    /// Hides the details.
    void hide();

  private:
    vtkSmartPointer<vtkPolyData> m_links, m_solution;
    DetailKind m_kind = DetailKind::none;
    std::string m_method;  // visibility_method, "" when absent
    // The link's range [first, first + count) in the entries, the entries
    // (6 box bounds or 1 primitive id) and their optional kind or role
    vtkDataArray* m_first = nullptr;
    vtkDataArray* m_count = nullptr;
    vtkDataArray* m_entries = nullptr;
    vtkDataArray* m_tags = nullptr;
    std::unordered_map<long long, std::vector<vtkIdType>> m_cells_of_primitive;
    vtkSmartPointer<vtkActor> m_actor;
};

}  // namespace lcts::view

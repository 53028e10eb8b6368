#pragma once
// The viewer's scene: a radiosity solution drawn with tone-mapped Gouraud
// shading, element selection, its links, and the shaft of a picked link with
// what the visibility oracle based the link's answer on (its cells or
// primitives, oracle_detail.h).

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <vtkActor.h>
#include <vtkCellPicker.h>
#include <vtkLookupTable.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>

#include "viewer/camera.h"
#include "viewer/convex_hull.h"
#include "viewer/link_selection.h"
#include "viewer/oracle_detail.h"
#include "viewer/tone_map.h"

namespace lcts::view {

/// What the surface colours show.
enum class ColourMode { radiosity, level, luminance };

/// Initial display settings.
struct ViewOptions {
    std::optional<double> exposure;  ///< linear scale; nullopt = auto_exposure()
    double gamma = 2.2;              ///< display gamma, > 0
    ColourMode colour = ColourMode::radiosity;
    bool edges = false;       ///< draw element edges
    bool gouraud = true;      ///< per-vertex radiosity when the file has it
    bool annotations = true;  ///< key help, status and pick info as text
    std::string title;        ///< shown in the status line (usually the file name)
};

/// Owns the renderer and every actor of one solution (and optional links).
/// The polydata are shared, not copied; `links` may be null.
class SolutionView {
  public:
    /// Builds the actors. `solution` must satisfy read_solution()'s checks and
    /// `links`, when not null, read_links()'s.
    SolutionView(vtkSmartPointer<vtkPolyData> solution,
                 vtkSmartPointer<vtkPolyData> links, const ViewOptions& options);

    /// The renderer to add to a render window.
    vtkRenderer* renderer() const { return m_renderer; }

    /// Sets the start ("home") camera: `spec`, or a view of the whole data
    /// along +z when nullopt; applies it.
    void set_home_camera(const std::optional<CameraSpec>& spec);
    /// Returns to the home camera.
    void reset_camera();

    /// Selects the element with this `element_id` (the cell index when the
    /// file has no element_id array) and shows its links: its own and, unless
    /// toggled off (key 'l') or the links file has no hierarchy, the links its
    /// ancestors receive, drawn thinner. False when unknown.
    bool select_element(long long element_id);
    /// Selects link cell `link` of the links file, shows its two elements, its
    /// shaft and, when the links file has them, the oracle's details of the
    /// link (oracle_detail.h: cells as wireframe boxes, primitives as tinted
    /// elements). False when out of range or there are no links.
    bool select_link(long long link);
    /// Removes selection, links and shaft.
    void clear_selection();
    /// Picks what is under display position (x, y) (pixels from bottom-left):
    /// a shown link selects it, an element selects that element.
    void pick(int x, int y);

    /// Handles a key press (`key` the character, `sym` the X key name);
    /// returns false for keys the view does not use.
    bool handle_key(char key, const std::string& sym);

  private:
    void update_colours();
    void update_status();
    void show_links_of(long long element_id);
    void toggle_ancestor_links();
    vtkSmartPointer<vtkPolyData> link_lines(const std::vector<vtkIdType>& links) const;
    void set_highlight(const std::vector<std::vector<Point3>>& polygons, vtkIdType link);
    // Draws the highlight and shaft of `link` between elements `source` and
    // `receiver`: the shaft's face count, and whether both elements had a
    // polygon (an interior element may have none).
    struct ShaftShown {
        std::size_t faces = 0;
        bool both_polygons = false;
    };
    ShaftShown show_shaft(vtkIdType link, long long source, long long receiver);
    std::vector<Point3> cell_polygon(vtkIdType cell) const;
    long long element_of_cell(vtkIdType cell) const;
    /// The name of `cell` in the field-data string table `names` at its cell
    /// data `ids` (schema version 2), or empty (no such arrays, id −1).
    std::string cell_name(vtkIdType cell, const char* ids, const char* names) const;

    vtkSmartPointer<vtkPolyData> m_solution, m_links, m_display;
    ViewOptions m_options;
    OracleDetailView m_detail;  // shares m_links and m_solution
    ToneMap m_tone;
    double m_auto_exposure = 1.0;
    std::optional<CameraSpec> m_home;

    std::unordered_map<long long, vtkIdType> m_cell_of_element;
    LinkIndex m_link_index;
    bool m_with_ancestors = true;                   // also show the ancestors' links
    std::vector<vtkIdType> m_shown_links;           // shown link cell → links file cell
    std::vector<vtkIdType> m_shown_ancestor_links;  // the same for the ancestors'
    std::string m_links_summary;                    // describe() of the shown links
    std::optional<long long> m_selected_element;
    std::optional<long long> m_selected_link;

    vtkSmartPointer<vtkRenderer> m_renderer;
    vtkSmartPointer<vtkPolyDataMapper> m_surface_mapper, m_links_mapper;
    vtkSmartPointer<vtkActor> m_surface, m_links_actor, m_ancestor_links_actor;
    vtkSmartPointer<vtkActor> m_highlight, m_shaft;
    vtkSmartPointer<vtkLookupTable> m_surface_lut, m_links_lut;
    vtkSmartPointer<vtkScalarBarActor> m_surface_bar, m_links_bar;
    std::array<vtkSmartPointer<vtkTextActor>, 3> m_text;  // help, status, info
    vtkSmartPointer<vtkCellPicker> m_picker;
    std::string m_message;  // last notice for the status line
    std::string m_info;     // pick information
};

/// Connects a view to an interactive window: trackball camera, the view's
/// keys, and left click (without drag) or 'p' to pick. Blocks until the
/// window is closed or 'q' is pressed.
void run_interactive(SolutionView& view, vtkRenderWindow* window);

}  // namespace lcts::view

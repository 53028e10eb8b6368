#pragma once
// View3D's input format (`.vs3`, REFERENCES §8), read into a scene and its
// named surfaces.

#include <istream>
#include <string>

#include "lcts/scene/scene.h"
#include "lcts/viewfactor/surfaces.h"

namespace lcts {

/// The control line `C key=value ...` of a `.vs3` file. Keys not used here
/// (list, maxu, maxo, mino, row, col, prjd) are checked to be numbers and kept.
struct Vs3Control {
    bool enclosure = false;  ///< encl=1: the surfaces form an enclosure
    double eps = 1e-4;       ///< eps: View3D's convergence criterion
    int list = 0, maxu = 12, maxo = 8, mino = 0, row = 0, col = 0;
    bool emit = false;  ///< emit=1: the emittances are part of the output
};

struct Vs3File {
    std::string title;
    Vs3Control control;
    /// The convex pieces of every `S`, `O` and `M` surface (its polygon less
    /// the polygons embedded in it) as primitives; prim_object names the
    /// surface (object_names holds the surface names).
    Scene scene;
    /// The radiating (`S` and `M`) surfaces in input order, `cmb` surfaces
    /// merged into the surface they combine with, with their emittances.
    SurfaceSet surfaces;
};

/// Reads a `.vs3` file: `T title`, `C` control, `F 3` (3-D geometry; 2-D is
/// rejected), `V n x y z` (n = 1, 2, ... in order), surfaces
/// `S|O|M|N n v1 v2 v3 v4 base cmb emit name` (n = 1, 2, ... in order; v4 = 0
/// for a triangle; vertices counter-clockwise seen from the front; quads
/// convex and planar; cmb = 0 or a lower-numbered S or M surface; 0 < emit <=
/// 1; the name optional, default "S<n>"), `!` comments, `End of data` (or end
/// of file). base = 0 or a lower-numbered surface that the surface lies
/// inside, in its plane: an S subsurface faces the same way and is cut out of
/// its base (an S or O surface), an M mask or N null surface faces its S base;
/// the base keeps a mask's area as a contact with it (SurfaceContact) and
/// loses a null surface's. Embedded surfaces of one base must not overlap.
/// Throws InputError(name, line, ...) for anything else.
Vs3File load_vs3(std::istream& in, const std::string& name);

/// load_vs3 on the file at `path`.
Vs3File load_vs3_file(const std::string& path);

}  // namespace lcts

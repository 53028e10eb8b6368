// The built-in Cornell box: scenes/cornell-box.{obj,mtl} compiled in as text
// (cmake/embed_text.cmake) and read by the OBJ and MTL readers.

#include <sstream>

#include "lcts/scene/load.h"

namespace lcts {
namespace detail {
extern const char kCornellBoxObj[];
extern const char kCornellBoxMtl[];
}  // namespace detail

Scene builtin_cornell_box() {
    std::istringstream obj{std::string(detail::kCornellBoxObj)};
    const MtlResolver resolve = [](const std::string& file) -> std::optional<MtlText> {
        if (file != "cornell-box.mtl") return std::nullopt;
        return MtlText{detail::kCornellBoxMtl, "cornell-box.mtl"};
    };
    return load_obj(obj, "cornell-box", resolve);
}

}  // namespace lcts

// libFuzzer target for one scene reader, chosen at compile time by
// LCTS_FUZZ_FORMAT (1 OBJ, 2 MTL, 3 NFF, 4 PLY), run strict and tolerant. In
// either mode every input must load into a consistent scene with finite
// geometry or throw lcts::InputError; anything else (another exception, a
// crash, a sanitizer report, a hang) aborts the run with the input saved.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "lcts/scene/load.h"

namespace {

[[noreturn]] void report(const char* what) {
    std::fprintf(stderr, "fuzz target: %s\n", what);
    std::abort();
}

void check(const lcts::Scene& s) {
    if (s.prim_material.size() != s.primitive_count() ||
        s.prim_line.size() != s.primitive_count())
        report("inconsistent scene");
    for (std::uint32_t p = 0; p < s.primitive_count(); ++p) {
        if (s.prim_material[p] >= s.materials.size()) report("bad material index");
        if (!s.geometry.bounds(p).finite()) report("non-finite primitive accepted");
    }
    for (const lcts::Material& m : s.materials)
        if (!m.reflectance.allFinite() || !m.emission.allFinite())
            report("non-finite material accepted");
}

// One load of the input, strict or tolerant (LoadOptions::repair).
void load_once(const std::string& text, const lcts::LoadOptions& options) {
    std::istringstream in(text);
    try {
#if LCTS_FUZZ_FORMAT == 1
        // `mtllib` names resolve in the MTL seed folder.
        check(lcts::load_obj(in, "fuzz.obj", LCTS_FUZZ_MTL_DIR, options));
#elif LCTS_FUZZ_FORMAT == 2
        (void)options;
        lcts::Scene s;
        s.materials = lcts::load_mtl(in, "fuzz.mtl");
        check(s);
#elif LCTS_FUZZ_FORMAT == 3
        check(lcts::load_nff(in, "fuzz.nff", options));
#elif LCTS_FUZZ_FORMAT == 4
        check(lcts::load_ply(in, "fuzz.ply", options));
#else
#error "LCTS_FUZZ_FORMAT must be 1 (OBJ), 2 (MTL), 3 (NFF) or 4 (PLY)"
#endif
    } catch (const lcts::InputError&) {
        // Refused with a message: the expected outcome for bad input.
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fuzz target: unexpected exception: %s\n", e.what());
        std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    load_once(text, lcts::LoadOptions{false});
    load_once(text, lcts::LoadOptions{true});
    return 0;
}

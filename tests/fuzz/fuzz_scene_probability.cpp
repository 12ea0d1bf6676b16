// libFuzzer target: whatever scene a file describes, P(F̄) is a probability or
// the evaluation says why not.
//
// The scene is parsed as in fuzz_scene_file; P is then evaluated at mean forces
// spanning the physical range. Allowed outcomes: a result with P ≥ 0 and no NaN
// (P > 1 only with valid = false), crushprob::invalid_parameter, or
// crushprob::computation_error (a documented non-convergence). Anything else
// aborts with the offending value.

#include <crushprob/io/scene_file.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>

namespace {

[[noreturn]] void fail(const char* what, double mean_force, const crushprob::probability_result<double>& r) {
    std::fprintf(stderr, "fuzz_scene_probability: %s at F = %.17g: P = %.17g, ln P = %.17g, rel_error = %.17g, valid = %d\n",
                 what, mean_force, r.value, r.log_value, r.rel_error, int(r.valid));
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    nlohmann::json json;
    try {
        json = nlohmann::json::parse(data, data + size);
    } catch (const nlohmann::json::exception&) {
        return 0;
    }
    std::optional<crushprob::io::scene_description> scene;
    try {
        scene.emplace(crushprob::io::parse_scene(json));
    } catch (const crushprob::invalid_parameter&) {
        return 0;
    }
    for (double mean_force : {1e-3, 1.0, 60.0, 1e6}) {
        try {
            const auto r = crushprob::io::crush_probability(*scene, mean_force);
            if (std::isnan(r.value) || std::isnan(r.log_value) || std::isnan(r.rel_error)) fail("NaN", mean_force, r);
            if (!(r.value >= 0)) fail("negative P", mean_force, r);
            if (r.value > 1 && r.valid) fail("P above one marked valid", mean_force, r);
        } catch (const crushprob::invalid_parameter&) {
        } catch (const crushprob::computation_error&) {
        }
    }
    return 0;
}

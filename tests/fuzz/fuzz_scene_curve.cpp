// libFuzzer target: whatever scene a file describes, its interpolated curve is
// a curve of probabilities, and where a point is valid the curve agrees with the
// single point there within the two error estimates.
//
// The scene is parsed as in fuzz_scene_file, after an optional key of this
// target only is taken out of the document: "curve": [from, to, points, tol],
// the curve's span [N], its number of geometrically spaced points and the
// relative tolerance (default [1, 1000, 150, 1e-8]). A curve key outside
// 0 < from < to < 1e12, 68 ≤ points ≤ 400 (a curve of fewer points is mostly
// taken one by one, as fuzz_scene_probability does) or 1e-13 ≤ tol ≤ 1e-2
// rejects the input.
// Allowed outcomes: a curve whose every point has P ≥ 0, no NaN and a
// non-negative relative error (P > 1 only with valid = false), or the
// documented exceptions, invalid_parameter and computation_error. At five
// valid points between the ends (the ends are nodes, where the curve is a
// single point) the curve's ln P must lie within e_curve + e_point, plus
// 64ε(1 + |ln P|) of rounding, of the single point's at a thousandth of the
// tolerance (1e-13 at least): both estimates claim to bound their errors.
// Anything else aborts with the offending values.

#include <crushprob/interpolated_curve.hpp>
#include <crushprob/io/scene_file.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>

namespace {

[[noreturn]] void fail(const char* what, const crushprob::probability_curve<double>& curve, Eigen::Index k,
                       double point_log_value = std::numeric_limits<double>::quiet_NaN(),
                       double point_rel_error = std::numeric_limits<double>::quiet_NaN()) {
    std::fprintf(stderr,
                 "fuzz_scene_curve: %s at point %ld, F = %.17g: P = %.17g, ln P = %.17g, rel_error = %.17g, valid = %d;"
                 " single point: ln P = %.17g, rel_error = %.17g\n",
                 what, static_cast<long>(k), curve.mean_force[k], curve.value[k], curve.log_value[k],
                 curve.rel_error[k], int(curve.valid[static_cast<std::size_t>(k)]), point_log_value, point_rel_error);
    std::abort();
}

struct curve_request {
    double from = 1, to = 1000, tolerance = 1e-8;
    int points = 150;
};

/// The "curve" key taken out of `json`, or nothing where it is malformed.
std::optional<curve_request> take_curve_request(nlohmann::json& json) {
    curve_request request;
    if (!json.is_object() || !json.contains("curve")) return request;
    const nlohmann::json spec = json["curve"];
    json.erase("curve");
    if (!spec.is_array() || spec.size() != 4) return std::nullopt;
    for (const auto& v : spec)
        if (!v.is_number()) return std::nullopt;
    request.from = spec[0].get<double>();
    request.to = spec[1].get<double>();
    const double points = spec[2].get<double>();
    request.tolerance = spec[3].get<double>();
    if (!(request.from > 0 && request.to > request.from && request.to < 1e12)) return std::nullopt;
    if (!(points >= 68 && points <= 400 && points == std::floor(points))) return std::nullopt;
    if (!(request.tolerance >= 1e-13 && request.tolerance <= 1e-2)) return std::nullopt;
    request.points = static_cast<int>(points);
    return request;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    nlohmann::json json;
    try {
        json = nlohmann::json::parse(data, data + size);
    } catch (const nlohmann::json::exception&) {
        return 0;
    }
    const auto request = take_curve_request(json);
    if (!request) return 0;
    std::optional<crushprob::io::scene_description> scene;
    try {
        scene.emplace(crushprob::io::parse_scene(json));
    } catch (const crushprob::invalid_parameter&) {
        return 0;
    }
    crushprob::evaluation_options<double> options;
    options.relative_tolerance = request->tolerance;
    const Eigen::ArrayXd mean_forces =
        request->from *
        Eigen::ArrayXd::LinSpaced(request->points, 0, std::log(request->to / request->from)).exp();
    crushprob::probability_curve<double> curve;
    try {
        crushprob::io::crush_probability_curve_interpolated(*scene, mean_forces, curve, options);
    } catch (const crushprob::invalid_parameter&) {
        return 0;
    } catch (const crushprob::computation_error&) {
        return 0;
    }
    // The single points at a tolerance a thousand times tighter (1e-13 at least),
    // so that the check measures the curve's estimate rather than theirs.
    crushprob::evaluation_options<double> reference_options;
    reference_options.relative_tolerance = std::max(request->tolerance / 1000, 1e-13);
    const Eigen::Index n = curve.value.size();
    for (Eigen::Index k = 0; k < n; ++k) {
        if (std::isnan(curve.value[k]) || std::isnan(curve.log_value[k]) || std::isnan(curve.rel_error[k]))
            fail("NaN", curve, k);
        if (!(curve.value[k] >= 0)) fail("negative P", curve, k);
        if (!(curve.rel_error[k] >= 0)) fail("negative relative error", curve, k);
        if (curve.value[k] > 1 && curve.valid[static_cast<std::size_t>(k)]) fail("P above one marked valid", curve, k);
    }
    for (Eigen::Index j = 0; j < 5; ++j) {
        const Eigen::Index k = (2 * j + 1) * n / 10;
        if (!curve.valid[static_cast<std::size_t>(k)] || !std::isfinite(curve.log_value[k])) continue;
        try {
            const auto point = crushprob::io::crush_probability(*scene, curve.mean_force[k], reference_options);
            if (!point.valid || !std::isfinite(point.log_value)) continue;
            const double rounding =
                64 * std::numeric_limits<double>::epsilon() * (1 + std::abs(point.log_value));
            const double allowed = curve.rel_error[k] + point.rel_error + rounding;
            if (!(std::abs(curve.log_value[k] - point.log_value) <= allowed))
                fail("curve and single point disagree beyond their estimates", curve, k, point.log_value,
                     point.rel_error);
        } catch (const crushprob::invalid_parameter&) {
        } catch (const crushprob::computation_error&) {
        }
    }
    return 0;
}

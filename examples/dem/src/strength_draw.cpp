#include "dem/strength_draw.hpp"

#include "dem/simulation.hpp"

#include <crushprob/io/scene_file.hpp>
#include <crushprob/strength/characteristic_stress.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <type_traits>

namespace crushprob::dem {

namespace {

[[noreturn]] void reject(const std::string& parameter, const std::string& requirement, const std::string& value) {
    throw invalid_configuration("crushprob-dem: parameter '" + parameter + "' " + requirement + ", got " + value);
}

std::string format(double v) {
    std::ostringstream out;
    out.precision(17);
    out << v;
    return out.str();
}

/// Any library strength model as a draw: the inverse cdf for a distribution
/// (conditional on the radius when the model is), the value itself for a
/// model that is deterministic given the radius.
template <class Model>
strength_draw as_draw(const Model& model) {
    if constexpr (Model::dependence == strength_dependence::none)
        return [model](double, double u) { return static_cast<double>(model.quantile(u)); };
    else if constexpr (Model::dependence == strength_dependence::conditional_on_radius)
        return [model](double radius, double u) { return static_cast<double>(model.quantile(u, radius)); };
    else
        return [model](double radius, double) { return static_cast<double>(model.strength(radius)); };
}

}  // namespace

strength_draw characteristic_stress_strength(double sigma) {
    try {
        return as_draw(crushprob::characteristic_stress_strength<double>(sigma));
    } catch (const crushprob::invalid_parameter&) {
        reject("--crush stress:", "must be a positive finite stress in Pa", format(sigma));
    }
}

strength_draw strength_from_scene_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) reject("--crush strength:", "must name a readable scene file", "'" + path + "'");
    nlohmann::json scene;
    try {
        scene = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        reject("--crush strength:" + path, "must be valid JSON", e.what());
    }
    if (!scene.is_object() || !scene.contains("strength"))
        reject("--crush strength:" + path, "must contain a \"strength\" object", scene.dump().substr(0, 80));
    // The kernel needs only the strength; the library's reader of that
    // section checks every field (a force section is not required here).
    try {
        const io::any_strength model = io::detail::parse_strength(scene.at("strength"));
        return std::visit([](const auto& m) { return as_draw(m); }, model);
    } catch (const crushprob::invalid_parameter& e) {
        throw invalid_configuration(path + ": " + e.what());
    }
}

std::vector<double> draw_strengths(const strength_draw& draw, const std::vector<double>& radii, std::uint64_t seed) {
    // A stream of its own, so the strengths do not shift when preparation changes.
    std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
    std::vector<double> out(radii.size());
    for (std::size_t i = 0; i < radii.size(); ++i) {
        const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
        out[i] = draw(radii[i], u);
        if (!(out[i] > 0) || !std::isfinite(out[i]))
            reject("strength", "must draw positive finite values", format(out[i]));
    }
    return out;
}

}  // namespace crushprob::dem

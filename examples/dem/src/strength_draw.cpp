#include "dem/strength_draw.hpp"

#include "dem/simulation.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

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

double number(const nlohmann::json& object, const char* key, const std::string& where) {
    if (!object.contains(key) || !object[key].is_number())
        reject(where + "." + key, "must be a number", object.contains(key) ? object[key].dump() : "nothing");
    return object[key].get<double>();
}

// TEMPORARY: the library's crushprob/strength/power_law.hpp is not on main
// yet (branch `models`); this inverse-cdf draw of h(Phi) = k Phi^e on
// [min, max] goes once it lands.
strength_draw power_law_strength(double k, double exponent, double min, double max) {
    if (!(k > 0) || !std::isfinite(k)) reject("strength.k", "must be positive", format(k));
    if (!std::isfinite(exponent)) reject("strength.exponent", "must be finite", format(exponent));
    if (!(min > 0) || !std::isfinite(min)) reject("strength.min", "must be positive", format(min));
    if (!(max > min) || !std::isfinite(max)) reject("strength.max", "must be finite and above min", format(max));
    const double q = exponent + 1;
    if (q == 0)
        return [min, max](double, double u) { return min * std::pow(max / min, u); };
    const double lo = std::pow(min, q), hi = std::pow(max, q);
    return [lo, hi, q](double, double u) { return std::pow(lo + u * (hi - lo), 1 / q); };
}

}  // namespace

strength_draw characteristic_stress_strength(double sigma) {
    if (!(sigma > 0) || !std::isfinite(sigma)) reject("stress", "must be positive and finite", format(sigma));
    return [sigma](double radius, double) { return sigma * 4 * radius * radius; };
}

strength_draw strength_from_scene_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) reject("--crush strength:", "must name a readable scene file", "'" + path + "'");
    nlohmann::json scene;
    try {
        in >> scene;
    } catch (const nlohmann::json::exception& e) {
        reject("--crush strength:" + path, "must be valid JSON", e.what());
    }
    if (!scene.contains("strength") || !scene["strength"].is_object())
        reject("strength", "must be an object in " + path, scene.contains("strength") ? scene["strength"].dump() : "nothing");
    const nlohmann::json& s = scene["strength"];
    const std::string type = s.value("type", "");
    if (type == "power_law")
        return power_law_strength(number(s, "k", "strength"), number(s, "exponent", "strength"),
                                  number(s, "min", "strength"), number(s, "max", "strength"));
    if (type == "characteristic_stress") return characteristic_stress_strength(number(s, "sigma", "strength"));
    reject("strength.type", "must be power_law or characteristic_stress", "'" + type + "'");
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

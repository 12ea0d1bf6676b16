#ifndef CRUSHPROB_IO_SCENE_FILE_HPP
#define CRUSHPROB_IO_SCENE_FILE_HPP

/// \file
/// Scene files: JSON documents naming a force, a strength and (optionally) a
/// size model by type and parameters, in SI units. Optional header: it needs
/// nlohmann-json (link nlohmann_json::nlohmann_json), the core does not.
///
/// \code{.json}
/// {"force":    {"type": "power_exponential", "a": 2.6, "b": 53, "c": 15, "d": 54, "normalise": false},
///  "strength": {"type": "power_law", "k": 0.0395, "exponent": -0.5, "min": 160, "max": 640}}
/// \endcode

#include <crushprob/force/exponential_tail.hpp>
#include <crushprob/force/power_exponential.hpp>
#include <crushprob/force/two_regime.hpp>
#include <crushprob/interpolated_curve.hpp>
#include <crushprob/probability.hpp>
#include <crushprob/size/uniform_radius.hpp>
#include <crushprob/strength/characteristic_stress.hpp>
#include <crushprob/strength/lognormal.hpp>
#include <crushprob/strength/power_law.hpp>
#include <crushprob/strength/uniform.hpp>
#include <crushprob/strength/weibull.hpp>
#include <crushprob/strength/weibull_characteristic_stress.hpp>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <fstream>
#include <initializer_list>
#include <set>
#include <string>
#include <variant>

namespace crushprob::io {

/// A scene file that cannot be read: the message names the file and the field.
class scene_error : public invalid_parameter {
public:
    using invalid_parameter::invalid_parameter;
};

/// A force model of a scene file: `"type"` exponential_tail (Eq. 2), power_exponential
/// (Eq. 1) or two_regime (Eq. 11), each a pdf of f = F/F̄ (dimensionless).
using any_force = std::variant<exponential_tail_force<double>, power_exponential_force<double>, two_regime_force<double>>;
/// A strength model of a scene file: `"type"` power_law, weibull (strengths in N),
/// characteristic_stress, weibull_characteristic_stress (stresses in Pa, radii in m),
/// uniform or lognormal (N).
using any_strength = std::variant<power_law_strength<double>, weibull_strength<double>, characteristic_stress_strength<double>,
                                  weibull_characteristic_stress_strength<double>, uniform_strength<double>,
                                  lognormal_strength<double>>;
/// The size model of a scene file: none, or `"type"` uniform_radius (radii in m).
using any_size = std::variant<no_size_model, uniform_radius<double>>;

/// A scene whose model types are chosen at run time.
struct scene_description {
    any_force force;        ///< distribution of the maximum contact force, in f = F/F̄
    any_strength strength;  ///< distribution of the grain strength
    any_size size;          ///< distribution of the grain size; no_size_model when the scene has none
};

namespace detail {

/// Reads the fields of one model object and rejects any it did not read.
class field_reader {
public:
    field_reader(const nlohmann::json& object, std::string path) : object_(object), path_(std::move(path)) {
        if (!object_.is_object()) fail(path_, "must be a JSON object");
    }

    double number(const char* name) {
        const std::string field = path_ + "." + name;
        read_.insert(name);
        if (!object_.contains(name)) fail(field, "is missing");
        const auto& value = object_.at(name);
        if (!value.is_number()) fail(field, "must be a number, got " + value.dump());
        const double number = value.get<double>();
        if (!std::isfinite(number)) fail(field, "must be finite, got " + value.dump());
        return number;
    }

    bool flag(const char* name, bool fallback) {
        read_.insert(name);
        if (!object_.contains(name)) return fallback;
        const auto& value = object_.at(name);
        if (!value.is_boolean()) fail(path_ + "." + name, "must be true or false, got " + value.dump());
        return value.get<bool>();
    }

    std::string type(std::initializer_list<const char*> known) {
        read_.insert("type");
        if (!object_.contains("type")) fail(path_ + ".type", "is missing");
        const auto& value = object_.at("type");
        if (!value.is_string()) fail(path_ + ".type", "must be a string, got " + value.dump());
        const std::string type = value.get<std::string>();
        std::string list;
        for (const char* k : known) {
            if (type == k) return type;
            list += list.empty() ? k : std::string(", ") + k;
        }
        fail(path_ + ".type", "unknown type \"" + type + "\" (known: " + list + ")");
    }

    /// Every field must have been read: a misspelt parameter is an error, not a default.
    void finish() const {
        for (const auto& item : object_.items())
            if (!read_.count(item.key())) fail(path_ + "." + item.key(), "is not a parameter of this model");
    }

    /// Runs a model constructor, prefixing its message with the field path.
    template <class Make>
    auto build(Make&& make) const {
        try {
            return make();
        } catch (const invalid_parameter& error) {
            throw scene_error("scene: " + path_ + ": " + error.what());
        }
    }

    [[noreturn]] static void fail(const std::string& field, const std::string& what) {
        throw scene_error("scene: field '" + field + "' " + what);
    }

private:
    const nlohmann::json& object_;
    std::string path_;
    std::set<std::string> read_;
};

inline any_force parse_force(const nlohmann::json& json) {
    field_reader r(json, "force");
    const std::string type = r.type({"exponential_tail", "power_exponential", "two_regime"});
    any_force force = exponential_tail_force<double>(1, 1, 0);
    if (type == "exponential_tail") {
        const double alpha = r.number("alpha"), beta = r.number("beta"), f_min = r.number("f_min");
        force = r.build([&] { return exponential_tail_force<double>(alpha, beta, f_min); });
    } else if (type == "power_exponential") {
        const double a = r.number("a"), b = r.number("b"), c = r.number("c"), d = r.number("d");
        const bool normalise = r.flag("normalise", false);
        auto g = r.build([&] { return power_exponential_force<double>(a, b, c, d); });
        force = normalise ? g.normalised() : g;
    } else {
        const double A1 = r.number("A1"), mu = r.number("mu"), sigma = r.number("sigma"), A2 = r.number("A2"),
                     B2 = r.number("B2"), theta = r.number("theta_deg"), u_break = r.number("u_break");
        const bool normalise = r.flag("normalise", false);
        auto g = r.build([&] { return two_regime_force<double>(A1, mu, sigma, A2, B2, theta, u_break); });
        force = normalise ? g.normalised() : g;
    }
    r.finish();
    return force;
}

inline any_strength parse_strength(const nlohmann::json& json) {
    field_reader r(json, "strength");
    const std::string type = r.type({"power_law", "weibull", "characteristic_stress", "weibull_characteristic_stress",
                                     "uniform", "lognormal"});
    any_strength strength = characteristic_stress_strength<double>(1);
    if (type == "power_law") {
        const double k = r.number("k"), exponent = r.number("exponent"), lo = r.number("min"), hi = r.number("max");
        strength = r.build([&] { return power_law_strength<double>(k, exponent, lo, hi); });
    } else if (type == "weibull") {
        const double shape = r.number("shape"), scale = r.number("scale");
        strength = r.build([&] { return weibull_strength<double>(shape, scale); });
    } else if (type == "characteristic_stress") {
        const double sigma = r.number("sigma");
        strength = r.build([&] { return characteristic_stress_strength<double>(sigma); });
    } else if (type == "weibull_characteristic_stress") {
        const double shape = r.number("shape"), sigma0 = r.number("sigma0"), reference = r.number("reference_radius");
        strength = r.build([&] { return weibull_characteristic_stress_strength<double>(shape, sigma0, reference); });
    } else if (type == "uniform") {
        const double lo = r.number("min"), hi = r.number("max");
        strength = r.build([&] { return uniform_strength<double>(lo, hi); });
    } else {
        const double log_mean = r.number("log_mean"), log_sd = r.number("log_sd");
        strength = r.build([&] { return lognormal_strength<double>(log_mean, log_sd); });
    }
    r.finish();
    return strength;
}

inline any_size parse_size(const nlohmann::json& json) {
    field_reader r(json, "size");
    r.type({"uniform_radius"});
    const double lo = r.number("min"), hi = r.number("max");
    any_size size = r.build([&] { return uniform_radius<double>(lo, hi); });
    r.finish();
    return size;
}

}  // namespace detail

/// Builds the scene a JSON document describes (the layout of the file comment,
/// SI units). Throws scene_error naming the field: an unknown section, type or
/// parameter, a missing or non-finite number, a parameter outside its model's
/// domain, a size-dependent model without a `"size"` section.
inline scene_description parse_scene(const nlohmann::json& json) {
    if (!json.is_object()) detail::field_reader::fail("(top level)", "must be a JSON object");
    for (const auto& item : json.items())
        if (item.key() != "force" && item.key() != "strength" && item.key() != "size" && item.key() != "description")
            detail::field_reader::fail(item.key(), "is not a scene section (force, strength, size, description)");
    if (!json.contains("force")) detail::field_reader::fail("force", "is missing");
    if (!json.contains("strength")) detail::field_reader::fail("strength", "is missing");
    scene_description scene{detail::parse_force(json.at("force")), detail::parse_strength(json.at("strength")),
                            no_size_model{}};
    if (json.contains("size")) scene.size = detail::parse_size(json.at("size"));
    std::visit(
        [](const auto& force, const auto& strength, const auto& size) {
            using Force = std::decay_t<decltype(force)>;
            using Strength = std::decay_t<decltype(strength)>;
            if constexpr (crushprob::detail::needs_size_integral<Force, Strength>)
                if (std::is_same_v<std::decay_t<decltype(size)>, no_size_model>)
                    detail::field_reader::fail("size", "is missing: this force or strength model depends on grain size");
        },
        scene.force, scene.strength, scene.size);
    return scene;
}

/// Reads and parses the scene file at `path`; throws scene_error naming the file
/// and the field (or the JSON position of a syntax error) when it cannot be
/// opened, is not JSON, or parse_scene rejects it.
inline scene_description read_scene_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw scene_error("scene: cannot open file '" + path + "'");
    nlohmann::json json;
    try {
        json = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& error) {
        // Syntax errors and numbers out of double range (1e999) alike.
        throw scene_error("scene: " + path + ": not valid JSON: " + error.what());
    }
    try {
        return parse_scene(json);
    } catch (const scene_error& error) {
        throw scene_error(path + ": " + error.what());
    }
}

namespace detail {

/// `action(scene)` on the compile-time scene of a run-time description, as a
/// Result. parse_scene has rejected size-dependent models without a size
/// model; a description built by hand is checked here too (scene_error naming
/// `size`).
template <class Result, class Action>
Result with_scene(const scene_description& scene, Action&& action) {
    return std::visit(
        [&](const auto& force, const auto& strength, const auto& size) -> Result {
            using Force = std::decay_t<decltype(force)>;
            using Strength = std::decay_t<decltype(strength)>;
            using Size = std::decay_t<decltype(size)>;
            if constexpr (crushprob::detail::needs_size_integral<Force, Strength> &&
                          std::is_same_v<Size, no_size_model>) {
                field_reader::fail("size", "is missing: this force or strength model depends on grain size");
            } else {
                return action(make_scene(force, strength, size));
            }
        },
        scene.force, scene.strength, scene.size);
}

}  // namespace detail

/// P(F̄) of a run-time scene at the mean maximum contact force `mean_force`
/// [N, > 0], as crushprob::crush_probability with `options`.
/// \throws scene_error naming `size` for a size-dependent model without a size model
inline probability_result<double> crush_probability(const scene_description& scene, double mean_force,
                                                    const evaluation_options<double>& options = {}) {
    return detail::with_scene<probability_result<double>>(
        scene, [&](const auto& sc) { return crushprob::crush_probability(sc, mean_force, options); });
}

/// P of a run-time scene at every mean force of `mean_forces` [N], into `curve`,
/// as crushprob::crush_probability_curve_interpolated with `options`.
/// \throws scene_error naming `size` as crush_probability does; invalid_parameter
/// naming `mean_forces[k]` for a point that is not positive and finite
inline void crush_probability_curve_interpolated(const scene_description& scene, const Eigen::ArrayXd& mean_forces,
                                                 probability_curve<double>& curve, const evaluation_options<double>& options = {}) {
    detail::with_scene<void>(scene, [&](const auto& sc) {
        crushprob::crush_probability_curve_interpolated(sc, mean_forces, curve, options);
    });
}

}  // namespace crushprob::io

#endif

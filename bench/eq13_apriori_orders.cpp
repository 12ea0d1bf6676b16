// How many nodes Eq. 13's shared-node path would need with Gauss–Legendre rules
// whose order comes from an a priori bound over Bernstein ellipses, as Eq. 15's
// pieces have (core/bounded_gauss_legendre.hpp), instead of Kronrod rules checked
// by |K − G|: a feasibility estimate for docs/performance.md, not a method.
//   cmake --build --preset release --target eq13_apriori_orders
//   build/release/bench/eq13_apriori_orders
// For the paper's scene (Eq. 11, Weibull shape 3, σ0 = 40 MPa, R_ref = 1.5 mm,
// radii 1 to 2 mm) at F̄ = 10, 100, 300 N and radius indices 0, ½, 1, the
// strength integral's three panels as the path forms them (shared panels
// [0, 8/β] and [8/β, 10.16] above the break, one panel [0, x_break] below it):
// per panel, the least n with
//   (b − a)/2 · 64 M / (15 (1 − ρ^{−2}) ρ^{2n}) ≤ tol/16 · (the strength integral)
// over ρ ∈ {1.5, 2, 3, 4, 8, 16}. M, the largest |integrand| on the ellipse, is
// sampled at 4000 points of it, so the orders are estimates: a method would need
// M bounded in closed form, which costs nodes where the bound is loose. A
// second pair of columns bounds M of the shared panels by separate factors, the
// simplest closed form: |e^{−βt}| at the ellipse's left end, and
// |1 − e^{−w}| ≤ max(1, e^{−Re w}) min(|w|, 2) for w = (r z)^m, with Re w ≥ 0
// where m |arg z| ≤ π/2 on the whole ellipse and Re w ≥ −|w| elsewhere
// (0: no order under 200 meets the target).

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

namespace {

using complex = std::complex<double>;
constexpr double pi = 3.141592653589793238462643383279502884;

template <class F>
double sampled_largest_modulus(const F& f, double a, double b, double rho) {
    const double centre = (a + b) / 2, half = (b - a) / 2;
    const double semi_major = (rho + 1 / rho) / 2, semi_minor = (rho - 1 / rho) / 2;
    double largest = 0;
    for (int k = 0; k < 4000; ++k) {
        const double angle = 2 * pi * k / 4000;
        const complex z(centre + half * semi_major * std::cos(angle), half * semi_minor * std::sin(angle));
        largest = std::max(largest, std::abs(f(z)));
    }
    return largest;
}

/// ∫_a^b f by Simpson's rule on 20000 intervals: the scale of the target only.
template <class F>
double simpson(const F& f, double a, double b) {
    const int intervals = 20000;
    const double step = (b - a) / intervals;
    double sum = 0;
    for (int i = 0; i <= intervals; ++i) {
        const double weight = (i == 0 || i == intervals) ? 1 : (i % 2 ? 4 : 2);
        sum += weight * f(complex(a + i * step, 0)).real();
    }
    return sum * step / 3;
}

template <class F>
int least_bounded_order(const F& f, double a, double b, double target) {
    int least = 0;
    for (double rho : {1.5, 2.0, 3.0, 4.0, 8.0, 16.0}) {
        const double largest = sampled_largest_modulus(f, a, b, rho), half = (b - a) / 2;
        for (int n = 1; n < 200; ++n) {
            const double bound = half * 64 * largest / (15 * (1 - 1 / (rho * rho)) * std::pow(rho, 2 * n));
            if (bound <= target) {
                least = least == 0 ? n : std::min(least, n);
                break;
            }
        }
    }
    return least;
}

/// ln of the separate-factor bound of |e^{−βt} (1 − e^{−(r(x0 + t))^m})| on the
/// ellipse ρ of [a, b] (integer m: z^m is entire, so the ellipse may cross 0).
double separate_factor_log_bound(double beta, double rate, double shape, double x0, double a, double b, double rho) {
    const double centre = (a + b) / 2, half = (b - a) / 2;
    const double semi_major = (rho + 1 / rho) / 2, semi_minor = (rho - 1 / rho) / 2;
    const double least_real_t = centre - half * semi_major;
    const double least_x = x0 + least_real_t, largest_x = x0 + centre + half * semi_major, largest_y = half * semi_minor;
    const double largest_w = std::pow(rate * std::hypot(largest_x, largest_y), shape);
    const bool right_of_rotation = least_x > 0 && shape * std::atan(largest_y / least_x) <= pi / 2;
    const double log_rise = right_of_rotation ? 0 : largest_w;  // ln max(1, e^{−Re w})
    return -beta * least_real_t + log_rise + std::log(std::min(largest_w, 2.0));
}

int least_separate_factor_order(double beta, double rate, double shape, double x0, double a, double b, double target) {
    int least = 0;
    for (double rho : {1.5, 2.0, 3.0, 4.0, 8.0, 16.0}) {
        const double log_bound = separate_factor_log_bound(beta, rate, shape, x0, a, b, rho);
        const double log_factor = std::log((b - a) / 2 * 64 / (15 * (1 - 1 / (rho * rho))));
        for (int n = 1; n < 200; ++n) {
            if (log_factor + log_bound - 2 * n * std::log(rho) <= std::log(target)) {
                least = least == 0 ? n : std::min(least, n);
                break;
            }
        }
    }
    return least;
}

}  // namespace

int main() {
    const double A1 = 0.74, mu = 0.40, sigma = 0.34, A2 = 20.3, B2 = -4.67, u_break = 0.9, shape = 3;
    const double theta = -41.6 * pi / 180, cos_theta = std::cos(theta), sin_theta = std::sin(theta);
    const double beta = -B2 * cos_theta, first_end = 8 / beta, last_end = 10.16;
    const double log_gauss = std::log(A1 / (sigma * std::sqrt(2 * pi)));
    std::printf("Gauss-Legendre orders from the a priori bound, M sampled (shared1, shared2, below) and bounded by\n"
                "separate factors (shared1_c, shared2_c); the path takes a 31-point Kronrod rule per panel\n");
    std::printf("%-7s %5s %4s %7s %10s %7s %7s %7s %9s %9s\n", "tol", "F", "I", "F/lam", "integral", "shared1", "shared2",
                "below", "shared1_c", "shared2_c");
    for (double tolerance : {1e-10, 1e-12}) {
        for (double mean_force : {10.0, 100.0, 300.0}) {
            for (double index : {0.0, 0.5, 1.0}) {
                const double radius = 1e-3 + index * 1e-3;
                const double scale = 4 * 40e6 * radius * radius * std::pow(radius / 1.5e-3, -3 / shape);
                const double rate = mean_force / scale, u0 = index * sin_theta;
                const double x_break = (u_break - u0) / cos_theta;
                auto cdf = [&](complex x) { return 1.0 - std::exp(-std::pow(rate * x, shape)); };
                auto above = [&](complex t) { return A2 * std::exp(B2 * u_break) * std::exp(-beta * t) * cdf(x_break + t); };
                auto below = [&](complex x) {
                    const complex z = (x * cos_theta + u0 - mu) / sigma;
                    return std::exp(log_gauss - z * z / 2.0) * cdf(x);
                };
                const double integral =
                    simpson(above, 0, first_end) + simpson(above, first_end, last_end) + simpson(below, 0, x_break);
                const double target = tolerance / 16 * integral;
                const double factor = A2 * std::exp(B2 * u_break);
                std::printf("%-7g %5.0f %4.1f %7.3f %10.3e %7d %7d %7d %9d %9d\n", tolerance, mean_force, index, rate,
                            integral, least_bounded_order(above, 0, first_end, target),
                            least_bounded_order(above, first_end, last_end, target),
                            least_bounded_order(below, 0, x_break, target),
                            least_separate_factor_order(beta, rate, shape, x_break, 0, first_end, target / factor),
                            least_separate_factor_order(beta, rate, shape, x_break, first_end, last_end, target / factor));
            }
        }
    }
    return 0;
}

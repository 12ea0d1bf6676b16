// fig9: the size-dependent case of Marketos & Bolton (2007), end to end.
//
//  1. the DEM kernel compresses the sample without crushing (shared with fig6 via
//     --nocrush); per radius bin, the mean max force over the overall mean (Fig. 7);
//  2. the 2-D pdf of (f, I_R) and its fit with Eq. 11's form (Fig. 8);
//  3. the kernel reruns the compression with a characteristic-stress limit of
//     40 MPa, F_max/D² ≥ σ (Fig. 5);
//  4. P(F̄) from Eq. 15 with the paper's G and with the kernel's fitted G, against
//     the simulation's crushed fraction, with the binomial band (Fig. 9), and the
//     predicted surviving fraction by grain size against the simulation's.

#include "figure_support.hpp"

#include <crushprob/crushprob.hpp>
#include <crushprob/fit/force_fits.hpp>
#include <crushprob/fit/histogram.hpp>
#include <crushprob/paper.hpp>

#include <algorithm>
#include <optional>

namespace {

using figures::csv_writer;
const auto paper_strength = crushprob::paper::eq14_strength();  // Eq. 14: 40 MPa characteristic stress
const auto paper_radii = crushprob::paper::dem_radii();         // Section 2: radii uniform in [1, 2] mm
const double r_min = paper_radii.radius_min(), r_max = paper_radii.radius_max();
constexpr int radius_bins = 5;

/// The kernel's --crush argument for Eq. 14's characteristic stress, in digits that round-trip.
std::string characteristic_stress_argument() {
    std::ostringstream text;
    text.precision(17);
    text << "stress:" << paper_strength.sigma();
    return text.str();
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"fig9: the paper's size-dependent case (Figs. 5, 7, 8 and 9), from the bundled DEM kernel"};
    figures::options o;
    figures::add_common_options(app, o, "out/fig9");
    CLI11_PARSE(app, argc, argv);
    try {
        const auto runs = figures::resolve_runs(o, argv[0]);
        const std::string& nocrush = runs.nocrush;
        const std::string& crush = runs.crush;
        if (o.reuse_dir.empty()) {
            if (o.nocrush_dir.empty()) figures::run_dem(o, nocrush, "none", "2e6,4e6,8e6");
            if (!o.nocrush_only) figures::run_dem(o, crush, characteristic_stress_argument(), "");
        }
        const std::string out = o.out_dir + "/";

        // Fig. 7 and the pooled (f, I_R) samples of Fig. 8.
        const int levels = figures::snapshot_count(nocrush);
        if (levels == 0) throw std::runtime_error("figures: no snapshot in " + nocrush);
        csv_writer fig7(out + "fig7_mean_force_by_radius.csv", "level,radius_mm,mean_f,standard_error,count");
        std::vector<double> pooled_f, pooled_r;
        std::size_t active = 0;
        for (int k = 1; k <= levels; ++k) {
            const auto s = figures::read_snapshot(nocrush, k);
            active = s.max_forces.size();
            std::vector<double> sum(radius_bins, 0), sum2(radius_bins, 0), count(radius_bins, 0);
            for (std::size_t i = 0; i < s.max_forces.size(); ++i) {
                const double f = s.max_forces[i] / s.mean_max_force;
                const int b = std::clamp(int((s.radii[i] - r_min) / (r_max - r_min) * radius_bins), 0, radius_bins - 1);
                sum[b] += f;
                sum2[b] += f * f;
                count[b] += 1;
                pooled_f.push_back(f);
                pooled_r.push_back(s.radii[i]);
            }
            for (int b = 0; b < radius_bins; ++b) {
                if (count[b] < 2) continue;
                const double mean = sum[b] / count[b];
                const double sd = std::sqrt(std::max(sum2[b] / count[b] - mean * mean, 0.0));
                fig7.row(k, 1e3 * (r_min + (b + 0.5) * (r_max - r_min) / radius_bins), mean, sd / std::sqrt(count[b]), count[b]);
            }
        }

        crushprob::histogram_options binning;
        binning.body_bins = 16;
        binning.tail_bins = 6;
        binning.radius_bins = radius_bins;
        binning.radius_min = r_min;
        binning.radius_max = r_max;
        binning.normalising_force = 1;  // already normalised per level
        const auto histogram = crushprob::make_force_radius_histogram(pooled_f, pooled_r, binning);
        // On a sample too small for Eq. 11's six parameters the fit fails: say so, and
        // predict with the paper's G instead so the other curves are still drawn.
        const auto paper_g = crushprob::paper::eq11_force();
        std::optional<crushprob::force_fit_result<crushprob::two_regime_force<double>>> fitted;
        try {
            fitted = crushprob::fit_two_regime(histogram);
        } catch (const crushprob::computation_error& e) {
            std::printf("kernel fit eq11: failed: %s (the kernel curves use the paper's G)\n", e.what());
        }
        struct { crushprob::two_regime_force<double> model; std::vector<crushprob::fitted_parameter> parameters;
                 crushprob::goodness_of_fit goodness; } g_fit{fitted ? fitted->model : paper_g,
                                                               fitted ? fitted->parameters : std::vector<crushprob::fitted_parameter>{},
                                                               fitted ? fitted->goodness : crushprob::goodness_of_fit{}};
        {
            csv_writer fig8(out + "fig8_pdf_by_radius.csv", "radius_index,f,joint_density,standard_error,count,kernel_fit,paper_eq11");
            for (std::size_t row = 0; row < histogram.rows(); ++row)
                for (std::size_t col = 0; col < histogram.columns(); ++col) {
                    const auto& c = histogram.cell(row, col);
                    const double index = (c.index_lower + c.index_upper) / 2;
                    fig8.row(index, c.force_bin.centre, c.force_bin.density, c.force_bin.standard_error, c.force_bin.count,
                             g_fit.model.pdf(c.force_bin.centre, index), paper_g.pdf(c.force_bin.centre, index));
                }
            csv_writer fits(out + "fit_parameters.csv",
                            "model,parameter,value,standard_error,profile_lower,profile_upper,chi2_per_dof,p_value,paper_value");
            const double paper_values[] = {paper_g.A1(), paper_g.mu(), paper_g.sigma(), paper_g.A2(), paper_g.B2(), paper_g.theta_deg()};
            for (std::size_t j = 0; j < g_fit.parameters.size(); ++j) {
                const auto& p = g_fit.parameters[j];
                fits.row("eq11", p.name, p.value, p.standard_error, p.lower, p.upper, g_fit.goodness.reduced_chi_squared,
                         g_fit.goodness.p_value, paper_values[j]);
            }
        }

        std::printf("active grains: %zu\n", active);
        if (fitted) {
            const double paper_values[] = {paper_g.A1(), paper_g.mu(), paper_g.sigma(), paper_g.A2(), paper_g.B2(), paper_g.theta_deg()};
            std::printf("kernel fit eq11 (%zu pooled samples, u_break %.3g held fixed):\n", pooled_f.size(), paper_g.u_break());
            std::printf("  %-9s %22s %10s\n", "", "kernel (+- SE)", "paper");
            for (std::size_t j = 0; j < g_fit.parameters.size(); ++j)
                std::printf("  %-9s %12.4g +- %-8.2g %10.4g\n", g_fit.parameters[j].name.c_str(), g_fit.parameters[j].value,
                            g_fit.parameters[j].standard_error, paper_values[j]);
            std::printf("  chi2/dof %.4g (%zu dof, p = %.3g)\n", g_fit.goodness.reduced_chi_squared,
                        g_fit.goodness.degrees_of_freedom, g_fit.goodness.p_value);
        }
        figures::plot(out + "fig7.gp", figures::png_header(out + "fig7.png", "Fig. 7: mean max force per radius bin / overall mean", 700, 500) +
            "set xlabel 'radius [mm]'\nset ylabel 'mean f in the bin'\nset key top left\n"
            "plot for [k=1:3] '" + out + "fig7_mean_force_by_radius.csv' using ($1==k?$2:1/0):3:4 with yerrorlines title sprintf('level %d',k)\n");
        figures::plot(out + "fig8.gp", figures::png_header(out + "fig8.png", "Fig. 8: pdf of max force by radius index, data (points) and kernel fit (lines)", 900, 600) +
            "set xlabel 'f'\nset ylabel 'pdf'\nset logscale y\nset yrange [1e-4:3]\n"
            "plot for [i=0:4] '" + out + "fig8_pdf_by_radius.csv' using (abs($1-(i+0.5)/5)<1e-9 && $5>0 ? $2 : 1/0):3 with points pt 7 lc i+1 title sprintf('I_R = %.1f', (i+0.5)/5), "
            "for [i=0:4] '' using (abs($1-(i+0.5)/5)<1e-9 ? $2 : 1/0):6 with lines lc i+1 notitle\n");
        if (o.nocrush_only) {
            std::printf("fig9: wrote CSV and PNG files into %s (no-crush part: Figs. 7, 8 and the fit)\n", o.out_dir.c_str());
            return 0;
        }

        // Figs. 5 and 9.
        const figures::crush_series series(crush);
        series.write_crush_rate(out + "fig5_stress_crush_rate.csv");
        const auto& strength = paper_strength;
        const auto& radii = paper_radii;
        const auto paper_scene = crushprob::make_scene(paper_g, strength, radii);
        const auto paper_normalised_scene = crushprob::make_scene(paper_g.normalised(), strength, radii);
        const auto kernel_scene = crushprob::make_scene(g_fit.model, strength, radii);
        const double n_active = double(active);
        series.write_simulation(out + "fig9_simulation.csv");
        {
            csv_writer fig9(out + "fig9_probability.csv", "F_mean_N,paper_eq15,paper_eq15_normalised,kernel_eq15,band_low,band_high");
            for (double f = 5; f <= 250; f += 1) {
                const double p = crush_probability(kernel_scene, f).value;
                const double half = figures::binomial_half_width(p, n_active);
                fig9.row(f, crush_probability(paper_scene, f).value, crush_probability(paper_normalised_scene, f).value, p,
                         std::max(p - half, 0.0), p + half);
            }
        }

        // Beyond the paper: surviving fraction by grain size at the F̄ of each snapshot
        // level of the crushing run, predicted (S(Φ_c(R)/F̄ | I_R) per radius) vs simulated.
        {
            const figures::table crushes(crush + "/crushes.csv");
            const auto crush_force = crushes.column("F_mean_max_N");
            const auto crush_radius = crushes.column("radius_m");
            std::vector<double> active_by_bin(radius_bins, 0);
            const auto first = figures::read_snapshot(nocrush, 1);
            for (double r : first.radii)
                active_by_bin[std::clamp(int((r - r_min) / (r_max - r_min) * radius_bins), 0, radius_bins - 1)] += 1;
            csv_writer survival(out + "grading_survival_by_size.csv", "F_mean_N,radius_mm,predicted_surviving,simulated_surviving,grains");
            for (double f : {60.0, 90.0, 120.0, 150.0}) {
                std::vector<double> crushed_by_bin(radius_bins, 0);
                for (std::size_t c = 0; c < crush_force.size(); ++c)
                    if (crush_force[c] <= f)
                        crushed_by_bin[std::clamp(int((crush_radius[c] - r_min) / (r_max - r_min) * radius_bins), 0, radius_bins - 1)] += 1;
                for (int b = 0; b < radius_bins; ++b) {
                    const double index = (b + 0.5) / radius_bins;
                    const double radius = radii.radius(index);
                    const double predicted = 1 - g_fit.model.survival(strength.strength(radius) / f, index);
                    survival.row(f, 1e3 * radius, predicted, 1 - crushed_by_bin[b] / std::max(active_by_bin[b], 1.0), active_by_bin[b]);
                }
            }
        }

        const auto agreed = figures::compare_with_prediction(
            series, n_active, [&](double f) { return crush_probability(kernel_scene, f).value; });
        std::printf("first crush: F_mean %.4g N at strain %.4g\n", agreed.first_crush_force, agreed.first_crush_strain);
        std::printf("onset predicted (N P = 1, N = %zu): paper eq15 %.4g N, kernel eq15 %.4g N\n", active,
                    crushprob::onset_mean_force(paper_scene, n_active), crushprob::onset_mean_force(kernel_scene, n_active));
        std::printf("simulation inside the binomial band of the kernel prediction up to F_mean %.4g N\n", agreed.agree_until);

        figures::plot_stress_and_crush_rate(out, "fig5", "Fig. 5: axial stress and crush rate (strength a function of size)");
        figures::plot(out + "fig9.gp", figures::png_header(out + "fig9.png", "Fig. 9: probability of one crush vs mean max force (Eq. 15)", 900, 600) +
            "set xlabel 'mean maximum particle force [N]'\nset ylabel 'probability of one crush'\nset key top left\nset xrange [0:250]\nset yrange [0:*]\n"
            "plot '" + out + "fig9_probability.csv' using 1:5:6 with filledcurves fs transparent solid 0.2 noborder title 'binomial band (kernel fit)', "
            "'' using 1:2 with lines lw 2 title 'paper Eq. 15', '' using 1:4 with lines lw 2 title 'kernel fit of Eq. 11, Eq. 15', "
            "'" + out + "fig9_simulation.csv' using 1:2 with lines lw 2 lc rgb 'black' title 'crushing simulation'\n");
        figures::plot(out + "grading.gp", figures::png_header(out + "grading.png", "Surviving fraction by grain size: Eq. 15 per radius (lines) vs simulation (points)", 900, 600) +
            "set xlabel 'radius [mm]'\nset ylabel 'surviving fraction'\nset key bottom right\n"
            "plot for [f in '60 90 120 150'] '" + out + "grading_survival_by_size.csv' using ($1==f+0?$2:1/0):3 with linespoints title sprintf('predicted, F_mean = %s N', f), "
            "for [f in '60 90 120 150'] '' using ($1==f+0?$2:1/0):4 with points pt 7 ps 1.5 title sprintf('simulated, F_mean = %s N', f)\n");
        std::printf("fig9: wrote CSV and PNG files into %s\n", o.out_dir.c_str());
    } catch (const std::exception& error) {
        std::fprintf(stderr, "%s\n", error.what());
        return 2;
    }
    return 0;
}

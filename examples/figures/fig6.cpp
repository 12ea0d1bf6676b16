// fig6: the size-independent case of Marketos & Bolton (2007), end to end.
//
//  1. the DEM kernel compresses the sample without crushing, with tables at three
//     stress levels (Figs. 1 and 2: pdfs of contact and per-particle max forces);
//  2. the kernel's own max-force pdf is fitted with Eq. 1's form and Eq. 2's tail;
//  3. the kernel reruns the compression with strengths drawn from Eq. 3 (Figs. 3, 4);
//  4. P(F̄) from the paper's Eqs. 7 and 8, from the kernel's fitted pdfs and from its
//     empirical pdf, against the simulation's crushed fraction (Fig. 6), with the
//     binomial band of the count among the active grains.
// Writes CSV files and PNG plots into --out; prints the numbers of the reproduction report.

#include "figure_support.hpp"

#include <crushprob/crushprob.hpp>
#include <crushprob/fit/force_fits.hpp>
#include <crushprob/fit/histogram.hpp>
#include <crushprob/paper.hpp>

#include <algorithm>
#include <limits>
#include <optional>

namespace {

using figures::csv_writer;

constexpr double stress_levels[] = {2e6, 4e6, 8e6};  // Pa: three stress levels of Figs. 1 and 2

crushprob::power_law_strength<double> eq3() { return crushprob::paper::eq3_strength(); }

/// Eq. 3 as the DEM kernel's strength file, written from the same factory (digits that round-trip).
std::string eq3_scene() {
    const auto h = eq3();
    std::ostringstream json;
    json.precision(std::numeric_limits<double>::max_digits10);
    json << R"({"strength": {"type": "power_law", "k": )" << h.k() << R"(, "exponent": )" << h.exponent()
         << R"(, "min": )" << h.lower() << R"(, "max": )" << h.upper() << "}}";
    return json.str();
}

/// The kernel's Eq. 1 fit beside the paper's printed values (and the printed d normalised to
/// mass one, since the printed Eq. 1 has mass 0.3998), with standard errors and chi2/dof.
void print_eq1_comparison(const crushprob::force_fit_result<crushprob::power_exponential_force<double>>& fit,
                          std::size_t samples) {
    const auto paper = crushprob::paper::eq1_force();
    const double paper_values[] = {paper.a(), paper.b(), paper.c(), paper.d()};
    const double paper_normalised[] = {paper.a(), paper.b(), paper.c(), paper.normalised().d()};
    std::printf("kernel fit eq1 (%zu pooled samples; %zu at f = 0 set aside, unloaded fraction %.4f +- %.4f):\n", samples,
                fit.unloaded_count, fit.unloaded_fraction.value, fit.unloaded_fraction.standard_error);
    std::printf("  %-4s %22s %22s %10s %18s\n", "", "kernel (+- Wald SE)", "68% profile interval", "paper", "paper normalised");
    for (std::size_t j = 0; j < fit.parameters.size(); ++j) {
        const auto& p = fit.parameters[j];
        std::printf("  %-4s %12.4g +- %-8.2g [%9.4g, %9.4g] %10.4g %18.4g\n", p.name.c_str(), p.value, p.standard_error, p.lower,
                    p.upper, paper_values[j], paper_normalised[j]);
    }
    std::printf("  chi2/dof %.4g (%zu dof, p = %.3g), mass %.4g (paper %.4g), mean of the loaded part %.4g (paper %.4g)\n",
                fit.goodness.reduced_chi_squared, fit.goodness.degrees_of_freedom, fit.goodness.p_value, fit.model.mass(),
                paper.mass(), fit.model.mean(), paper.mean());
}

void write_histogram(csv_writer& out, int level, const crushprob::force_histogram& h) {
    for (const auto& b : h.bins)
        if (b.count > 0) out.row(level, b.centre, b.density, b.standard_error, b.count);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"fig6: the paper's size-independent case (Figs. 1-4 and 6), from the bundled DEM kernel"};
    figures::options o;
    figures::add_common_options(app, o, "out/fig6");
    CLI11_PARSE(app, argc, argv);
    try {
        const auto runs = figures::resolve_runs(o, argv[0]);
        const std::string& nocrush = runs.nocrush;
        const std::string& crush = runs.crush;
        if (o.reuse_dir.empty()) {
            std::ofstream(o.out_dir + "/eq3.json") << eq3_scene() << "\n";
            std::ostringstream levels;
            levels << stress_levels[0] << ',' << stress_levels[1] << ',' << stress_levels[2];
            if (o.nocrush_dir.empty()) figures::run_dem(o, nocrush, "none", levels.str());
            if (!o.nocrush_only) figures::run_dem(o, crush, "strength:" + o.out_dir + "/eq3.json", "");
        }
        const std::string out = o.out_dir + "/";

        // Figs. 1 and 2: pdfs at three stress levels, each normalised by its own mean.
        const int levels = figures::snapshot_count(nocrush);
        if (levels == 0) throw std::runtime_error("figures: no snapshot in " + nocrush);
        csv_writer fig1(out + "fig1_contact_force_pdf.csv", "level,f,density,standard_error,count");
        csv_writer fig2(out + "fig2_max_force_pdf.csv", "level,f,density,standard_error,count");
        std::vector<double> pooled;
        crushprob::histogram_options binning;
        binning.body_bins = 25;
        binning.tail_bins = 10;
        std::size_t active = 0;
        for (int k = 1; k <= levels; ++k) {
            const auto s = figures::read_snapshot(nocrush, k);
            active = s.max_forces.size();
            write_histogram(fig1, k, crushprob::make_force_histogram(s.contact_forces, binning));
            const auto h = crushprob::make_force_histogram(s.max_forces, binning);
            write_histogram(fig2, k, h);
            pooled.insert(pooled.end(), h.samples.begin(), h.samples.end());
            std::printf("snapshot %d: F_mean %.4g N over %zu active particles, %zu contacts\n", k, s.mean_max_force,
                        s.max_forces.size(), s.contact_forces.size());
        }

        // The kernel's own max-force pdf: Eq. 1's form, Eq. 2's tail above f = 2, and the empirical pdf.
        crushprob::histogram_options pooled_binning = binning;
        pooled_binning.normalising_force = 1;  // the samples are already normalised per level
        const auto pooled_histogram = crushprob::make_force_histogram(pooled, pooled_binning);
        // A fit can fail on a small sample (Eq. 1's family may have no best fit inside
        // it); the program then says so and draws the other curves.
        std::optional<crushprob::force_fit_result<crushprob::power_exponential_force<double>>> eq1_fit;
        std::optional<crushprob::force_fit_result<crushprob::exponential_tail_force<double>>> tail_fit;
        try {
            eq1_fit = crushprob::fit_power_exponential(pooled_histogram);
        } catch (const crushprob::computation_error& e) {
            std::printf("kernel fit eq1: failed: %s\n", e.what());
        }
        try {
            tail_fit = crushprob::fit_exponential_tail(pooled_histogram, 2.0);
        } catch (const std::exception& e) {
            std::printf("kernel fit eq2: failed: %s\n", e.what());
        }
        const auto empirical = crushprob::tabulated_force<double>::from_samples(pooled, 40, 0.05);
        const auto paper_eq1 = crushprob::paper::eq1_force();
        const auto paper_eq2 = crushprob::paper::eq2_force();
        {
            // paper_value: the printed constant (Eq. 1's d as printed, mass 0.3998; see docs/reproduction.md).
            csv_writer fits(out + "fit_parameters.csv",
                            "model,parameter,value,standard_error,profile_lower,profile_upper,chi2_per_dof,p_value,paper_value");
            if (eq1_fit) {
                const double paper_values[] = {paper_eq1.a(), paper_eq1.b(), paper_eq1.c(), paper_eq1.d()};
                for (std::size_t j = 0; j < eq1_fit->parameters.size(); ++j) {
                    const auto& p = eq1_fit->parameters[j];
                    fits.row("eq1", p.name, p.value, p.standard_error, p.lower, p.upper, eq1_fit->goodness.reduced_chi_squared,
                             eq1_fit->goodness.p_value, paper_values[j]);
                }
                const auto& u = eq1_fit->unloaded_fraction;
                fits.row("eq1", u.name, u.value, u.standard_error, u.lower, u.upper, eq1_fit->goodness.reduced_chi_squared,
                         eq1_fit->goodness.p_value, NAN);
            }
            if (tail_fit) {
                const double paper_values[] = {paper_eq2.alpha(), paper_eq2.beta()};
                for (std::size_t j = 0; j < tail_fit->parameters.size(); ++j) {
                    const auto& p = tail_fit->parameters[j];
                    fits.row("eq2", p.name, p.value, p.standard_error, p.lower, p.upper, tail_fit->goodness.reduced_chi_squared,
                             tail_fit->goodness.p_value, paper_values[j]);
                }
            }
        }
        {
            csv_writer curves(out + "fig2_fits.csv", "f,paper_eq1,paper_eq1_normalised,paper_eq2,kernel_eq1,kernel_eq2,empirical");
            const auto paper_eq1_normalised = paper_eq1.normalised();
            for (double f = 0.01; f <= 6.0; f += 0.01)
                curves.row(f, paper_eq1.pdf(f), paper_eq1_normalised.pdf(f), f >= 2 ? paper_eq2.pdf(f) : 0.0,
                           eq1_fit ? eq1_fit->model.pdf(f) : NAN, f >= 2 && tail_fit ? tail_fit->model.pdf(f) : 0.0,
                           empirical.pdf(f));
        }

        std::printf("active grains: %zu\n", active);
        if (eq1_fit) print_eq1_comparison(*eq1_fit, pooled.size());
        if (tail_fit)
            std::printf("kernel fit eq2: alpha %.4g +- %.2g (paper %.4g) beta %.4g +- %.2g (paper %.4g) (chi2/dof %.3g, mass above 2 %.4g,"
                        " paper %.4g)\n", tail_fit->parameter("alpha").value, tail_fit->parameter("alpha").standard_error,
                        paper_eq2.alpha(), tail_fit->parameter("beta").value, tail_fit->parameter("beta").standard_error,
                        paper_eq2.beta(), tail_fit->goodness.reduced_chi_squared, tail_fit->model.mass(), paper_eq2.mass());
        std::printf("kernel empirical pdf: mass above f=2 %.4g\n", empirical.survival(2.0));
        figures::plot(out + "fig1.gp", figures::png_header(out + "fig1.png", "Fig. 1: pdf of normal contact force / mean") +
            "set multiplot layout 1,2\nset xlabel 'f = F / mean F'\nset ylabel 'pdf'\n"
            "plot for [k=1:3] '" + out + "fig1_contact_force_pdf.csv' using ($1==k?$2:1/0):3 with linespoints title sprintf('level %d',k)\n"
            "set logscale y\nplot for [k=1:3] '" + out + "fig1_contact_force_pdf.csv' using ($1==k?$2:1/0):3 with linespoints title sprintf('level %d',k)\n"
            "unset multiplot\n");
        figures::plot(out + "fig2.gp", figures::png_header(out + "fig2.png", "Fig. 2: pdf of max normal force per particle / mean") +
            "set multiplot layout 1,2\nset xlabel 'f = F_max / mean F_max'\nset ylabel 'pdf'\nset xrange [0:6]\n"
            "plot for [k=1:3] '" + out + "fig2_max_force_pdf.csv' using ($1==k?$2:1/0):3 with points title sprintf('level %d',k), "
            "'" + out + "fig2_fits.csv' using 1:3 with lines lw 2 title 'paper Eq. 1 (normalised)', '' using 1:5 with lines lw 2 title 'kernel fit, Eq. 1 form'\n"
            "set logscale y\nset yrange [1e-5:2]\n"
            "plot for [k=1:3] '" + out + "fig2_max_force_pdf.csv' using ($1==k?$2:1/0):3 with points title sprintf('level %d',k), "
            "'" + out + "fig2_fits.csv' using 1:3 with lines lw 2 title 'paper Eq. 1 (normalised)', '' using 1:($4>0?$4:1/0) with lines lw 2 title 'paper Eq. 2', "
            "'' using 1:5 with lines lw 2 title 'kernel Eq. 1 form', '' using 1:($6>0?$6:1/0) with lines lw 2 title 'kernel Eq. 2 form'\n"
            "unset multiplot\n");
        if (o.nocrush_only) {
            std::printf("fig6: wrote CSV and PNG files into %s (no-crush part: Figs. 1, 2 and the fits)\n", o.out_dir.c_str());
            return 0;
        }

        // Fig. 3: the strengths drawn for the crushing run against Eq. 3.
        {
            const figures::table drawn(crush + "/strengths.csv");
            auto strengths = drawn.column("strength_N");
            csv_writer fig3(out + "fig3_strengths.csv", "phi_N,density_drawn,standard_error,eq3");
            const int bins = 24;
            const double lowest = eq3().lower(), width = (eq3().upper() - lowest) / bins;
            std::vector<double> counts(bins, 0);
            for (double phi : strengths) counts[std::clamp(int((phi - lowest) / width), 0, bins - 1)] += 1;
            const double n = double(strengths.size());
            for (int b = 0; b < bins; ++b) {
                const double centre = lowest + (b + 0.5) * width;
                fig3.row(centre, counts[b] / (n * width), std::sqrt(counts[b]) / (n * width), eq3().pdf(centre));
            }
        }

        // Figs. 4 and 6: the crushing run.
        const figures::crush_series series(crush);
        series.write_crush_rate(out + "fig4_stress_crush_rate.csv");
        const auto eq7 = crushprob::make_scene(paper_eq1, eq3());
        const auto eq7_normalised = crushprob::make_scene(paper_eq1.normalised(), eq3());
        const auto eq8 = crushprob::make_scene(paper_eq2, eq3());
        const auto kernel_eq1 = crushprob::make_scene(eq1_fit ? eq1_fit->model : paper_eq1, eq3());
        const auto kernel_eq2 = crushprob::make_scene(tail_fit ? tail_fit->model : paper_eq2, eq3());
        const auto kernel_empirical = crushprob::make_scene(empirical, eq3());
        crushprob::evaluation_options<double> tolerance;
        tolerance.relative_tolerance = 1e-8;
        const double n_active = double(active);
        {
            csv_writer fig6(out + "fig6_probability.csv",
                            "F_mean_N,paper_eq7,paper_eq7_normalised,paper_eq8,paper_eq8_valid,kernel_eq1,kernel_eq2,"
                            "kernel_eq2_valid,kernel_empirical,band_low,band_high");
            for (double f = 5; f <= 200; f += 1) {
                const double p = crush_probability(kernel_empirical, f, tolerance).value;
                const auto p8 = crush_probability(eq8, f);
                const auto k8 = crush_probability(kernel_eq2, f);
                const double k1 = eq1_fit ? crush_probability(kernel_eq1, f, tolerance).value : NAN;
                const double half = figures::binomial_half_width(p, n_active);
                fig6.row(f, crush_probability(eq7, f, tolerance).value, crush_probability(eq7_normalised, f, tolerance).value,
                         p8.value, int(p8.valid), k1, tail_fit ? k8.value : NAN, int(tail_fit && k8.valid),
                         p, std::max(p - half, 0.0), p + half);
            }
        }
        series.write_simulation(out + "fig6_simulation.csv");
        const auto agreed = figures::compare_with_prediction(
            series, n_active, [&](double f) { return crush_probability(kernel_empirical, f, tolerance).value; });
        std::printf("first crush: F_mean %.4g N at strain %.4g\n", agreed.first_crush_force, agreed.first_crush_strain);
        std::printf("onset predicted (N P = 1, N = %zu): paper eq7 %.4g N, paper eq8 %.4g N, kernel empirical %.4g N, kernel eq1 fit %.4g N\n",
                    active, crushprob::onset_mean_force(eq7, n_active), crushprob::onset_mean_force(eq8, n_active),
                    crushprob::onset_mean_force(kernel_empirical, n_active, tolerance),
                    eq1_fit ? crushprob::onset_mean_force(kernel_eq1, n_active, tolerance) : NAN);
        std::printf("simulation inside the binomial band of the kernel prediction up to F_mean %.4g N\n", agreed.agree_until);

        // PNGs.
        figures::plot(out + "fig3.gp", figures::png_header(out + "fig3.png", "Fig. 3: strengths drawn vs Eq. 3", 700, 500) +
            "set xlabel 'strength [N]'\nset ylabel 'pdf [1/N]'\n"
            "plot '" + out + "fig3_strengths.csv' using 1:2:3 with yerrorbars title 'drawn', '' using 1:4 with lines lw 2 title 'Eq. 3'\n");
        figures::plot_stress_and_crush_rate(out, "fig4", "Fig. 4: axial stress and crush rate (strength independent of size)");
        figures::plot(out + "fig6.gp", figures::png_header(out + "fig6.png", "Fig. 6: probability of one crush vs mean max force", 900, 600) +
            "set xlabel 'mean maximum particle force [N]'\nset ylabel 'probability of one crush'\nset key top left\nset xrange [0:200]\nset yrange [0:*]\n"
            "plot '" + out + "fig6_probability.csv' using 1:10:11 with filledcurves fs transparent solid 0.2 noborder title 'binomial band (kernel empirical)', "
            "'' using 1:2 with lines lw 2 title 'paper Eq. 7', '' using 1:3 with lines lw 2 dt 2 title 'paper Eq. 7, Eq. 1 normalised', "
            "'' using 1:($5>0?$4:1/0) with lines lw 2 title 'paper Eq. 8 (valid range)', '' using 1:6 with lines lw 2 title 'kernel fit, Eq. 1 form', "
            "'' using 1:9 with lines lw 2 title 'kernel empirical pdf', "
            "'" + out + "fig6_simulation.csv' using 1:2 with lines lw 2 lc rgb 'black' title 'crushing simulation'\n");
        std::printf("fig6: wrote CSV and PNG files into %s\n", o.out_dir.c_str());
    } catch (const std::exception& error) {
        std::fprintf(stderr, "%s\n", error.what());
        return 2;
    }
    return 0;
}

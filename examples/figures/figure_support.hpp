#ifndef CRUSHPROB_EXAMPLES_FIGURE_SUPPORT_HPP
#define CRUSHPROB_EXAMPLES_FIGURE_SUPPORT_HPP

// What the figure programs share: running the bundled DEM kernel (or reusing a
// finished run), reading its tables through the library's readers, writing CSV
// and drawing PNGs with gnuplot.

#include <crushprob/io/csv.hpp>
#include <crushprob/io/reduce.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace figures {

namespace fs = std::filesystem;

/// Options every figure program takes.
struct options {
    int particles = 2000;
    unsigned long long seed = 1;
    std::string out_dir;
    std::string dem_binary;
    std::string reuse_dir;   // a finished no-crush/crush pair to analyse instead of simulating
    std::string nocrush_dir; // a finished no-crush run to share (fig9 reuses fig6's)
    bool nocrush_only = false; // analyse the no-crush run alone: no crushing simulation, no Figs. of crushing
    double strain_max = 0.08;
    int threads = 2;
};

inline void add_common_options(CLI::App& app, options& o, const std::string& default_out) {
    o.out_dir = default_out;
    app.add_option("--particles", o.particles, "number of spheres (8943 is the paper's sample)")->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--seed", o.seed, "seed of the sample and of the strength draws")->capture_default_str();
    app.add_option("--out", o.out_dir, "output directory (CSV, PNG, simulation runs)")->capture_default_str();
    app.add_option("--dem", o.dem_binary, "path of crushprob-dem (default: beside this program's build)");
    app.add_option("--reuse", o.reuse_dir, "analyse the runs already in DIR/nocrush and DIR/crush instead of simulating");
    app.add_option("--nocrush", o.nocrush_dir, "reuse this finished no-crush run directory");
    app.add_flag("--nocrush-only", o.nocrush_only,
                 "only the no-crush part (force pdfs and their fits); with --nocrush or --reuse it simulates nothing");
    app.add_option("--strain-max", o.strain_max, "axial strain at which the simulations stop")->capture_default_str();
    app.add_option("--threads", o.threads, "OpenMP threads of the DEM kernel")->capture_default_str();
}

/// crushprob-dem beside this program in the build tree (examples/figures → examples/dem).
inline std::string default_dem_binary(const char* argv0) {
    const fs::path self = fs::absolute(fs::path(argv0));
    const fs::path sibling = self.parent_path().parent_path() / "dem" / "crushprob-dem";
    return sibling.string();
}

/// The box of the paper (60 × 60 mm cross-section for 8943 spheres), scaled so that a
/// smaller sample keeps the paper's aspect ratio and so its active core (9 mm from the
/// loading walls).
inline double box_width(int particles) { return 0.060 * std::cbrt(double(particles) / 8943.0); }

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

/// The prepared sample every run of a figure starts from: beside a shared no-crush
/// run when there is one, so that both figures compress the very same sample.
inline std::string sample_state(const options& o) {
    const fs::path base = o.nocrush_dir.empty() ? fs::path(o.out_dir) : fs::path(o.nocrush_dir).parent_path();
    return (base / "sample.state").string();
}

/// Runs crushprob-dem into `dir` unless `dir` already holds a finished run.
inline void run_dem(const options& o, const std::string& dir, const std::string& crush, const std::string& snapshots) {
    if (fs::exists(fs::path(dir) / "series.csv") && fs::exists(fs::path(dir) / "done")) {
        std::cerr << "figures: reusing the finished run in " << dir << "\n";
        return;
    }
    fs::create_directories(dir);
    std::ostringstream cmd;
    // Spinning OpenMP threads starve each other on a shared machine; passive waits do not.
    cmd << "OMP_WAIT_POLICY=passive " << quoted(o.dem_binary) << " --particles " << o.particles << " --seed " << o.seed << " --width "
        << box_width(o.particles) << " --crush " << quoted(crush) << " --strain-max " << o.strain_max
        << " --threads " << o.threads << " --prepared " << quoted(sample_state(o))
        << " --out " << quoted(dir);
    if (!snapshots.empty()) cmd << " --snapshots-at-stress " << snapshots;
    std::cerr << "figures: " << cmd.str() << "\n";
    const int status = std::system(cmd.str().c_str());
    if (status != 0) throw std::runtime_error("figures: the DEM run into " + dir + " failed (status " + std::to_string(status) + ")");
    std::ofstream(fs::path(dir) / "done") << "finished\n";
}

/// A CSV table read by column name, with the line of any bad field in the message.
class table {
public:
    explicit table(const std::string& path) : path_(path) {
        std::ifstream in(path);
        if (!in) throw std::runtime_error("figures: cannot open " + path);
        std::string line;
        if (!std::getline(in, line)) throw std::runtime_error(path + ":1: missing header");
        header_ = split(line);
        std::size_t number = 1;
        while (std::getline(in, line)) {
            ++number;
            if (line.empty()) continue;
            auto fields = split(line);
            if (fields.size() != header_.size())
                throw std::runtime_error(path + ":" + std::to_string(number) + ": " + std::to_string(fields.size()) +
                                         " fields, the header has " + std::to_string(header_.size()));
            std::vector<double> row;
            for (std::size_t c = 0; c < fields.size(); ++c) {
                char* end = nullptr;
                const double v = std::strtod(fields[c].c_str(), &end);
                if (end == fields[c].c_str() || *end != '\0')
                    throw std::runtime_error(path + ":" + std::to_string(number) + ": column '" + header_[c] +
                                             "' is not a number: '" + fields[c] + "'");
                row.push_back(v);
            }
            rows_.push_back(std::move(row));
        }
    }
    std::vector<double> column(const std::string& name) const {
        for (std::size_t c = 0; c < header_.size(); ++c)
            if (header_[c] == name) {
                std::vector<double> out;
                for (const auto& r : rows_) out.push_back(r[c]);
                return out;
            }
        throw std::runtime_error(path_ + ": no column '" + name + "'");
    }
    std::size_t size() const { return rows_.size(); }

private:
    static std::vector<std::string> split(const std::string& line) {
        std::vector<std::string> out;
        std::stringstream ss(line);
        std::string field;
        while (std::getline(ss, field, ',')) out.push_back(field);
        return out;
    }
    std::string path_;
    std::vector<std::string> header_;
    std::vector<std::vector<double>> rows_;
};

/// The active particles of one snapshot: their maximum normal forces and radii.
struct snapshot {
    std::vector<double> max_forces;      // [N], active particles only
    std::vector<double> radii;           // [m], same order
    std::vector<double> contact_forces;  // [N], every particle–particle contact
    double mean_max_force = 0;           // F̄ [N]
};

inline snapshot read_snapshot(const std::string& dir, int k) {
    snapshot s;
    crushprob::io::particle_csv_reader particles(dir + "/particles_" + std::to_string(k) + ".csv");
    crushprob::io::particle_record p;
    while (particles.next(p)) {
        if (!p.active_flag || !p.max_normal_force)
            throw std::runtime_error(particles.path() + ": needs the active and max_normal_force_N columns");
        if (!*p.active_flag) continue;
        s.max_forces.push_back(*p.max_normal_force);
        s.radii.push_back(p.radius);
    }
    crushprob::io::contact_csv_reader contacts(dir + "/contacts_" + std::to_string(k) + ".csv");
    crushprob::io::contact_record c;
    while (contacts.next(c))
        if (!c.wall && c.normal_force > 0) s.contact_forces.push_back(c.normal_force);
    double sum = 0;
    for (double f : s.max_forces) sum += f;
    s.mean_max_force = s.max_forces.empty() ? 0 : sum / double(s.max_forces.size());
    if (!(s.mean_max_force > 0)) throw std::runtime_error(dir + ": snapshot " + std::to_string(k) + " has no loaded active particle");
    return s;
}

inline int snapshot_count(const std::string& dir) {
    int k = 0;
    while (fs::exists(fs::path(dir) / ("particles_" + std::to_string(k + 1) + ".csv"))) ++k;
    return k;
}

/// Writes CSV rows with a header; numbers with 10 significant digits.
class csv_writer {
public:
    csv_writer(const std::string& path, const std::string& header) : out_(path), path_(path) {
        if (!out_) throw std::runtime_error("figures: cannot write " + path);
        out_.precision(10);
        out_ << header << "\n";
    }
    template <class... T>
    void row(const T&... values) {
        std::size_t n = 0;
        ((out_ << (n++ ? "," : "") << values), ...);
        // Flushed row by row: gnuplot may read the file while this writer is still open.
        out_ << "\n" << std::flush;
    }
    const std::string& path() const { return path_; }

private:
    std::ofstream out_;
    std::string path_;
};

/// Runs a gnuplot script that writes a PNG; a missing gnuplot is reported, not fatal,
/// since the CSV files hold every number.
inline void plot(const std::string& script_path, const std::string& script) {
    std::ofstream(script_path) << script;
    const std::string cmd = "gnuplot " + quoted(script_path);
    if (std::system(cmd.c_str()) != 0) std::cerr << "figures: gnuplot failed on " << script_path << " (CSV files are complete)\n";
}

inline std::string png_header(const std::string& png, const std::string& title, int width = 1200, int height = 500) {
    return "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) +
           " font 'sans,10' noenhanced\nset output '" + png + "'\nset title \"" + title + "\"\nset key top right\nset grid\n" +
           "set datafile separator ','\n";
}

/// Figs. 4 and 5: axial stress and crush rate against strain, from the table
/// `crush_series::write_crush_rate` wrote to OUT/NAME_stress_crush_rate.csv.
inline void plot_stress_and_crush_rate(const std::string& out, const std::string& name, const std::string& title) {
    plot(out + name + ".gp", png_header(out + name + ".png", title, 900, 500) +
         "set xlabel 'axial strain'\nset ylabel 'axial stress [MPa]'\nset y2label 'crushes per unit strain'\nset y2tics\nset ytics nomirror\n"
         "plot '" + out + name + "_stress_crush_rate.csv' using 1:($2/1e6) with lines lw 2 title 'axial stress', '' using 1:3 axes x1y2 with impulses title 'crush rate'\n");
}

/// Counting binomial band: P ± 2 √(P(1−P)/N), the spread of a crushed fraction among N
/// independent grains.
inline double binomial_half_width(double p, double n) { return 2 * std::sqrt(std::max(p * (1 - p), 0.0) / n); }

/// Where a figure's two runs live: `--reuse DIR` analyses DIR/nocrush and DIR/crush,
/// `--nocrush DIR` shares a finished no-crush run, otherwise both go under --out.
struct run_dirs {
    std::string nocrush, crush;
};

inline run_dirs resolve_runs(options& o, const char* argv0) {
    if (o.dem_binary.empty()) o.dem_binary = default_dem_binary(argv0);
    fs::create_directories(o.out_dir);
    const std::string base = o.reuse_dir.empty() ? o.out_dir : o.reuse_dir;
    return {!o.nocrush_dir.empty() ? o.nocrush_dir : base + "/nocrush", base + "/crush"};
}

/// The columns of a crushing run's series.csv that the figures use.
struct crush_series {
    std::vector<double> strain, stress, mean_force, crushed, fraction;
    explicit crush_series(const std::string& dir) {
        const table t(dir + "/series.csv");
        strain = t.column("strain");
        stress = t.column("stress_axial_Pa");
        mean_force = t.column("F_mean_max_N");
        crushed = t.column("crushed");
        fraction = t.column("crushed_fraction_active");
    }
    std::size_t size() const { return strain.size(); }

    /// Axial stress and crushes per unit strain (the paper's Figs. 4 and 5).
    void write_crush_rate(const std::string& path) const;
    /// Crushed fraction of the active grains against F̄ (the simulation curve of Figs. 6 and 9).
    void write_simulation(const std::string& path) const;
};

/// The first crush, and the F̄ up to which the simulation stays inside the binomial
/// band of a prediction: from the first crush on, the simulated crushed fraction must
/// lie within P ± max(2√(P(1−P)/N), 1/N) at the running maximum of F̄.
struct agreement {
    double first_crush_force = NAN, first_crush_strain = NAN, agree_until = NAN;
};

template <class Predict>
agreement compare_with_prediction(const crush_series& s, double n_active, Predict&& probability_at) {
    agreement a;
    double running_max = 0;
    bool left_band = false;
    for (std::size_t r = 0; r < s.size(); ++r) {
        running_max = std::max(running_max, s.mean_force[r]);
        if (s.crushed[r] > 0 && std::isnan(a.first_crush_force)) {
            a.first_crush_force = running_max;
            a.first_crush_strain = s.strain[r];
        }
        if (!std::isnan(a.first_crush_force) && !left_band && std::isfinite(s.fraction[r])) {
            const double p = probability_at(running_max);
            const double half = std::max(binomial_half_width(p, n_active), 1.0 / n_active);
            if (std::abs(s.fraction[r] - p) > half)
                left_band = true;
            else
                a.agree_until = running_max;
        }
    }
    return a;
}

inline void crush_series::write_crush_rate(const std::string& path) const {
    csv_writer out(path, "strain,stress_axial_Pa,crushes_per_unit_strain");
    for (std::size_t r = 1; r < size(); ++r)
        out.row(strain[r], stress[r], (crushed[r] - crushed[r - 1]) / std::max(strain[r] - strain[r - 1], 1e-12));
}

inline void crush_series::write_simulation(const std::string& path) const {
    csv_writer out(path, "F_mean_N,crushed_fraction_active,crushed,strain");
    for (std::size_t r = 0; r < size(); ++r)
        if (std::isfinite(fraction[r])) out.row(mean_force[r], fraction[r], crushed[r], strain[r]);
}

}  // namespace figures

#endif

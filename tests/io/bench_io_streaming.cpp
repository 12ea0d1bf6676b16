// Streaming read + reduction throughput on 10 million contacts.
//
// Writes, once, a LAMMPS `dump local` snapshot (index, two ids, normal force,
// three tangential components: the layout of examples/lammps/in.compress,
// numbers printed with LAMMPS's default %g) and a bundled-kernel CSV table of
// the same contacts (nine columns), in the temp directory, then times reading
// them and reducing them to per-particle maxima. The particle table (built
// before timing) has one particle per three contacts (coordination 6).
// The files are removed at exit.
//
// Contact order: as LAMMPS writes a dump local, grouped by the owning atom,
// each paired with spatial neighbours; ids follow creation order on a
// 150^3 lattice, so a neighbour's id differs by about 1, 150 or 22500 (with
// some jitter). The `shuffled_table` variant adds the particles to the table
// in random order, so that every update of a maximum lands at a random place
// in memory: the cost of ids that carry no spatial order at all.
#include <crushprob/io/csv.hpp>
#include <crushprob/io/lammps.hpp>
#include <crushprob/io/reduce.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace crushprob::io;

constexpr std::size_t contact_count = 10'000'000;
constexpr std::size_t particle_count = (contact_count + 2) / 3;

fs::path work_dir() { return fs::temp_directory_path() / "crushprob_bench_io"; }

// Appends a double printed like printf's %.<digits>g.
void put(std::string& line, double value, int digits) {
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, digits);
    line.append(buffer, r.ptr);
}

void put(std::string& line, std::size_t value) {
    char buffer[24];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
    line.append(buffer, r.ptr);
}

struct generated_files {
    std::string dump, csv;
    std::uintmax_t dump_bytes = 0, csv_bytes = 0;
};

const generated_files& files() {
    static const generated_files made = [] {
        fs::create_directories(work_dir());
        generated_files out;
        out.dump = (work_dir() / "contacts.dump").string();
        out.csv = (work_dir() / "contacts.csv").string();
        std::FILE* dump = std::fopen(out.dump.c_str(), "wb");
        std::FILE* csv = std::fopen(out.csv.c_str(), "wb");
        std::fprintf(dump,
                     "ITEM: TIMESTEP\n100000\nITEM: NUMBER OF ENTRIES\n%zu\nITEM: BOX BOUNDS ff ff ff\n"
                     "0 0.06\n0 0.06\n0 0.072\n"
                     "ITEM: ENTRIES index c_ids[1] c_ids[2] c_pair[1] c_pair[2] c_pair[3] c_pair[4]\n",
                     contact_count);
        std::fputs("i,j,normal_force_N,tangential_force_N,overlap_m,branch_x_m,branch_y_m,branch_z_m,wall\n",
                   csv);
        std::mt19937_64 random(42);
        std::uniform_int_distribution<std::size_t> jitter(0, 3);
        const std::size_t neighbour_offset[3] = {1, 150, 22500};
        std::exponential_distribution<double> force(1.0 / 40.0);
        std::normal_distribution<double> unit(0.0, 1.0);
        std::string a, b;
        for (std::size_t k = 0; k < contact_count; ++k) {
            const std::size_t i = k / 3 + 1;
            const std::size_t j = (i - 1 + neighbour_offset[k % 3] + jitter(random)) % particle_count + 1;
            const double n = force(random);
            a.clear();
            b.clear();
            put(a, k + 1);
            a += ' ';
            put(a, i);
            a += ' ';
            put(a, j);
            for (double v : {n, 0.2 * n * unit(random), 0.2 * n * unit(random), 0.0}) {
                a += ' ';
                put(a, v, 6);
            }
            a += '\n';
            put(b, i);
            b += ',';
            put(b, j);
            for (double v : {n, 0.3 * n, n / 2e6, 0.003 * unit(random), 0.003 * unit(random),
                             0.003 * unit(random)}) {
                b += ',';
                put(b, v, 9);
            }
            b += ",0\n";
            std::fwrite(a.data(), 1, a.size(), dump);
            std::fwrite(b.data(), 1, b.size(), csv);
        }
        std::fclose(dump);
        std::fclose(csv);
        out.dump_bytes = fs::file_size(out.dump);
        out.csv_bytes = fs::file_size(out.csv);
        return out;
    }();
    return made;
}

particle_table make_table(bool shuffled) {
    std::vector<particle_id> ids(particle_count);
    for (std::size_t k = 0; k < particle_count; ++k) ids[k] = particle_id(k + 1);
    if (shuffled) {
        std::mt19937_64 random(7);
        std::shuffle(ids.begin(), ids.end(), random);
    }
    particle_table t;
    particle_record p;
    p.radius = 0.0015;
    for (particle_id id : ids) {
        p.id = id;
        t.add(p);
    }
    t.find(1);  // builds the direct lookup before timing
    return t;
}

const particle_table& table(bool shuffled) {
    static const particle_table ordered = make_table(false);
    if (!shuffled) return ordered;
    static const particle_table random_order = make_table(true);
    return random_order;
}

void report(benchmark::State& state, std::uintmax_t bytes, const particle_forces& forces) {
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(contact_count));
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
    state.counters["contacts"] = double(forces.particle_contacts);
}

void lammps_dump_read_and_reduce(benchmark::State& state) {
    const auto& f = files();
    const auto& t = table(state.range(0) != 0);
    lammps_local_columns columns;
    if (state.range(1) == 0) columns.tangential_vector = {"", "", ""};
    particle_forces forces;
    for (auto _ : state) {
        lammps_local_reader reader(f.dump, columns);
        reader.next_snapshot();
        forces = reduce_max_forces(reader, t);
        benchmark::DoNotOptimize(forces.particles.data());
    }
    report(state, f.dump_bytes, forces);
}

void kernel_csv_read_and_reduce(benchmark::State& state) {
    const auto& f = files();
    const auto& t = table(false);
    particle_forces forces;
    for (auto _ : state) {
        contact_csv_reader reader(f.csv, {state.range(0) != 0});
        forces = reduce_max_forces(reader, t);
        benchmark::DoNotOptimize(forces.particles.data());
    }
    report(state, f.csv_bytes, forces);
}

}  // namespace

BENCHMARK(lammps_dump_read_and_reduce)
    ->ArgNames({"shuffled_table", "tangential"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(kernel_csv_read_and_reduce)->Arg(0)->Arg(1)->ArgName("all_columns")->Unit(benchmark::kMillisecond)->Iterations(3);

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    std::error_code ignored;
    fs::remove_all(work_dir(), ignored);
    return 0;
}

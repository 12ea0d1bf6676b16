// The readers stream: reading and reducing a LAMMPS `dump local` takes memory
// proportional to the particles, not to the contacts (issue 6).
//
// A writer thread generates the dump into a named pipe (no disk, no page
// cache), the reader reduces it against a particle table, and the process's
// peak resident set (VmHWM) is taken after each of three passes: two over
// `contacts / 10` contacts, then one over `contacts`. The growth from the
// first to the second pass is what one pass costs whatever its size (0 in a
// plain build; under AddressSanitizer, whose quarantine does not reuse freed
// memory, the per-particle arrays of the pass, ~90 bytes per particle); the
// large pass may grow the peak by no more than that plus 8 MiB. Storing even
// 24 bytes per contact would add 24 * 0.9 * contacts bytes.
//
// Sizes (defaults 200 000 particles, 2 000 000 contacts) come from
// CRUSHPROB_STREAM_PARTICLES and CRUSHPROB_STREAM_CONTACTS; docs/lammps.md runs
// it at 10 million contacts under /usr/bin/time -v. The reading thread's CPU
// time for the large pass is printed (the writer runs on another thread).
#include <crushprob/io/lammps.hpp>
#include <crushprob/io/reduce.hpp>

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;
using namespace crushprob::io;

std::size_t from_env(const char* name, std::size_t fallback) {
    const char* text = std::getenv(name);
    if (!text || !*text) return fallback;
    return std::size_t(std::stoull(text));
}

/// Peak resident set of the process so far [bytes], from /proc/self/status.
std::size_t peak_resident_bytes() {
    std::ifstream status("/proc/self/status");
    std::string key;
    while (status >> key) {
        if (key == "VmHWM:") {
            std::size_t kib = 0;
            status >> kib;
            return kib * 1024;
        }
        std::string rest;
        std::getline(status, rest);
    }
    ADD_FAILURE() << "no VmHWM in /proc/self/status";
    return 0;
}

double thread_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void append(std::string& out, std::size_t value) {
    char buffer[24];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, r.ptr);
}

void append(std::string& out, double value) {
    char buffer[32];
    const auto r = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 6);
    out.append(buffer, r.ptr);
}

/// Writes one snapshot of `contacts` contacts among particles 1..`particles`
/// in the layout of examples/lammps/in.compress (index, two ids, normal force,
/// three tangential components), grouped by owning atom as LAMMPS writes them.
void write_dump(const std::string& path, std::size_t particles, std::size_t contacts) {
    std::FILE* out = std::fopen(path.c_str(), "wb");
    if (!out) return;  // the reader then fails to open and the test reports it
    std::fprintf(out,
                 "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ENTRIES\n%zu\nITEM: BOX BOUNDS ff ff ff\n"
                 "0 1\n0 1\n0 1\n"
                 "ITEM: ENTRIES index c_ids[1] c_ids[2] c_pair[1] c_pair[2] c_pair[3] c_pair[4]\n",
                 contacts);
    std::mt19937_64 random(11);
    std::exponential_distribution<double> force(1.0 / 40.0);
    const std::size_t per_particle = (contacts + particles - 1) / particles;
    std::string chunk;
    for (std::size_t k = 0; k < contacts; ++k) {
        const std::size_t i = k / per_particle % particles + 1;
        const std::size_t j = (i + 1 + k % 7) % particles + 1;
        const double n = force(random);
        append(chunk, k + 1);
        chunk += ' ';
        append(chunk, i);
        chunk += ' ';
        append(chunk, j);
        for (double v : {n, 0.1 * n, -0.2 * n, 0.0}) {
            chunk += ' ';
            append(chunk, v);
        }
        chunk += '\n';
        if (chunk.size() > (std::size_t(1) << 16)) {
            std::fwrite(chunk.data(), 1, chunk.size(), out);
            chunk.clear();
        }
    }
    std::fwrite(chunk.data(), 1, chunk.size(), out);
    std::fclose(out);
}

struct pass_result {
    std::size_t contacts = 0;
    double reader_cpu_seconds = 0;
};

/// Streams one generated dump through a pipe into the reduction.
pass_result reduce_through_pipe(const fs::path& pipe, const particle_table& table,
                                std::size_t contacts) {
    std::thread writer(write_dump, pipe.string(), table.size(), contacts);
    pass_result out;
    const double start = thread_cpu_seconds();
    {
        lammps_local_reader reader(pipe.string());
        EXPECT_TRUE(reader.next_snapshot());
        const particle_forces forces = reduce_max_forces(reader, table);
        out.contacts = forces.particle_contacts;
    }
    out.reader_cpu_seconds = thread_cpu_seconds() - start;
    writer.join();
    return out;
}

TEST(Streaming, PeakMemoryDoesNotGrowWithTheContacts) {
    const std::size_t particles = from_env("CRUSHPROB_STREAM_PARTICLES", 200000);
    const std::size_t contacts = from_env("CRUSHPROB_STREAM_CONTACTS", 2000000);
    ASSERT_GE(contacts, 10u);
    ASSERT_GE(particles, 10u);

    const fs::path dir = fs::temp_directory_path() /
                         ("crushprob_stream_memory_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path pipe = dir / "contacts.dump";
    ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0) << "mkfifo " << pipe;

    particle_table table;
    particle_record p;
    p.radius = 0.0015;
    for (std::size_t k = 1; k <= particles; ++k) {
        p.id = particle_id(k);
        table.add(p);
    }
    table.find(1);  // builds the direct lookup

    const pass_result first = reduce_through_pipe(pipe, table, contacts / 10);
    const std::size_t peak_first = peak_resident_bytes();
    const pass_result second = reduce_through_pipe(pipe, table, contacts / 10);
    const std::size_t peak_second = peak_resident_bytes();
    const pass_result large = reduce_through_pipe(pipe, table, contacts);
    const std::size_t peak_large = peak_resident_bytes();
    fs::remove_all(dir);

    EXPECT_EQ(first.contacts, contacts / 10);
    EXPECT_EQ(second.contacts, contacts / 10);
    EXPECT_EQ(large.contacts, contacts);
    const double mib = 1024.0 * 1024.0;
    const double per_pass = double(peak_second - peak_first) / mib;
    const double growth = double(peak_large - peak_second) / mib;
    std::printf("[stream] %zu particles: peak RSS %.1f MiB after %zu contacts, %.1f MiB after %zu "
                "more (one pass costs %.1f MiB), %.1f MiB after %zu (+%.1f MiB); reader thread "
                "%.3f s CPU for the %zu (%.1f ns/contact)\n",
                particles, double(peak_first) / mib, first.contacts, double(peak_second) / mib,
                second.contacts, per_pass, double(peak_large) / mib, large.contacts, growth,
                large.reader_cpu_seconds, large.contacts,
                1e9 * large.reader_cpu_seconds / double(large.contacts));
    EXPECT_LE(growth, per_pass + 8.0)
        << "the peak grew by " << growth << " MiB over " << large.contacts << " contacts, "
        << "a pass over " << second.contacts << " cost " << per_pass << " MiB";
}

}  // namespace

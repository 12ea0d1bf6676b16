// libFuzzer target: the contact-data readers of include/crushprob/io/ on
// arbitrary bytes.
//
// The first byte picks the reader (CSV contacts, CSV particles, LAMMPS dump
// local, LAMMPS dump atoms, LIGGGHTS pair/gran/local, LIGGGHTS
// wall/gran/local), the rest is the file. Each
// reader reads every snapshot and record, and the particle table is built
// from the particle readers. Allowed outcomes: the whole file read, or
// io::parse_error (malformed data), io::file_error, or invalid_parameter (a
// duplicate id in the particle table). Any other exception, and any crash or
// sanitizer report, fails.
//
// The readers open a path, so the bytes go to an in-memory file (memfd) named
// through /proc/self/fd: no disk traffic per execution.

#include <crushprob/io/csv.hpp>
#include <crushprob/io/lammps.hpp>
#include <crushprob/io/liggghts.hpp>
#include <crushprob/io/reduce.hpp>

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

/// One memfd for the whole run, rewritten for each input.
class memory_file {
public:
    memory_file() : fd_(memfd_create("crushprob_fuzz", 0)) {
        if (fd_ < 0) std::abort();
        path_ = "/proc/self/fd/" + std::to_string(fd_);
    }
    const std::string& write(const std::uint8_t* data, std::size_t size) {
        if (ftruncate(fd_, 0) != 0 || lseek(fd_, 0, SEEK_SET) != 0) std::abort();
        std::size_t done = 0;
        while (done < size) {
            const ssize_t n = ::write(fd_, data + done, size - done);
            if (n <= 0) std::abort();
            done += static_cast<std::size_t>(n);
        }
        return path_;
    }

private:
    int fd_;
    std::string path_;
};

template <class Reader, class Record>
void read_dump(Reader& reader) {
    Record record;
    while (reader.next_snapshot())
        while (reader.next(record)) {
        }
}

void read_all(unsigned selector, const std::string& path) {
    using namespace crushprob::io;
    switch (selector % 6) {
    case 0: {
        contact_csv_reader reader(path);
        contact_record record;
        while (reader.next(record)) {
        }
        break;
    }
    case 1: {
        particle_csv_reader reader(path);
        const particle_table table = read_particle_table(reader);
        (void)table;
        break;
    }
    case 2: {
        lammps_local_reader reader(path);
        read_dump<lammps_local_reader, contact_record>(reader);
        break;
    }
    case 3: {
        lammps_atom_reader reader(path);
        read_dump<lammps_atom_reader, particle_record>(reader);
        break;
    }
    case 4: {
        liggghts_local_reader reader(path, "cpgl", liggghts_layout::from_keywords({"pos", "id", "force"}));
        read_dump<liggghts_local_reader, contact_record>(reader);
        break;
    }
    default: {
        liggghts_local_reader reader(path, "cw", liggghts_layout::from_keywords({"pos", "id", "force"}),
                                     liggghts_contacts::wall);
        read_dump<liggghts_local_reader, contact_record>(reader);
        break;
    }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    static memory_file file;
    const std::string& path = file.write(data + 1, size - 1);
    try {
        read_all(data[0], path);
    } catch (const crushprob::io::parse_error&) {
    } catch (const crushprob::io::file_error&) {
    } catch (const crushprob::invalid_parameter&) {
    }
    return 0;
}

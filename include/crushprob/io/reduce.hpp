#ifndef CRUSHPROB_IO_REDUCE_HPP
#define CRUSHPROB_IO_REDUCE_HPP

/// \file
/// From contacts to the paper's statistics: the maximum normal contact force
/// on each particle, the active-region filter (Marketos & Bolton 2007, Sect. 2:
/// only particles more than 3 mean diameters from the top and bottom loading
/// walls are interrogated), the mean F̄ over active particles and the
/// normalised samples f = F / F̄ with their radii.
///
/// Memory is proportional to the number of particles: contacts are consumed
/// one at a time from any reader with `bool next(contact_record&)` and
/// `fail_at(contact_field, message)` (contact_csv_reader, lammps_local_reader,
/// liggghts_local_reader).

#include <crushprob/core/error.hpp>
#include <crushprob/io/csv.hpp>
#include <crushprob/io/records.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace crushprob {
namespace io {

/// The particles of one snapshot, found by id in constant time.
///
/// Ids that are compact (the usual 1..N of DEM engines) are looked up in a
/// direct table; sparse ids fall back to a hash map. The first find() after
/// an add() builds the direct table, so call find() once before sharing a
/// table between threads.
class particle_table {
public:
    /// Adds a particle; throws invalid_parameter on a duplicate id or a
    /// non-positive radius (file readers report duplicates with their line first).
    void add(const particle_record& particle) {
        crushprob::detail::require_positive("particle_table", "radius", particle.radius);
        const auto [it, fresh] = index_.emplace(particle.id, particles_.size());
        if (!fresh)
            throw invalid_parameter("crushprob: particle_table: parameter 'id' must be unique, got " +
                                    std::to_string(particle.id) + " twice");
        particles_.push_back(particle);
        min_id_ = std::min(min_id_, particle.id);
        max_id_ = std::max(max_id_, particle.id);
        dense_ready_ = false;
    }

    /// The position of `id` in particles(), if present.
    std::optional<std::size_t> find(particle_id id) const {
        if (!dense_ready_) build_dense();
        if (use_dense_) {
            if (id < min_id_ || id > max_id_) return std::nullopt;
            const std::int32_t k = dense_[std::size_t(id - min_id_)];
            if (k < 0) return std::nullopt;
            return std::size_t(k);
        }
        const auto it = index_.find(id);
        if (it == index_.end()) return std::nullopt;
        return it->second;
    }

    /// The particles in the order they were added.
    const std::vector<particle_record>& particles() const noexcept { return particles_; }
    /// Number of particles.
    std::size_t size() const noexcept { return particles_.size(); }
    /// Mean radius [m]; throws invalid_parameter on an empty table.
    double mean_radius() const {
        if (particles_.empty())
            throw invalid_parameter("crushprob: particle_table: mean_radius of an empty table");
        double sum = 0;
        for (const auto& p : particles_) sum += p.radius;
        return sum / double(particles_.size());
    }

private:
    void build_dense() const {
        const std::size_t n = particles_.size();
        // A direct table pays off (and stays proportional to the particles)
        // when the id range is at most a few times the particle count.
        use_dense_ = n > 0 && n < std::size_t(std::numeric_limits<std::int32_t>::max()) &&
                     double(max_id_) - double(min_id_) < 4.0 * double(n) + 1024.0;
        dense_.clear();
        if (use_dense_) {
            dense_.assign(std::size_t(max_id_ - min_id_) + 1, -1);
            for (std::size_t k = 0; k < n; ++k)
                dense_[std::size_t(particles_[k].id - min_id_)] = std::int32_t(k);
        }
        dense_ready_ = true;
    }

    std::vector<particle_record> particles_;
    std::unordered_map<particle_id, std::size_t> index_;
    particle_id min_id_ = std::numeric_limits<particle_id>::max();
    particle_id max_id_ = std::numeric_limits<particle_id>::min();
    mutable std::vector<std::int32_t> dense_;
    mutable bool use_dense_ = false;
    mutable bool dense_ready_ = false;
};

/// Reads every particle of a particle reader (or of the current snapshot of
/// a lammps_atom_reader) into a table.
template <class ParticleReader>
particle_table read_particle_table(ParticleReader& reader) {
    particle_table table;
    particle_record particle;
    while (reader.next(particle)) table.add(particle);
    return table;
}

/// What the reduction knows of one particle.
struct particle_summary {
    particle_id id = 0;           ///< identifier
    double radius = 0;            ///< radius [m]
    vector3 position{};           ///< centre [m]
    double max_normal_force = 0;  ///< largest normal force of its contacts [N]; 0 with no contact
    std::size_t contacts = 0;     ///< number of contacts counted (walls included)
    bool active = true;           ///< inside the active region (true until a filter says otherwise)
};

/// The per-particle summary of one snapshot.
struct particle_forces {
    std::vector<particle_summary> particles;  ///< in the order of the particle table
    std::size_t particle_contacts = 0;        ///< particle–particle contacts consumed
    std::size_t wall_contacts = 0;            ///< particle–wall contacts consumed
};

/// Accumulates the maximum normal contact force of every particle of a table.
/// A particle–particle contact counts for both ends, a wall contact for its
/// particle. The maximum is over the signed normal forces, starting from 0,
/// so a particle with only (damping-induced) tensile contacts has F = 0.
class max_force_accumulator {
public:
    /// Starts from the particles of `table` with no contact.
    explicit max_force_accumulator(const particle_table& table)
        : table_(table), max_force_(table.size(), 0.0), contacts_(table.size(), 0) {}

    /// Consumes every contact `source` still has (for a dump: the rest of the
    /// current snapshot). An id absent from the table fails at its column.
    template <class ContactSource>
    void add_all(ContactSource& source) {
        contact_record c;
        while (source.next(c)) {
            const auto a = table_.find(c.i);
            if (!a) source.fail_at(contact_field::i, unknown(c.i));
            if (c.wall) {
                add_one(*a, c.normal_force);
                ++wall_contacts_;
                continue;
            }
            const auto b = table_.find(c.j);
            if (!b) source.fail_at(contact_field::j, unknown(c.j));
            add_one(*a, c.normal_force);
            add_one(*b, c.normal_force);
            ++particle_contacts_;
        }
    }

    /// Adds one contact that comes from no file (for example the wall contacts
    /// of lammps_atom_reader); throws invalid_parameter on an unknown id.
    void add(const contact_record& c) {
        const auto a = table_.find(c.i);
        if (!a) throw invalid_parameter("crushprob: max_force_accumulator: " + unknown(c.i));
        if (c.wall) {
            add_one(*a, c.normal_force);
            ++wall_contacts_;
            return;
        }
        const auto b = table_.find(c.j);
        if (!b) throw invalid_parameter("crushprob: max_force_accumulator: " + unknown(c.j));
        add_one(*a, c.normal_force);
        add_one(*b, c.normal_force);
        ++particle_contacts_;
    }

    /// The per-particle summary of the contacts added so far.
    particle_forces result() const {
        particle_forces out;
        out.particle_contacts = particle_contacts_;
        out.wall_contacts = wall_contacts_;
        out.particles.reserve(table_.size());
        const auto& particles = table_.particles();
        for (std::size_t k = 0; k < particles.size(); ++k)
            out.particles.push_back(particle_summary{particles[k].id, particles[k].radius,
                                                     particles[k].position, max_force_[k],
                                                     contacts_[k], true});
        return out;
    }

private:
    static std::string unknown(particle_id id) {
        return "particle id " + std::to_string(id) + " is not in the particle table";
    }
    void add_one(std::size_t k, double force) {
        max_force_[k] = std::max(max_force_[k], force);
        ++contacts_[k];
    }

    // Two slim arrays rather than a vector of summaries: contacts arrive in
    // no particular id order, so the per-contact updates hit memory at
    // random and the working set must stay small enough for the cache.
    const particle_table& table_;
    std::vector<double> max_force_;
    std::vector<std::uint32_t> contacts_;
    std::size_t particle_contacts_ = 0;
    std::size_t wall_contacts_ = 0;
};

/// The reduction in one call: the maximum force of every particle of
/// `table` over all contacts `source` still has.
template <class ContactSource>
particle_forces reduce_max_forces(ContactSource& source, const particle_table& table) {
    max_force_accumulator accumulator(table);
    accumulator.add_all(source);
    return accumulator.result();
}

/// The paper's active region: particles whose centre lies farther than
/// `margin` from both loading walls, the walls being planes normal to `axis`.
struct active_region {
    int axis = 2;             ///< 0, 1 or 2 for x, y, z: the loading direction
    double lower_wall = 0;    ///< position of the lower loading wall along axis [m]
    double upper_wall = 0;    ///< position of the upper loading wall along axis [m]
    double margin = 0;        ///< required distance of a centre from each wall [m]

    /// Checks the parameters: axis in {0, 1, 2}, finite lower < upper, margin ≥ 0.
    active_region(int axis_, double lower, double upper, double margin_)
        : axis(axis_), lower_wall(lower), upper_wall(upper), margin(margin_) {
        crushprob::detail::require_in_closed_range("active_region", "axis", axis, 0, 2);
        crushprob::detail::require_ordered("active_region", "lower_wall", lower_wall, "upper_wall", upper_wall);
        crushprob::detail::require_non_negative("active_region", "margin", margin);
    }

    /// Walls at the extent of the particles along `axis` (the lowest bottom
    /// and highest top of a sphere, which touch the walls in a compressed
    /// sample) and a margin of `mean_diameters` mean particle diameters
    /// (the paper's 3 diameters, 9 mm for radii in [1, 2] mm).
    static active_region from_extent(const particle_table& table, int axis,
                                     double mean_diameters = 3.0) {
        crushprob::detail::require_in_closed_range("active_region", "axis", axis, 0, 2);
        crushprob::detail::require_non_negative("active_region", "mean_diameters", mean_diameters);
        double lower = std::numeric_limits<double>::infinity();
        double upper = -lower;
        for (const auto& p : table.particles()) {
            lower = std::min(lower, p.position[std::size_t(axis)] - p.radius);
            upper = std::max(upper, p.position[std::size_t(axis)] + p.radius);
        }
        return active_region(axis, lower, upper, mean_diameters * 2.0 * table.mean_radius());
    }

    /// Whether a centre [m] lies in the region.
    bool contains(const vector3& centre) const {
        const double x = centre[std::size_t(axis)];
        return x - lower_wall > margin && upper_wall - x > margin;
    }
};

/// Marks each particle active or not according to `region`; returns the
/// number of active particles.
inline std::size_t apply_active_region(particle_forces& forces, const active_region& region) {
    std::size_t count = 0;
    for (auto& p : forces.particles) {
        p.active = region.contains(p.position);
        count += p.active ? 1 : 0;
    }
    return count;
}

/// The paper's normalised sample: f = F / F̄ and the radius of each active particle.
struct normalised_forces {
    double mean_max_force = 0;       ///< F̄, mean of F over the active particles [N]
    std::vector<double> f;           ///< F / F̄ of each active particle [-]
    std::vector<double> radius;      ///< radius of the same particle [m]
    std::vector<particle_id> id;     ///< id of the same particle
};

/// F̄: the mean maximum normal force over the active particles [N]. Particles
/// without contact (rattlers) count with F = 0, as every particle of the
/// region does in the paper's statistics. Throws invalid_parameter when no
/// particle is active or F̄ is not positive.
inline double mean_max_force(const particle_forces& forces) {
    double sum = 0;
    std::size_t count = 0;
    for (const auto& p : forces.particles)
        if (p.active) {
            sum += p.max_normal_force;
            ++count;
        }
    if (count == 0)
        throw invalid_parameter("crushprob: mean_max_force: no particle is active");
    const double mean = sum / double(count);
    crushprob::detail::require_positive("mean_max_force", "mean of the maximum forces", mean);
    return mean;
}

/// The samples the fits and the empirical force model take: f = F / F̄ and
/// the radius of each active particle.
inline normalised_forces normalise(const particle_forces& forces) {
    normalised_forces out;
    out.mean_max_force = mean_max_force(forces);
    for (const auto& p : forces.particles)
        if (p.active) {
            out.f.push_back(p.max_normal_force / out.mean_max_force);
            out.radius.push_back(p.radius);
            out.id.push_back(p.id);
        }
    return out;
}

}  // namespace io
}  // namespace crushprob

#endif

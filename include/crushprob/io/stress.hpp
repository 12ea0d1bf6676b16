#ifndef CRUSHPROB_IO_STRESS_HPP
#define CRUSHPROB_IO_STRESS_HPP

/// \file
/// The average (Love–Weber) stress of a particle assembly from its contacts,
///
///     σ_ab = (1/V) Σ_c F^c_a l^c_b ,
///
/// with l^c the branch vector from particle i to particle j (or to the wall
/// contact point) and F^c the force that i exerts on the other body:
/// N^c l^c/|l^c| plus, when the record carries it (LAMMPS dumps do), minus
/// the tangential force on i. Records with the normal force only (the CSV
/// tables, LIGGGHTS without force vectors) give the normal part alone, which
/// is exact for frictionless contacts and a few per cent low with friction.
/// Compressive stress is positive.

#include <crushprob/core/error.hpp>
#include <crushprob/io/detail/fields.hpp>
#include <crushprob/io/reduce.hpp>
#include <crushprob/io/records.hpp>

#include <array>
#include <string>

namespace crushprob {
namespace io {

/// Sets `contact.branch` from the centres in `table` (minimum image across
/// the periodic axes of `box`); a wall contact must already carry its branch.
/// Throws invalid_parameter on an unknown id.
inline void attach_branch(contact_record& contact, const particle_table& table,
                          const box_bounds& box) {
    if (contact.wall) {
        if (!contact.branch)
            throw invalid_parameter("crushprob: attach_branch: a wall contact needs its branch vector");
        return;
    }
    const auto a = table.find(contact.i);
    const auto b = table.find(contact.j);
    if (!a || !b)
        throw invalid_parameter("crushprob: attach_branch: particle id " +
                                std::to_string(a ? contact.j : contact.i) +
                                " is not in the particle table");
    contact.branch = detail::minimum_image(table.particles()[*a].position,
                                           table.particles()[*b].position, box);
}

/// Sums Σ F_a l_b over contacts; stress() divides by a volume.
class love_weber_stress {
public:
    /// Adds one contact, which must carry its branch vector [m].
    void add(const contact_record& contact) {
        if (!contact.branch)
            throw invalid_parameter("crushprob: love_weber_stress: contact without branch vector");
        const vector3& l = *contact.branch;
        const double length = detail::norm(l);
        if (!(length > 0)) return;  // coincident centres carry no direction
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) moment_[a][b] += contact.normal_force * l[a] * l[b] / length;
        if (contact.tangential_on_i) {
            const vector3& t = *contact.tangential_on_i;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) moment_[a][b] -= t[a] * l[b];
        }
        branch_length_sum_ += length;
        ++count_;
    }

    /// σ_ab = moment_ab / V [Pa] for the volume `volume` [m³] > 0.
    std::array<std::array<double, 3>, 3> stress(double volume) const {
        crushprob::detail::require_positive("love_weber_stress", "volume", volume);
        auto s = moment_;
        for (auto& row : s)
            for (auto& v : row) v /= volume;
        return s;
    }

    /// Σ F_a l_b [N m].
    const std::array<std::array<double, 3>, 3>& moment() const noexcept { return moment_; }
    /// Σ |l| over the contacts added [m].
    double branch_length_sum() const noexcept { return branch_length_sum_; }
    /// Number of contacts added.
    std::size_t count() const noexcept { return count_; }

private:
    std::array<std::array<double, 3>, 3> moment_{};
    double branch_length_sum_ = 0;
    std::size_t count_ = 0;
};

}  // namespace io
}  // namespace crushprob

#endif

#ifndef CRUSHPROB_DEM_CONTACT_LAW_HPP
#define CRUSHPROB_DEM_CONTACT_LAW_HPP

/// \file
/// The linear contact law of the kernel, as one inline function shared by the
/// time-stepping loop and the tests, so the tests exercise the code that runs.

#include <cmath>

namespace crushprob::dem {

/// Which dissipation the kernel applies.
enum class damping_mode {
    /// PFC local damping: per component, F_d = -alpha |F| sign(v) on every
    /// particle's unbalanced force, and the same on its moment.
    local,
    /// Viscous dashpots in every contact, F = -m_eff gamma v_rel, as LAMMPS
    /// `pair gran/hooke/history` with its gamma_n and gamma_t.
    viscous,
};

/// Material and contact parameters (Table 1 of the paper by default).
///
/// Ball–ball and ball–wall springs are the two springs in series, as in PFC:
/// k = k1 k2 / (k1 + k2). With Table 1's 4e6 N/m for balls and walls every
/// contact therefore has an effective normal and shear stiffness of 2e6 N/m.
struct contact_law {
    double ball_normal_stiffness = 4e6;  ///< N/m, one ball's spring
    double ball_shear_stiffness = 4e6;   ///< N/m
    double wall_normal_stiffness = 4e6;  ///< N/m
    double wall_shear_stiffness = 4e6;   ///< N/m (unused while wall friction is 0)
    double ball_friction = 0.5;          ///< Coulomb coefficient of a ball–ball contact
    double wall_friction = 0.0;          ///< only 0 is implemented: walls are frictionless
    double density = 2650.0;             ///< kg/m^3
    damping_mode damping = damping_mode::local;
    double local_damping = 0.7;            ///< alpha of the local damping, in [0, 1)
    double viscous_normal_rate = 0.0;      ///< gamma_n [1/s] of the viscous mode
    double viscous_tangential_rate = 0.0;  ///< gamma_t [1/s] of the viscous mode
};

inline double in_series(double k1, double k2) { return k1 * k2 / (k1 + k2); }

/// Effective stiffnesses and friction of the two kinds of contact.
struct effective_contact {
    double ball_normal = 0, ball_shear = 0, ball_friction = 0;
    double wall_normal = 0;
    double viscous_normal_rate = 0, viscous_tangential_rate = 0;

    explicit effective_contact(const contact_law& law)
        : ball_normal(in_series(law.ball_normal_stiffness, law.ball_normal_stiffness)),
          ball_shear(in_series(law.ball_shear_stiffness, law.ball_shear_stiffness)),
          ball_friction(law.ball_friction),
          wall_normal(in_series(law.ball_normal_stiffness, law.wall_normal_stiffness)) {
        if (law.damping == damping_mode::viscous) {
            viscous_normal_rate = law.viscous_normal_rate;
            viscous_tangential_rate = law.viscous_tangential_rate;
        }
    }
};

/// What a ball–ball contact needs from the two particles: the unit normal n
/// from i to j, the overlap, the velocity of j's surface relative to i's at the
/// contact point, the reduced mass (only for viscous damping) and the timestep.
struct contact_kinematics {
    double nx, ny, nz;
    double overlap;
    double vx, vy, vz;
    double reduced_mass;
    double dt;
};

/// The result: force on particle i (j gets the opposite), the normal force
/// magnitude (positive in compression) and c = n x F_t, from which the
/// torques follow: tau_i = R_i c, tau_j = R_j c.
struct contact_force {
    double fx, fy, fz;
    double normal;
    double cx, cy, cz;
};

/// Linear spring-dashpot in the normal direction, incremental tangential
/// spring with a Coulomb limit. `shear` is the tangential displacement of j
/// relative to i accumulated while in contact; it is first turned into the
/// current tangent plane (keeping its length, as LAMMPS does, so that a contact
/// that rolls keeps its stored force), then incremented by v_t dt, then capped.
inline contact_force ball_contact(const effective_contact& k, const contact_kinematics& c,
                                  double shear[3]) {
    const double vn = c.vx * c.nx + c.vy * c.ny + c.vz * c.nz;
    const double vtx = c.vx - vn * c.nx, vty = c.vy - vn * c.ny, vtz = c.vz - vn * c.nz;
    const double normal =
        k.ball_normal * c.overlap - c.reduced_mass * k.viscous_normal_rate * vn;

    double sx = shear[0], sy = shear[1], sz = shear[2];
    const double sn = sx * c.nx + sy * c.ny + sz * c.nz;
    if (sn != 0.0) {
        const double before = sx * sx + sy * sy + sz * sz;
        sx -= sn * c.nx;
        sy -= sn * c.ny;
        sz -= sn * c.nz;
        const double lost = sn * sn;  // before - after
        if (lost < 1e-4 * before) {
            // The normal turns by a tiny angle per step: sqrt(before/after)
            // = 1 + lost/(2 before) to within (lost/before)^2 < 1e-8 relative,
            // and saves a square root and a division on the hot path.
            const double keep_length = 1.0 + 0.5 * lost / before;
            sx *= keep_length;
            sy *= keep_length;
            sz *= keep_length;
        } else {
            const double after = sx * sx + sy * sy + sz * sz;
            if (after > 0.0) {
                const double keep_length = std::sqrt(before / after);
                sx *= keep_length;
                sy *= keep_length;
                sz *= keep_length;
            }
        }
    }
    sx += vtx * c.dt;
    sy += vty * c.dt;
    sz += vtz * c.dt;

    const double dashpot = c.reduced_mass * k.viscous_tangential_rate;
    double ftx = k.ball_shear * sx + dashpot * vtx;
    double fty = k.ball_shear * sy + dashpot * vty;
    double ftz = k.ball_shear * sz + dashpot * vtz;
    const double limit = k.ball_friction * std::fabs(normal);
    const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
    if (ft2 > limit * limit) {
        // Sliding: the force sits on the Coulomb cone and the spring is reset
        // to what that force implies, so unloading starts from the cone.
        const double scale = limit / std::sqrt(ft2);
        ftx *= scale;
        fty *= scale;
        ftz *= scale;
        sx = (ftx - dashpot * vtx) / k.ball_shear;
        sy = (fty - dashpot * vty) / k.ball_shear;
        sz = (ftz - dashpot * vtz) / k.ball_shear;
    }
    shear[0] = sx;
    shear[1] = sy;
    shear[2] = sz;

    contact_force out;
    out.normal = normal;
    out.fx = -normal * c.nx + ftx;
    out.fy = -normal * c.ny + fty;
    out.fz = -normal * c.nz + ftz;
    out.cx = c.ny * ftz - c.nz * fty;
    out.cy = c.nz * ftx - c.nx * ftz;
    out.cz = c.nx * fty - c.ny * ftx;
    return out;
}

}  // namespace crushprob::dem

#endif

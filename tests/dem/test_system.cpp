// Whole-system properties: conservation, determinism, history across
// neighbour-list rebuilds, output that does not perturb, crushing, preparation.
#include "dem_test_support.hpp"

#include "dem/output.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>

namespace dem = crushprob::dem;
using dem_test::cube;

namespace {

/// 5 x 5 x 5 spheres on a lattice with random velocities, far from the walls.
std::vector<dem::particle_spec> gas_cluster(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1, 1), radius(1e-3, 1.5e-3);
    std::vector<dem::particle_spec> p;
    std::int64_t id = 0;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            for (int k = 0; k < 5; ++k) {
                dem::particle_spec s;
                s.id = id++;
                s.radius = radius(rng);
                s.x = (i - 2) * 3.2e-3, s.y = (j - 2) * 3.2e-3, s.z = (k - 2) * 3.2e-3;
                s.vx = 2 * unit(rng), s.vy = 2 * unit(rng), s.vz = 2 * unit(rng);
                s.wx = 100 * unit(rng), s.wy = 100 * unit(rng), s.wz = 100 * unit(rng);
                p.push_back(s);
            }
    return p;
}

bool same_state(const dem::simulation& a, const dem::simulation& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a.id(i) != b.id(i) || a.x(i) != b.x(i) || a.y(i) != b.y(i) || a.z(i) != b.z(i) || a.vx(i) != b.vx(i) ||
            a.wz(i) != b.wz(i) || a.max_normal_force(i) != b.max_normal_force(i))
            return false;
    return true;
}

double total_tangential_force(const dem::simulation& sim) {
    double sum = 0;
    for (const auto& c : sim.contacts()) sum += c.tangential_force;
    return sum;
}

}  // namespace

TEST(System, MomentumIsConservedInAClosedBoxWithViscousContacts) {
    dem::contact_law law;
    law.damping = dem::damping_mode::viscous;
    law.viscous_normal_rate = 2000;
    law.viscous_tangential_rate = 1000;
    dem::run_settings run;
    run.timestep = 1e-7;
    dem::simulation sim(gas_cluster(3), cube(0.05), law, run);
    const auto p0 = sim.momentum();
    double scale = 0;
    for (std::size_t i = 0; i < sim.size(); ++i)
        scale += sim.mass(i) * std::sqrt(sim.vx(i) * sim.vx(i) + sim.vy(i) * sim.vy(i) + sim.vz(i) * sim.vz(i));
    std::size_t contacts_seen = 0;
    for (int block = 0; block < 400; ++block) {
        sim.run(20);
        for (const auto& c : sim.contacts()) {
            ASSERT_EQ(c.wall, 0) << "a sphere reached a wall; momentum is then not conserved";
            ++contacts_seen;
        }
    }
    ASSERT_GT(contacts_seen, 50u) << "the spheres must actually collide for this test to mean anything";
    const auto p1 = sim.momentum();
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(p1[a], p0[a], 1e-12 * scale) << "component " << a;
    for (std::size_t i = 0; i < sim.size(); ++i) {
        ASSERT_TRUE(std::isfinite(sim.x(i)) && std::isfinite(sim.vx(i)) && std::isfinite(sim.wx(i)));
    }
    EXPECT_LT(sim.kinetic_energy(), 0.99 * dem::simulation(gas_cluster(3), cube(0.05), law, run).kinetic_energy());
}

TEST(System, ResultsDoNotDependOnTheThreadCount) {
    auto sample = dem_test::small_jammed_sample(400, 0.02, 5, 1);
    dem::run_settings run;
    run.timestep = sample->timestep();
    run.threads = 1;
    dem::simulation one(sample->particles(), sample->walls(), sample->law(), run);
    run.threads = 2;
    dem::simulation two(sample->particles(), sample->walls(), sample->law(), run);
    for (auto* sim : {&one, &two}) {
        sim->set_wall_velocity(dem::z_min, 0.2);
        sim->set_wall_velocity(dem::z_max, -0.2);
        sim->run(500);
    }
    ASSERT_GT(one.coordination(), 3.0);
    EXPECT_TRUE(same_state(one, two));
}

namespace {
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Every field of two checkpoints, bit for bit (memcmp, so -0 differs from 0).
bool same_checkpoint(const dem::simulation::checkpoint& a, const dem::simulation::checkpoint& b) {
    bool same = std::memcmp(&a.walls, &b.walls, sizeof a.walls) == 0 && a.steps == b.steps &&
                a.builds == b.builds && same_bits(a.particles, b.particles) && same_bits(a.pair_first, b.pair_first) &&
                same_bits(a.pair_j, b.pair_j) && same_bits(a.history, b.history) && same_bits(a.result, b.result);
    for (auto field : {&dem::simulation::checkpoint::ax, &dem::simulation::checkpoint::ay,
                       &dem::simulation::checkpoint::az, &dem::simulation::checkpoint::alx,
                       &dem::simulation::checkpoint::aly, &dem::simulation::checkpoint::alz,
                       &dem::simulation::checkpoint::max_normal_force})
        same = same && same_bits(a.*field, b.*field);
    return same;
}
}  // namespace

// The vector loops (chosen at run time: AVX2, and the same code for
// AVX-512VL) and the portable ones give the same bits, on 1 and 2 threads, in
// both damping modes. Random shear springs, neither tangent to the contact
// nor small, put lanes into every branch of the contact law in the first
// steps: the exact rescale of a spring whose contact turned by more than
// 1e-2 rad, sliding, and open pairs whose spring must be forgotten.
TEST(System, VectorLoopsGiveTheSameBitsAsThePortableOnes) {
    auto sample = dem_test::small_jammed_sample(400, 0.02, 5, 1);
    dem::simulation::checkpoint state = sample->save_checkpoint();
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> unit(-1, 1);
    for (auto& h : state.history)
        for (double& s : h.s) s = 2e-5 * unit(rng);
    int vector_runs = 0;
    for (const dem::damping_mode mode : {dem::damping_mode::local, dem::damping_mode::viscous}) {
        dem::contact_law law = sample->law();
        law.damping = mode;
        law.viscous_normal_rate = 2e5;
        law.viscous_tangential_rate = 1e5;
        dem::run_settings portable;
        portable.timestep = sample->timestep();
        portable.vector_loops = dem::vector_isa::portable;
        dem::simulation reference(state, law, portable);
        ASSERT_EQ(reference.vector_loops(), dem::vector_isa::portable);
        reference.set_wall_velocity(dem::z_min, 0.2);
        reference.set_wall_velocity(dem::z_max, -0.2);
        reference.run(30);
        ASSERT_GT(reference.coordination(), 3.0);
        for (const dem::vector_isa isa : {dem::vector_isa::avx2, dem::vector_isa::avx512})
            for (const int threads : {1, 2}) {
                dem::run_settings vector = portable;
                vector.vector_loops = isa;
                vector.threads = threads;
                dem::simulation sim(state, law, vector);
                if (sim.vector_loops() != isa) continue;  // the CPU has not got it
                ++vector_runs;
                sim.set_wall_velocity(dem::z_min, 0.2);
                sim.set_wall_velocity(dem::z_max, -0.2);
                sim.run(30);
                EXPECT_TRUE(same_checkpoint(reference.save_checkpoint(), sim.save_checkpoint()))
                    << "damping mode " << int(mode) << ", vector loops " << int(isa) << ", threads " << threads;
            }
    }
    if (vector_runs == 0) GTEST_SKIP() << "this CPU has no AVX2: only the portable loops run here";
}

// run(N) fuses one step's gather and half-kick with the next step's drift inside
// one parallel region; step() is the unfused form. Both must give the same bits,
// across rebuilds (a small skin forces several).
TEST(System, FusedRunOfStepsEqualsSingleSteps) {
    auto sample = dem_test::small_jammed_sample(400, 0.02, 5, 1);
    dem::run_settings run;
    run.timestep = sample->timestep();
    run.threads = 2;
    run.skin = 2e-5;
    dem::simulation fused(sample->particles(), sample->walls(), sample->law(), run);
    dem::simulation single(sample->particles(), sample->walls(), sample->law(), run);
    for (auto* sim : {&fused, &single}) {
        sim->set_wall_velocity(dem::z_min, 0.2);
        sim->set_wall_velocity(dem::z_max, -0.2);
    }
    fused.run(300);
    for (int s = 0; s < 300; ++s) single.step();
    ASSERT_GT(fused.neighbour_list_builds(), 2);
    ASSERT_GT(fused.coordination(), 3.0);
    EXPECT_EQ(fused.neighbour_list_builds(), single.neighbour_list_builds());
    EXPECT_TRUE(same_state(fused, single));
}

TEST(System, ShearHistorySurvivesNeighbourListRebuilds) {
    // The same loaded sample stepped with a skin that forces a rebuild (and
    // a re-sort of the particles) almost every step, and with a normal skin.
    auto sample = dem_test::small_jammed_sample(400, 0.02, 11);
    const auto particles = sample->particles();
    dem::run_settings often, rarely;
    often.timestep = rarely.timestep = sample->timestep();
    often.skin = 1e-9;
    rarely.skin = 1e-4;
    dem::simulation a(particles, sample->walls(), sample->law(), often);
    dem::simulation b(particles, sample->walls(), sample->law(), rarely);
    for (auto* sim : {&a, &b}) {
        sim->set_wall_velocity(dem::z_min, 0.2);
        sim->set_wall_velocity(dem::z_max, -0.2);
        sim->run(300);
    }
    ASSERT_GT(a.neighbour_list_builds(), b.neighbour_list_builds() + 100);
    const double ta = total_tangential_force(a), tb = total_tangential_force(b);
    ASSERT_GT(tb, 0.0);
    // Losing the springs at each rebuild would reset them to one step's
    // increment; kept, the two runs differ only by summation order.
    EXPECT_NEAR(ta, tb, 1e-6 * tb);
    EXPECT_NEAR(a.wall_stress_axial(), b.wall_stress_axial(), 1e-6 * b.wall_stress_axial());
}

TEST(System, WritingOutputDoesNotChangeTheRun) {
    auto sample = dem_test::small_jammed_sample(300, 0.018, 13);
    const auto particles = sample->particles();
    dem::run_settings run;
    run.timestep = sample->timestep();
    dem::simulation quiet(particles, sample->walls(), sample->law(), run);
    dem::simulation noisy(particles, sample->walls(), sample->law(), run);
    const std::string dir = ::testing::TempDir();
    for (auto* sim : {&quiet, &noisy}) {
        sim->set_wall_velocity(dem::z_min, 0.2);
        sim->set_wall_velocity(dem::z_max, -0.2);
    }
    for (int n = 0; n < 500; ++n) {
        quiet.step();
        noisy.step();
        if (n % 50 == 0) {
            dem::write_particles_csv(noisy, dir + "/dem_particles.csv");
            dem::write_contacts_csv(noisy, dir + "/dem_contacts.csv");
            (void)noisy.love_weber_stress();
            (void)noisy.unbalanced_ratio();
            (void)noisy.elastic_energy();
        }
    }
    EXPECT_TRUE(same_state(quiet, noisy));
    std::remove((dir + "/dem_particles.csv").c_str());
    std::remove((dir + "/dem_contacts.csv").c_str());
}

namespace {
bool same_positions_and_velocities(const dem::simulation& a, const dem::simulation& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a.id(i) != b.id(i) || a.x(i) != b.x(i) || a.y(i) != b.y(i) || a.z(i) != b.z(i) || a.vx(i) != b.vx(i) ||
            a.vy(i) != b.vy(i) || a.vz(i) != b.vz(i) || a.wx(i) != b.wx(i) || a.wy(i) != b.wy(i) ||
            a.wz(i) != b.wz(i) || a.max_normal_force(i) != b.max_normal_force(i))
            return false;
    return a.walls().position == b.walls().position;
}
}  // namespace

TEST(System, SaveAndRestoreContinuesBitForBit) {
    // A loaded sample under compression, with sliding contacts and crushing:
    // N steps straight against N/2, save, load, N/2.
    auto sample = dem_test::small_jammed_sample(400, 0.02, 19);
    dem::run_settings run;
    run.timestep = sample->timestep();
    run.threads = 2;  // the loaded simulation gets its own thread count; results do not depend on it
    constexpr std::int64_t half = 600;
    const double margin = 6e-3;
    std::vector<double> forces;
    for (std::size_t i = 0; i < sample->size(); ++i)
        if (sample->in_crush_zone(i)) forces.push_back(sample->max_normal_force(i));
    std::sort(forces.begin(), forces.end());
    // After the prepared sample relaxes, its largest force in the zone is
    // ~0.89 of the initial one: a grain or so crushes early in the run.
    const std::vector<double> strengths(sample->size(), 0.885 * forces.back());
    auto start = [&](dem::simulation& sim) {
        sim.set_crushing(strengths, margin);
        sim.set_wall_velocity(dem::z_min, 0.2);
        sim.set_wall_velocity(dem::z_max, -0.2);
    };
    dem::simulation straight = *sample;
    start(straight);
    straight.run(2 * half);

    dem::simulation first = *sample;
    start(first);
    first.run(half);
    ASSERT_GT(first.crushed_count(), 0) << "the saved state must have lost particles, to cover removal";
    const std::string path = ::testing::TempDir() + "/dem_split.state";
    dem::save_state(first, path);
    auto resumed = dem::load_state(path, first.law(), run);
    resumed->set_crushing(strengths, margin);
    resumed->run(half);
    EXPECT_TRUE(same_positions_and_velocities(straight, *resumed));
    EXPECT_EQ(resumed->steps_taken(), straight.steps_taken());
    EXPECT_EQ(resumed->crushed_count(), straight.crushed_count());
    EXPECT_EQ(resumed->neighbour_list_builds(), straight.neighbour_list_builds());

    // What the test guards against: the same split with the particles only
    // (fresh shear springs, as format-1 state files did) is not the same run.
    dem::simulation fresh(first.particles(), first.walls(), first.law(), run);
    fresh.set_crushing(strengths, margin);
    fresh.run(half);
    EXPECT_FALSE(same_positions_and_velocities(straight, fresh));
    std::remove(path.c_str());
}

TEST(System, InconsistentCheckpointIsRejected) {
    auto sample = dem_test::small_jammed_sample(100, 0.014, 23);
    dem::run_settings run;
    run.timestep = sample->timestep();
    auto c = sample->save_checkpoint();
    ASSERT_FALSE(c.pair_j.empty());
    c.pair_j.front() = 0;  // not a later particle than the row's
    try {
        dem::simulation bad(c, sample->law(), run);
        ADD_FAILURE() << "an inconsistent checkpoint was accepted";
    } catch (const dem::invalid_configuration& e) {
        EXPECT_NE(std::string(e.what()).find("pair_j"), std::string::npos) << e.what();
    }
    c = sample->save_checkpoint();
    c.history.pop_back();
    EXPECT_THROW(dem::simulation(c, sample->law(), run), dem::invalid_configuration);
}

TEST(System, ParticlesReachingTheirStrengthInTheZoneAreRemovedAtOnce) {
    auto sim = dem_test::small_jammed_sample(600, 0.022, 17);
    const double margin = 9e-3;
    // Strength: just below the largest force in the zone, so a few particles
    // crush in the next step; particles outside the zone above that force
    // must survive.
    double threshold = 0;
    std::set<std::int64_t> strong_outside;
    sim->set_crushing(std::vector<double>(sim->size(), std::numeric_limits<double>::infinity()), margin);
    std::vector<double> zone_forces;
    for (std::size_t i = 0; i < sim->size(); ++i)
        if (sim->in_crush_zone(i)) zone_forces.push_back(sim->max_normal_force(i));
    std::sort(zone_forces.begin(), zone_forces.end());
    ASSERT_GT(zone_forces.size(), 20u);
    threshold = zone_forces[zone_forces.size() - 4];
    for (std::size_t i = 0; i < sim->size(); ++i)
        if (!sim->in_crush_zone(i) && sim->max_normal_force(i) > threshold) strong_outside.insert(sim->id(i));
    ASSERT_FALSE(strong_outside.empty()) << "the test needs strong particles outside the zone";

    const std::size_t before = sim->size();
    sim->set_crushing(std::vector<double>(before, threshold), margin);
    sim->step();
    const auto events = sim->take_crush_events();
    ASSERT_GE(events.size(), 1u);
    EXPECT_EQ(sim->size(), before - events.size());
    EXPECT_EQ(sim->crushed_count(), static_cast<std::int64_t>(events.size()));
    std::set<std::int64_t> remaining;
    for (std::size_t i = 0; i < sim->size(); ++i) remaining.insert(sim->id(i));
    for (const auto& e : events) {
        EXPECT_GE(e.force, e.strength);
        EXPECT_EQ(remaining.count(e.id), 0u) << "crushed particle " << e.id << " still present";
        EXPECT_EQ(strong_outside.count(e.id), 0u) << "particle " << e.id << " crushed outside the zone";
    }
    for (std::int64_t id : strong_outside) EXPECT_EQ(remaining.count(id), 1u);
    EXPECT_TRUE(sim->take_crush_events().empty());
}

TEST(Preparation, PorosityAndDeterminism) {
    dem::preparation_settings prep = dem_test::small_preparation(300, 0.018, 3000, 0);
    // Grown fast and not settled: far from equilibrium, so keep the first packing.
    prep.max_prepared_stress = std::numeric_limits<double>::infinity();
    prep.seed = 21;
    auto a = dem::prepare_sample(prep, nullptr);
    auto b = dem::prepare_sample(prep, nullptr);
    prep.seed = 22;
    auto c = dem::prepare_sample(prep, nullptr);
    EXPECT_NEAR(dem::porosity(*a), 0.448, 0.005);
    EXPECT_TRUE(same_state(*a, *b));
    EXPECT_FALSE(same_state(*a, *c));
    double r_min = 1, r_max = 0;
    for (std::size_t i = 0; i < a->size(); ++i) r_min = std::min(r_min, a->radius(i)), r_max = std::max(r_max, a->radius(i));
    EXPECT_GE(r_min, 1e-3 * (1 - 1e-12));
    EXPECT_LE(r_max, 2e-3 * (1 + 1e-12));
    EXPECT_GT(r_max - r_min, 0.9e-3);  // 300 uniform draws span most of [1, 2] mm
}

TEST(Preparation, SmallSampleReachesThePaperPorosityAtNearZeroStress) {
    // 500 spheres in a 24 mm box: radius expansion with friction 0.5 jams it
    // at 6 MPa before the spheres reach full size; preparation grows it again
    // with less friction until the packing is at near-zero stress (here at
    // friction 0.1, docs/dem.md).
    const dem::preparation_settings prep = dem_test::small_preparation(500, 0.024, 10000, 10000);
    auto sim = dem::prepare_sample(prep, nullptr);
    EXPECT_NEAR(dem::porosity(*sim), 0.448, 0.005);
    EXPECT_LT(sim->wall_stress_axial(), prep.max_prepared_stress);
    // Near the edge of jamming rather than a loose gas: under compression it
    // carries 10 kPa before its porosity has left the band.
    sim->set_wall_velocity(dem::z_min, 0.2);
    sim->set_wall_velocity(dem::z_max, -0.2);
    while (sim->wall_stress_axial() < 1e4 && dem::porosity(*sim) > 0.3) sim->run(100);
    EXPECT_GT(dem::porosity(*sim), 0.448 - 0.005) << "jammed only at axial stress " << sim->wall_stress_axial();
}

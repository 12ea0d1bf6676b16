// A consumer of the installed package: finds crushprob with find_package and
// computes the paper's Eq. 8 at F̄ = 40 N from the installed crushprob/paper.hpp.
#include <crushprob/crushprob.hpp>

#include <cmath>
#include <cstdio>

int main() {
    const auto scene = crushprob::paper::eq8_scene();
    const auto p = crushprob::crush_probability(scene, 40.0);
    std::printf("P(40 N) = %.15g (valid: %d)\n", p.value, int(p.valid));
    // shared/paper/NOTES.md: 5.9440861665464e-7
    return std::abs(p.value / 5.9440861665464e-7 - 1) < 1e-12 && p.valid ? 0 : 1;
}

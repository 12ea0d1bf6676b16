#ifndef CRUSHPROB_STRENGTH_DEPENDENCE_HPP
#define CRUSHPROB_STRENGTH_DEPENDENCE_HPP

/// \file
/// How a strength model depends on the grain radius; the composition reads it
/// at compile time to decide which integrals a scene needs.

namespace crushprob {

/// The dependence of a strength model on grain size.
enum class strength_dependence {
    /// h(Φ): the same strength distribution for every grain size.
    none,
    /// h(Φ | R): a distribution whose members take a trailing radius R [m].
    conditional_on_radius,
    /// Φ(R): no randomness left once the radius is known (Eq. 14), so the
    /// strength integral drops out of P(F̄) (Eq. 15).
    deterministic_given_radius
};

}  // namespace crushprob

#endif

#ifndef CRUSHPROB_CORE_COMPENSATED_SUM_HPP
#define CRUSHPROB_CORE_COMPENSATED_SUM_HPP

/// \file
/// A sum that carries the rounding error of its additions (Knuth's TwoSum):
/// the result is as if summed in twice the precision, then rounded once.
///
/// Eq. 13's value is a sum of some 2000 weighted evaluations: summed plainly,
/// the roundings of the partial sums gave errors up to 4.0e-16 against 50
/// digits at the paper's scene, where nested GSL quadrature reaches 2.2e-16;
/// compensated, 1.5e-16 (docs/performance.md). Each addition costs six
/// operations instead of one, but only the running sum is a dependency chain,
/// so the loops it sits in (bound by their evaluations) barely slow down.

namespace crushprob {
namespace detail {

/// Sum of the values added, with the error of each rounding carried in a
/// correction that is added once at the end. Needs round-to-nearest arithmetic
/// without reassociation (-ffast-math would fold it back into a plain sum).
template <class Real>
class compensated_sum {
public:
    compensated_sum() = default;
    explicit compensated_sum(const Real& first) : sum_(first) {}

    void add(const Real& x) {
        // TwoSum: sum_ + x = rounded + (the exact rounding error below), with no
        // assumption on which of the two is larger.
        const Real rounded = sum_ + x;
        const Real x_part = rounded - sum_;
        correction_ += (sum_ - (rounded - x_part)) + (x - x_part);
        sum_ = rounded;
    }

    Real value() const { return sum_ + correction_; }

private:
    Real sum_ = 0, correction_ = 0;
};

}  // namespace detail
}  // namespace crushprob

#endif

// The translation unit that builds the tests' precompiled header
// (crushprob_test_pch.hpp).
namespace crushprob_test {
int precompiled_header_translation_unit();
}

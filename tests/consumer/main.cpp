// A consumer of the installed package: finds crushprob with find_package and uses it.
#include <crushprob/crushprob.hpp>

#include <cstdio>

int main() {
    try {
        crushprob::detail::require_positive("consumer", "beta", -1.0);
    } catch (const crushprob::invalid_parameter& e) {
        std::printf("%s\n", e.what());
        return 0;
    }
    return 1;
}

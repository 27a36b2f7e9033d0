#include "core/team.hpp"

#if defined(__linux__)
#include <sched.h>
#endif

namespace rbcsph {

int SpinBarrier::cores() noexcept {
    static const int n = [] {
#if defined(__linux__)
        cpu_set_t set;
        CPU_ZERO(&set);
        if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
#endif
        const unsigned c = std::thread::hardware_concurrency();
        return c == 0 ? 1 : static_cast<int>(c);
    }();
    return n;
}

}  // namespace rbcsph

#include "app/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace rbcsph::app {

Progress::Progress() : start_(std::chrono::steady_clock::now()) {
    const char* env = std::getenv("RBCSPH_PROGRESS");
    tty_ = (env && std::strcmp(env, "1") == 0) || ::isatty(STDERR_FILENO);
}

void Progress::update(double fraction, double simTime) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = fraction > 1e-9 ? el * (1.0 - fraction) / fraction : 0.0;
    if (tty_) {
        std::fprintf(stderr, "\r  %5.1f %%  t = %.4g s  elapsed %6.1f s  ETA %6.1f s   ", 100.0 * fraction, simTime, el,
                     eta);
        if (fraction >= 1.0) std::fprintf(stderr, "\n");
    } else {
        const int dec = static_cast<int>(fraction * 10.0);
        if (dec != lastDecile_) {
            lastDecile_ = dec;
            std::fprintf(stderr, "  %5.1f %%  t = %.4g s  elapsed %.1f s  ETA %.1f s\n", 100.0 * fraction, simTime, el,
                         eta);
        }
    }
    std::fflush(stderr);
}

}  // namespace rbcsph::app

#pragma once
/// \file Progress line with ETA on stderr (only when stderr is a terminal or RBCSPH_PROGRESS=1;
/// otherwise one line every 10 % so logs stay short).
#include <chrono>

namespace rbcsph::app {

class Progress {
public:
    Progress();
    /// fraction in [0, 1]; simTime in s.
    void update(double fraction, double simTime);

private:
    std::chrono::steady_clock::time_point start_;
    bool tty_;
    int lastDecile_ = -1;
};

}  // namespace rbcsph::app

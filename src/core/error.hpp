#pragma once
/// \file The two error channels (STYLE.md habit 7).
///  - UserError: bad input (file, key, value, what was expected). One line, exit code 2.
///  - InstabilityError: the run became unphysical (NaN, particle out of domain, ...). Exit code 3.
///  - RBCSPH_CHECK*: invariants of the code itself; failure prints both operands and aborts via
///    InternalError (a bug, never the user's fault).
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace rbcsph {

/// Exit codes of the rbcsph program.
enum ExitCode : int {
    kExitOk = 0,
    kExitInternal = 1,
    kExitUserError = 2,
    kExitInstability = 3,
    kExitInterrupted = 130,  ///< SIGINT/SIGTERM: a checkpoint was written, resume with --resume
};

/// A run stopped by SIGINT or SIGTERM after writing its checkpoint.
class Interrupted : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Bad input: the message is one line that names the file, the key, the value and the constraint.
class UserError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The simulation left its validity domain; the message names the check, step, time and particles.
/// The guards also give the check, step and particle as fields (for the Python module's
/// exception attributes); a message alone leaves them empty, -1 and -1.
class InstabilityError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
    InstabilityError(const std::string& message, std::string check, long long step, long long particle = -1)
        : std::runtime_error(message), check_(std::move(check)), step_(step), particle_(particle) {}
    /// The guard that tripped, e.g. "density outside its band" ("" if not given).
    const std::string& check() const noexcept { return check_; }
    /// The step at which it tripped (-1 if not given).
    long long step() const noexcept { return step_; }
    /// The stable id of the particle named in the message (-1 if none).
    long long particle() const noexcept { return particle_; }

private:
    std::string check_;
    long long step_ = -1;
    long long particle_ = -1;
};

/// A broken invariant of the code (a bug).
class InternalError : public std::logic_error {
public:
    using std::logic_error::logic_error;
};

namespace detail {
template <class A, class B>
[[noreturn]] void checkFailed(const char* expr, const A& a, const B& b, const char* file, int line) {
    std::ostringstream os;
    os << file << ':' << line << ": CHECK failed: " << expr << " (" << a << " vs " << b << ")";
    throw InternalError(os.str());
}
[[noreturn]] inline void checkFailed(const char* expr, const char* file, int line) {
    std::ostringstream os;
    os << file << ':' << line << ": CHECK failed: " << expr;
    throw InternalError(os.str());
}
}  // namespace detail

}  // namespace rbcsph

#define RBCSPH_CHECK(cond) \
    do { if (!(cond)) ::rbcsph::detail::checkFailed(#cond, __FILE__, __LINE__); } while (0)
#define RBCSPH_CHECK_OP(a, op, b)                                                              \
    do {                                                                                       \
        const auto& rbcsph_a_ = (a);                                                           \
        const auto& rbcsph_b_ = (b);                                                           \
        if (!(rbcsph_a_ op rbcsph_b_))                                                         \
            ::rbcsph::detail::checkFailed(#a " " #op " " #b, rbcsph_a_, rbcsph_b_, __FILE__,   \
                                          __LINE__);                                           \
    } while (0)
#define RBCSPH_CHECK_LT(a, b) RBCSPH_CHECK_OP(a, <, b)
#define RBCSPH_CHECK_LE(a, b) RBCSPH_CHECK_OP(a, <=, b)
#define RBCSPH_CHECK_EQ(a, b) RBCSPH_CHECK_OP(a, ==, b)
#define RBCSPH_CHECK_GT(a, b) RBCSPH_CHECK_OP(a, >, b)
#define RBCSPH_CHECK_GE(a, b) RBCSPH_CHECK_OP(a, >=, b)

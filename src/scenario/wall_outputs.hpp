#pragma once
/// \file The outputs of a scene's [[wall]] bodies (walls.hpp), which do not assume a flat
/// channel: walls.csv and the guard "fluid inside a wall" (WallsObserver); the azimuthal velocity
/// of Taylor-Couette flow against A r + B / r and its start-up (AnnulusProfiles); the flux
/// through cross-sections of a periodic vessel against lubrication theory (SectionFlux).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/annulus.hpp"
#include "analysis/section_flux.hpp"
#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"
#include "scenario/channel.hpp"
#include "scenario/run_output.hpp"

namespace rbcsph::scenario {

/// walls.csv (the wall particles as laid, written with the first frame of a new run), the guard
/// "fluid inside a wall" at every sample (a fluid particle more than half a spacing inside a
/// solid: InstabilityError, exit 3), and the walls' keys in summary.json.
class WallsObserver final : public RunObserver {
public:
    WallsObserver(const ChannelCase& c, Real gap, const std::filesystem::path& dir, const io::Checkpoint* resume);
    void sample(const sim::Simulation& s) override;
    void frame(const sim::Simulation& s) override;
    void save(io::Checkpoint& c) const override;
    void summarise(const sim::Simulation& s, io::Json& j) const override;

private:
    const ChannelCase& c_;
    Real gap_;
    std::filesystem::path dir_;
    bool written_;
    Real deepest_ = 0;  ///< deepest a fluid particle has been inside a wall, over the samples (m)
};

/// Taylor-Couette flow (fluid between two concentric circles): at every frame the fluid's
/// azimuthal velocity in radial bins of one spacing (annulus_profiles.csv) against the start-up
/// reference (analysis::AnnulusStartup) and the steady A r + B / r, their L2/Linf errors relative
/// to the peak wall speed; the final profile (annulus_profile.csv); the errors in summary.json.
class AnnulusProfiles final : public RunObserver {
public:
    AnnulusProfiles(const ChannelCase& c, const Annulus& a, const std::filesystem::path& dir,
                    const io::Checkpoint* resume);
    void frame(const sim::Simulation& s) override;
    void finish(const sim::Simulation& s) override;
    void save(io::Checkpoint& c) const override;
    void summarise(const sim::Simulation& s, io::Json& j) const override;
    std::string headline() const override;

private:
    const ChannelCase& c_;
    Annulus a_;
    analysis::TaylorCouette tc_;
    analysis::AnnulusStartup startup_;
    int bins_;
    std::filesystem::path dir_;
    io::CsvWriter profiles_;
    std::vector<Real> times_, startL2_, startLinf_, steadyL2_, steadyLinf_;
};

/// The flux through the vertical cross-sections x_k = (k + 1/2) dx of a periodic vessel driven
/// by a body force (analysis::sectionFlux) at every frame (flux.csv, with the gap there), its
/// time average over the frames of the second half of the run per section (the history is kept,
/// and checkpointed, so that a run extended to a later end averages its own second half), and
/// the lubrication-theory flux.
class SectionFlux final : public RunObserver {
public:
    SectionFlux(const ChannelCase& c, const std::filesystem::path& dir, const io::Checkpoint* resume);
    void frame(const sim::Simulation& s) override;
    void save(io::Checkpoint& c) const override;
    void summarise(const sim::Simulation& s, io::Json& j) const override;
    std::string headline() const override;

private:
    struct Averages {
        std::vector<Real> mean;  ///< per section
        Real all = 0;            ///< over the sections
        Real spread = 0;         ///< max |mean_k / all - 1|
        Real spreadLast = 0;     ///< the same at the last frame alone
        std::size_t frames = 0;
    };
    Averages averages() const;
    const ChannelCase& c_;
    std::vector<Real> x_, gap_;
    Real lubrication_ = 0;
    io::CsvWriter csv_;
    std::vector<Real> times_;    ///< frame times
    std::vector<Real> history_;  ///< Q of every section at every frame, frame after frame
};

}  // namespace rbcsph::scenario

// `gap_filler`: removes glitches (samples no hand can produce), then bridges short tracking gaps
// (linear position, Slerp orientation) and splits the path at long ones, reporting both.
#include <mimic/gap_filler/gap_fill.hpp>
#include <mimic/plugin.hpp>

namespace {

class GapFiller : public mimic::Stage {
 public:
  using Options = mimic::trajectory::GapFillOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("gap_filler")
        .doc(
            "removes glitches (speed, acceleration or jerk beyond a hand's) and reports them, "
            "then fills gaps of lost poses up to max_gap_s (linear position, Slerp orientation); "
            "a longer gap splits the path and is reported with its span");
    s.input<mimic::Trajectory>("trajectory");
    s.output<mimic::Trajectory>("trajectory");
    s.bind("max_gap_s", &Options::max_gap_s)
        .unit("s")
        .range(0, 3600)
        .doc("longest gap that is bridged");
    s.bind("period_s", &Options::period_s)
        .unit("s")
        .range(0, 10)
        .doc("sample period; 0 = median time step");
    // The glitch limits live in GlitchOptions, the base of Options.
    auto glitch = [&s](const char* name, auto mimic::trajectory::GlitchOptions::*member) {
      using M = std::remove_reference_t<decltype(Options{}.*member)>;
      return s.bind(name, static_cast<M Options::*>(member));
    };
    glitch("reject_glitches", &Options::enabled)
        .doc("remove samples no hand can produce before the gaps are filled");
    glitch("max_speed_mm_s", &Options::max_speed_mm_s)
        .unit("mm/s")
        .range(1, 1e6)
        .doc("human limit: speed (minimum-jerk fast reach 3 m/s, ISO 13855 2 m/s)");
    glitch("max_acceleration_mm_s2", &Options::max_acceleration_mm_s2)
        .unit("mm/s^2")
        .range(1, 1e8)
        .doc("human limit: acceleration (minimum-jerk fast reach 37 m/s^2)");
    glitch("max_jerk_mm_s3", &Options::max_jerk_mm_s3)
        .unit("mm/s^3")
        .range(1, 1e12)
        .doc("human limit: jerk (minimum-jerk fast reach 1540 m/s^3)");
    glitch("glitch_noise_mm", &Options::noise_mm)
        .unit("mm")
        .range(0, 100)
        .doc("tracking noise per axis the limits allow for (5 sigma of each difference)");
    glitch("max_glitch_s", &Options::max_glitch_s)
        .unit("s")
        .range(0, 10)
        .doc("longest run of samples removed as one glitch; a longer step is a jump (split)");
    glitch("glitch_window_s", &Options::glitch_window_s)
        .unit("s")
        .range(0.01, 3600)
        .doc("window of the glitch share test");
    glitch("max_glitch_share", &Options::max_glitch_share)
        .range(0, 1)
        .doc("more implausible samples than this share of a window: the span is refused");
  }
  GapFiller(const mimic::StageContext&, const Options& o) : opt_(o) {}
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    mimic::trajectory::GlitchReport glitches;
    const auto clean =
        mimic::trajectory::reject_glitches(in.packet.get<mimic::Trajectory>(), opt_, glitches);
    std::vector<std::string> warnings = glitches.messages();
    auto tr = mimic::trajectory::fill_gaps(clean, opt_, warnings);
    for (const auto& w : warnings) out.warn(w);
    out.emit("trajectory", mimic::Packet::make(std::move(tr), in.packet.frame(), in.packet.t_s()));
  }

 private:
  Options opt_;
};

}  // namespace

MIMIC_PLUGIN("gap_filler", "removes glitches, bridges short tracking gaps, splits at long ones") {
  registrar.add_stage<GapFiller>();
}

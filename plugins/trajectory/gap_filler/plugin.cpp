// `gap_filler`: bridges short tracking gaps (linear position, Slerp orientation) and splits the
// path at long ones, reporting their time spans.
#include <mimic/gap_filler/gap_fill.hpp>
#include <mimic/plugin.hpp>

namespace {

class GapFiller : public mimic::Stage {
 public:
  using Options = mimic::trajectory::GapFillOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("gap_filler")
        .doc(
            "fills gaps of lost poses up to max_gap_s (linear position, Slerp orientation); a "
            "longer gap splits the path and is reported with its span");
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
  }
  GapFiller(const mimic::StageContext&, const Options& o) : opt_(o) {}
  void process(const mimic::Input& in, mimic::Emitter& out) override {
    std::vector<std::string> warnings;
    auto tr = mimic::trajectory::fill_gaps(in.packet.get<mimic::Trajectory>(), opt_, warnings);
    for (const auto& w : warnings) out.warn(w);
    out.emit("trajectory", mimic::Packet::make(std::move(tr), in.packet.frame(), in.packet.t_s()));
  }

 private:
  Options opt_;
};

}  // namespace

MIMIC_PLUGIN("gap_filler", "bridges short tracking gaps, splits at long ones") {
  registrar.add_stage<GapFiller>();
}

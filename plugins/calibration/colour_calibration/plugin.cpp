// colour_calibration stage (thesis §5.2.2.1): collects blob hues while one colour at a time is lit
// (an io_event "lit_colour" with the colour index as value marks each change; -1 or any other
// value means "all lit" and is not sampled), fits per-camera class intervals at end of stream and
// writes a copy of the rig calibration with them (camera_<i>_hue_classes).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <mimic/marker_model.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/packets/io_event.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>

#include "colour_calibration.hpp"

namespace {

using namespace mimic;
namespace cc = mimic::colour_calibration;

class ColourCalibration : public Stage {
 public:
  static void declare(StageSpec& s) {
    s.name("colour_calibration")
        .doc(
            "fits per-camera hue intervals of the marker's colour classes from blobs seen while "
            "one colour at a time is lit (thesis §5.2.2.1, Fig. 5.9) and writes them into a copy "
            "of the rig calibration; overlapping classes are reported as warnings");
    s.input<BlobSet>("blobs", "blobs of the calibration run (their hue_deg is sampled)");
    s.input<IoEvent>("io", "I/O events; 'lit_colour' (value: colour index) says what is lit");
    s.required("output", ParamType::path)
        .doc("the calibrated copy of the rig calibration (OpenCV YAML)");
    s.optional("samples_csv", ParamType::path)
        .doc("also write every sample: camera,colour,hue_deg,t_s");
    s.string("signal", "lit_colour").doc("name of the io_event that carries the lit colour index");
    s.real("margin_deg", 10.0)
        .range(0, 60)
        .unit("deg")
        .doc("grown on each side of a class's sample range, at most half-way to the next class");
    s.real("outlier_deg", 90.0)
        .range(1, 180)
        .unit("deg")
        .doc("samples farther from their class's circular mean are left out (and counted)");
    s.integer("min_samples", 20)
        .range(1, 1000000)
        .doc(
            "a colour with fewer samples in a camera keeps the marker's default interval "
            "(warning)");
    s.integer("min_area_px", 0)
        .range(0, 1000000)
        .unit("px")
        .doc("only blobs at least this large are sampled (0: all)");
    s.resource("rig", "rig_calibration").doc("the calibration to copy");
    s.resource("marker", "marker_model").doc("the colour set");
  }

  explicit ColourCalibration(const StageContext& ctx)
      : rig_(ctx.resource<RigCalibration>("rig")),
        marker_(ctx.resource<MarkerModel>("marker")),
        output_(ctx.params.string("output")),
        signal_(ctx.params.string("signal")),
        min_area_(static_cast<int>(ctx.params.integer("min_area_px"))) {
    if (ctx.params.has("samples_csv")) samples_csv_ = ctx.params.string("samples_csv");
    opt_.margin_deg = ctx.params.real("margin_deg");
    opt_.outlier_deg = ctx.params.real("outlier_deg");
    opt_.min_samples = static_cast<int>(ctx.params.integer("min_samples"));
  }

  void process(const Input& in, Emitter&) override {
    if (in.packet.holds<IoEvent>()) {
      const auto& e = in.packet.get<IoEvent>();
      if (e.signal == signal_) events_.push_back(e);
      return;
    }
    const auto& set = in.packet.get<BlobSet>();
    for (size_t c = 0; c < set.cameras.size(); ++c) {
      if (!set.cameras[c].ok) continue;
      for (const auto& b : set.cameras[c].blobs)
        if (b.area_px >= min_area_) raw_.push_back({set.t_s, static_cast<int>(c), b.hue_deg});
    }
    cameras_ = std::max(cameras_, static_cast<int>(set.cameras.size()));
  }

  void finish(Emitter& out) override {
    // Label each sample with the colour lit at its time (the two inputs arrive independently, so
    // this happens once both have ended).
    std::sort(events_.begin(), events_.end(),
              [](const IoEvent& a, const IoEvent& b) { return a.t_s < b.t_s; });
    const int nc = static_cast<int>(marker_->colours.size());
    std::vector<cc::HueSample> samples;
    std::vector<double> times;
    for (const auto& r : raw_) {
      auto it = std::upper_bound(events_.begin(), events_.end(), r.t_s + 1e-9,
                                 [](double t, const IoEvent& e) { return t < e.t_s; });
      if (it == events_.begin()) continue;  // nothing said yet
      const int colour = static_cast<int>(std::lround(std::prev(it)->value));
      if (colour < 0 || colour >= nc) continue;  // all lit, or unknown
      samples.push_back({r.camera, colour, r.hue_deg});
      times.push_back(r.t_s);
    }
    if (events_.empty())
      throw std::runtime_error("colour_calibration: no '" + signal_ +
                               "' event arrived on input 'io', so no blob can be given a colour; "
                               "run the synthetic rig's colour_calibration scenario or send the "
                               "lit colour index as that event");
    const int cams = std::max(cameras_, static_cast<int>(rig_->cameras.size()));
    const cc::Result res = cc::fit(samples, cams, *marker_, opt_);
    for (const auto& w : res.warnings) out.warn(w);
    RigCalibration copy = *rig_;
    copy.hue_classes = res.classes;
    copy.hue_classes.resize(copy.cameras.size());
    write_rig_calibration(copy, output_);
    if (!samples_csv_.empty()) {
      std::ofstream f(samples_csv_);
      if (!f) throw std::runtime_error("colour_calibration: cannot write '" + samples_csv_ + "'");
      f << "camera,colour,hue_deg,t_s\n";
      char line[128];
      for (size_t i = 0; i < samples.size(); ++i) {
        std::snprintf(line, sizeof line, "%d,%s,%.3f,%.4f\n", samples[i].camera,
                      marker_->colours[samples[i].colour].name.c_str(), samples[i].hue_deg,
                      times[i]);
        f << line;
      }
    }
    std::fprintf(stderr, "colour_calibration: %zu samples, %zu overlapping class pairs; wrote %s\n",
                 samples.size(), res.overlaps.size(), output_.c_str());
    for (size_t c = 0; c < res.classes.size(); ++c)
      for (size_t k = 0; k < res.classes[c].size(); ++k)
        std::fprintf(stderr, "  camera %zu %-7s [%6.1f, %6.1f] deg  (%d samples)\n", c,
                     res.classes[c][k].colour.c_str(), res.classes[c][k].hue_min_deg,
                     res.classes[c][k].hue_max_deg, res.fits[c][k].samples);
  }

 private:
  struct Raw {
    double t_s;
    int camera;
    double hue_deg;
  };
  std::shared_ptr<const RigCalibration> rig_;
  std::shared_ptr<const MarkerModel> marker_;
  std::string output_, samples_csv_, signal_;
  int min_area_ = 0, cameras_ = 0;
  cc::FitOptions opt_;
  std::vector<Raw> raw_;
  std::vector<IoEvent> events_;
};

}  // namespace

MIMIC_PLUGIN("colour_calibration", "per-camera colour classes (thesis §5.2.2.1)") {
  registrar.add_stage<ColourCalibration>();
}

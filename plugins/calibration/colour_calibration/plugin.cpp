// colour_calibration stage (thesis §5.2.2.1): collects blob hues while one colour at a time is lit
// (an io_event "lit_colour" with the colour index as value marks each change; -1 or any other
// value means "all lit" and is not sampled), fits per-camera class intervals at end of stream and
// writes a copy of the rig calibration with them (camera_<i>_hue_classes).
#include <algorithm>
#include <cstdio>
#include <mimic/colour_calibration/colour_calibration.hpp>
#include <mimic/marker_model.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/packets/io_event.hpp>
#include <mimic/plugin.hpp>
#include <mimic/rig_calibration.hpp>
#include <mimic/trajectory_io.hpp>
#include <optional>

namespace {

using namespace mimic;
namespace cc = mimic::colour_calibration;

struct ColourCalibrationOptions {
  std::string output;
  std::optional<std::string> samples_csv;
  std::string signal = "lit_colour";
  double margin_deg = cc::FitOptions{}.margin_deg;
  double outlier_deg = cc::FitOptions{}.outlier_deg;
  int min_samples = cc::FitOptions{}.min_samples;
  int min_area_px = 0;
};

class ColourCalibration : public Stage {
 public:
  using Options = ColourCalibrationOptions;
  static void declare(StageSpec& s) {
    s.name("colour_calibration")
        .doc(
            "fits per-camera hue intervals of the marker's colour classes from blobs seen while "
            "one colour at a time is lit (thesis §5.2.2.1, Fig. 5.9) and writes them into a copy "
            "of the rig calibration; overlapping classes are reported as warnings");
    s.input<BlobSet>("blobs", "blobs of the calibration run (their hue_deg is sampled)");
    s.input<IoEvent>("io", "I/O events; 'lit_colour' (value: colour index) says what is lit");
    s.bind_path("output", &Options::output)
        .output()
        .required()
        .doc("the calibrated copy of the rig calibration (OpenCV YAML)");
    s.bind_path("samples_csv", &Options::samples_csv)
        .output()
        .doc("also write every sample: camera,colour,hue_deg,t_s");
    s.bind("signal", &Options::signal)
        .doc("name of the io_event that carries the lit colour index");
    s.bind("margin_deg", &Options::margin_deg)
        .range(0, 60)
        .unit("deg")
        .doc("grown on each side of a class's sample range, at most half-way to the next class");
    s.bind("outlier_deg", &Options::outlier_deg)
        .range(1, 180)
        .unit("deg")
        .doc("samples farther from their class's circular mean are left out (and counted)");
    s.bind("min_samples", &Options::min_samples)
        .range(1, 1000000)
        .doc(
            "a colour with fewer samples in a camera keeps the marker's default interval "
            "(warning)");
    s.bind("min_area_px", &Options::min_area_px)
        .range(0, 1000000)
        .unit("px")
        .doc("only blobs at least this large are sampled (0: all)");
    s.resource<RigCalibration>("rig").doc("the calibration to copy");
    s.resource<MarkerModel>("marker").doc("the colour set");
  }

  ColourCalibration(const StageContext& ctx, const Options& options)
      : rig_(ctx.resource<RigCalibration>("rig")),
        marker_(ctx.resource<MarkerModel>("marker")),
        options_(options) {
    fit_.margin_deg = options.margin_deg;
    fit_.outlier_deg = options.outlier_deg;
    fit_.min_samples = options.min_samples;
  }

  void process(const Input& in, Emitter&) override {
    if (in.packet.holds<IoEvent>()) {
      const auto& e = in.packet.get<IoEvent>();
      if (e.signal == options_.signal) events_.push_back(e);
      return;
    }
    const auto& set = in.packet.get<BlobSet>();
    for (size_t c = 0; c < set.cameras.size(); ++c) {
      if (!set.cameras[c].ok) continue;
      for (const auto& b : set.cameras[c].blobs)
        if (b.area_px >= options_.min_area_px)
          hues_.push_back({set.t_s, static_cast<int>(c), b.hue_deg});
    }
    cameras_ = std::max(cameras_, static_cast<int>(set.cameras.size()));
  }

  void finish(Emitter& out) override {
    if (events_.empty())
      throw std::runtime_error("colour_calibration: no '" + options_.signal +
                               "' event arrived on input 'io', so no blob can be given a colour; "
                               "run the synthetic rig's colour_calibration scenario or send the "
                               "lit colour index as that event");
    // The two inputs arrive independently, so samples are labelled once both have ended.
    const cc::LabelledSamples labelled =
        cc::label_samples(hues_, events_, static_cast<int>(marker_->colours.size()));
    const int cams = std::max(cameras_, static_cast<int>(rig_->cameras.size()));
    const cc::Result res = cc::fit(labelled.samples, cams, *marker_, fit_);
    for (const auto& w : res.warnings) out.warn(w);
    RigCalibration copy = *rig_;
    copy.hue_classes = res.classes;
    copy.hue_classes.resize(copy.cameras.size());
    write_rig_calibration(copy, options_.output);
    if (options_.samples_csv)
      write_text_file(*options_.samples_csv, cc::samples_csv(labelled, *marker_));
    report(labelled, res);
  }

 private:
  void report(const cc::LabelledSamples& labelled, const cc::Result& res) const {
    std::fprintf(stderr, "colour_calibration: %zu samples, %zu overlapping class pairs; wrote %s\n",
                 labelled.samples.size(), res.overlaps.size(), options_.output.c_str());
    for (size_t c = 0; c < res.classes.size(); ++c)
      for (size_t k = 0; k < res.classes[c].size(); ++k)
        std::fprintf(stderr, "  camera %zu %-7s [%6.1f, %6.1f] deg  (%d samples)\n", c,
                     res.classes[c][k].colour.c_str(), res.classes[c][k].hue_min_deg,
                     res.classes[c][k].hue_max_deg, res.fits[c][k].samples);
  }

  std::shared_ptr<const RigCalibration> rig_;
  std::shared_ptr<const MarkerModel> marker_;
  Options options_;
  cc::FitOptions fit_;
  int cameras_ = 0;
  std::vector<cc::TimedHue> hues_;
  std::vector<IoEvent> events_;
};

}  // namespace

MIMIC_PLUGIN("colour_calibration", "per-camera colour classes (thesis §5.2.2.1)") {
  registrar.add_stage<ColourCalibration>();
}

// grid_calibration stage (thesis §4.2, §5.2.1): collects, per frame, the one lit LED of every
// camera, pairs it with the grid node the robot reported for that frame, and at end of stream
// calibrates the rig (calibrate.hpp) and emits the result for a sink to write.
#include <map>
#include <mimic/calibration_grid.hpp>
#include <mimic/grid_calibration/calibrate.hpp>
#include <mimic/grid_calibration/spot.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/packets/rig_calibration_result.hpp>
#include <mimic/plugin.hpp>
#include <set>

namespace {

using namespace mimic;
namespace gc = mimic::grid_calibration;

struct GridCalibrationOptions {
  std::string path;
  std::string model = "bundle";
  int holdout_every = 5;
  int min_nodes = 12;
  bool compare_opencv = true;
  double node_sigma_mm = 0.1;
  double pixel_sigma_px = 0.2;
  double loss_scale_px = 1.0;
  double outlier_px = 2.0;
  double threshold_dn = 24.0;
  int min_spot_area_px = 6;
  double ambiguity_ratio = 0.2;
};

class GridCalibrationStage : public Stage {
 public:
  using Options = GridCalibrationOptions;
  static void declare(StageSpec& s) {
    s.name("grid_calibration")
        .doc(
            "calibrates every camera in the robot base frame from a single LED carried through a "
            "grid (thesis §4.2, §5.2.1): normalised DLT (eq. 4.1) per camera, then one joint "
            "bundle adjustment with Brown distortion (Ceres); every k-th node held out and "
            "evaluated as thesis Tables 5.1/5.2");
    s.input<FrameSet>("frames", "frame i of every camera shows the LED at row `frame = i` of path");
    s.output<RigCalibrationResult>("calibration", "the rig calibration, its fit and its report");
    s.bind_path("path", &Options::path)
        .required()
        .doc("grid CSV `frame,x,y,z` (mm, robot base frame), one row per image index");
    s.bind_choice("model", &Options::model, {"bundle", "dlt"})
        .doc("bundle: DLT start + joint bundle adjustment; dlt: the thesis' plain DLT only");
    s.bind("holdout_every", &Options::holdout_every)
        .range(0, 1000)
        .doc(
            "every k-th node (frames k-1, 2k-1, ...) is kept out of the fit and evaluated; 0: "
            "none");
    s.bind("min_nodes", &Options::min_nodes)
        .range(6, 100000)
        .doc("fewer fitted nodes in a camera is an error");
    s.bind("compare_opencv", &Options::compare_opencv)
        .doc("also calibrate each camera with OpenCV's calibrateCamera and report it beside");
    s.bind("node_sigma_mm", &Options::node_sigma_mm)
        .unit("mm")
        .range(0, 100)
        .doc(
            "robot repeatability: > 0 lets the adjustment move the nodes (errors in variables), "
            "0 keeps them where the robot reported them");
    s.bind("pixel_sigma_px", &Options::pixel_sigma_px)
        .unit("px")
        .range(0.001, 100)
        .doc("detection noise, weighs the node prior against the image residuals");
    s.bind("loss_scale_px", &Options::loss_scale_px)
        .unit("px")
        .range(0.01, 1000)
        .doc("Cauchy loss scale of the image residuals");
    s.bind("outlier_px", &Options::outlier_px)
        .unit("px")
        .range(0.01, 1000)
        .doc("observations farther off (or 5 robust sigmas) are rejected and reported");
    s.bind("threshold_dn", &Options::threshold_dn)
        .unit("DN")
        .range(1, 4000)
        .doc("spot threshold above the background, on 2x2 pixel sums (or 6 noise sigmas)");
    s.bind("min_spot_area_px", &Options::min_spot_area_px)
        .unit("px")
        .range(1, 100000)
        .doc("smaller spots are hot pixels (one gives 4 in 2x2 sums)");
    s.bind("ambiguity_ratio", &Options::ambiguity_ratio)
        .range(0.01, 1)
        .doc("a second spot with this share of the first's light: two candidates, node skipped");
  }

  GridCalibrationStage(const StageContext& ctx, const Options& o) : ctx_(ctx), grid_file_(o.path) {
    nodes_ = read_grid_csv(o.path);  // a bad file fails before any image is read
    if (nodes_.empty()) throw std::runtime_error("grid file " + o.path + " has no nodes");
    opt_.model = o.model;
    opt_.holdout_every = o.holdout_every;
    opt_.min_nodes = o.min_nodes;
    opt_.compare_opencv = o.compare_opencv;
    opt_.bundle.node_sigma_mm = o.node_sigma_mm;
    opt_.bundle.pixel_sigma_px = o.pixel_sigma_px;
    opt_.bundle.loss_scale_px = o.loss_scale_px;
    opt_.bundle.outlier_px = o.outlier_px;
    spot_.threshold_dn = o.threshold_dn;
    spot_.min_area_px = o.min_spot_area_px;
    spot_.ambiguity_ratio = o.ambiguity_ratio;
  }

  void process(const Input& in, Emitter&) override {
    const auto& fs = in.packet.get<FrameSet>();
    if (cameras_ == 0) cameras_ = static_cast<int>(fs.cameras.size());
    if (static_cast<int>(fs.cameras.size()) != cameras_)
      throw std::runtime_error("frame " + std::to_string(fs.frame) + " has " +
                               std::to_string(fs.cameras.size()) + " cameras, earlier frames " +
                               std::to_string(cameras_));
    frames_.insert(fs.frame);
    for (int c = 0; c < cameras_; ++c) {
      const auto& cf = fs.cameras[c];
      Seen s;
      s.frame = fs.frame;
      s.camera = c;
      if (!cf.ok) {
        s.reason = "frame lost: " + cf.status;
      } else {
        check_size(fs.frame, c, cf.image);
        const gc::Spot spot = gc::find_single_spot(cf.image, spot_);
        s.found = spot.status == gc::SpotStatus::found;
        s.pixel = spot.pixel;
        s.reason = gc::to_string(spot.status);
      }
      seen_.push_back(s);
    }
  }

  void finish(Emitter& out) override {
    if (ctx_.stopping()) {
      out.warn("grid_calibration: stopped before the end of the capture; no calibration");
      return;
    }
    if (frames_.empty())
      throw std::runtime_error("grid_calibration: no images arrived, nothing to calibrate");
    const gc::GridCapture cap = capture();
    const gc::GridCalibration g = gc::calibrate_grid(cap, opt_);
    for (int c = 0; c < cap.camera_count; ++c) {
      const auto& f = g.result.fit[c];
      if (f.nodes_skipped > 0 || f.nodes_rejected > 0) {
        std::vector<int> skipped, rejected;
        for (const auto& s : cap.skips)
          if (s.camera == c) skipped.push_back(cap.nodes[s.node].frame);
        for (const auto& r : g.rejected)
          if (r.camera == c) rejected.push_back(cap.nodes[r.node].frame);
        out.warn("grid_calibration: camera " + std::to_string(c) + ": " +
                 std::to_string(f.nodes_skipped) + " node(s) skipped (" +
                 gc::format_ranges(skipped) + ")" +
                 (rejected.empty()
                      ? std::string()
                      : ", " + std::to_string(rejected.size()) + " rejected as outliers (" +
                            gc::format_ranges(rejected) + ")") +
                 "; frame numbers of " + grid_file_);
      }
    }
    std::fprintf(stderr, "%s", g.result.report.c_str());
    out.emit("calibration", Packet::make(g.result));
  }

 private:
  struct Seen {
    int64_t frame = 0;
    int camera = 0;
    bool found = false;
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
    std::string reason;
  };

  // One rig calibration has one image size: every image of every camera must share it.
  void check_size(int64_t frame, int camera, const Image& im) {
    if (width_ == 0) {
      width_ = im.width;
      height_ = im.height;
      size_where_ = "camera " + std::to_string(camera) + ", frame " + std::to_string(frame);
      return;
    }
    if (im.width != width_ || im.height != height_)
      throw std::runtime_error("camera " + std::to_string(camera) + ", frame " +
                               std::to_string(frame) + ": image is " + std::to_string(im.width) +
                               "x" + std::to_string(im.height) + ", but " + size_where_ + " is " +
                               std::to_string(width_) + "x" + std::to_string(height_) +
                               "; all images of a calibration must have one size");
  }

  // Pairs images and grid rows; a frame on one side only is an error (capture and program
  // disagree, and every later pairing would be shifted).
  gc::GridCapture capture() const {
    gc::GridCapture cap;
    cap.grid_file = grid_file_;
    cap.nodes = nodes_;
    cap.camera_count = cameras_;
    cap.image_width = width_;
    cap.image_height = height_;
    std::map<int64_t, int> node_of;
    for (size_t i = 0; i < nodes_.size(); ++i) node_of[nodes_[i].frame] = static_cast<int>(i);
    std::vector<int> extra, missing;
    for (const auto& n : nodes_)
      if (!frames_.count(n.frame)) extra.push_back(n.frame);
    for (int64_t f : frames_)
      if (!node_of.count(f)) missing.push_back(static_cast<int>(f));
    if (!extra.empty())
      throw std::runtime_error(grid_file_ + ": node(s) of frame " + gc::format_ranges(extra) +
                               " have no image (" + std::to_string(frames_.size()) +
                               " images per camera, frames 0-" + std::to_string(*frames_.rbegin()) +
                               ")");
    if (!missing.empty())
      throw std::runtime_error(grid_file_ + ": no node for the image(s) of frame " +
                               gc::format_ranges(missing) + " (the grid has " +
                               std::to_string(nodes_.size()) + " nodes)");
    for (const auto& s : seen_) {
      const int node = node_of.at(s.frame);
      if (s.found)
        cap.observations.push_back({s.camera, node, s.pixel});
      else
        cap.skips.push_back({s.camera, node, s.reason});
    }
    return cap;
  }

  StageContext ctx_;
  std::string grid_file_;
  std::vector<GridNode> nodes_;
  gc::CalibrationOptions opt_;
  gc::SpotOptions spot_;
  int cameras_ = 0, width_ = 0, height_ = 0;
  std::string size_where_;
  std::set<int64_t> frames_;
  std::vector<Seen> seen_;
};

}  // namespace

MIMIC_PLUGIN("grid_calibration", "rig calibration from a robot-carried LED grid (thesis §4.2)") {
  registrar.add_stage<GridCalibrationStage>();
}

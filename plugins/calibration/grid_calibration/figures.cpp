// The calibration figures on a rendered grid capture (tests/calibration/render_grid.py writes
// one: cam<i>/*.png, grid.csv, true.yaml). The same detections feed every model; each is scored on
// the held-out nodes two ways:
//  - pure calibration error: the held-out nodes projected exactly by the TRUE cameras and
//    triangulated with the estimated ones (no detection or robot noise: the calibration alone);
//  - measured: the detected spots triangulated and compared to the positions the robot reported
//    (Tables 5.1/5.2 as the pipeline's report gives them).
//
//   python3 tests/calibration/render_grid.py --out /tmp/cap --spacing 100
//   build/bin/grid_calibration_figures /tmp/cap [cameras]
#include <cstdio>
#include <filesystem>
#include <mimic/calibration_grid.hpp>
#include <mimic/grid_calibration/calibrate.hpp>
#include <mimic/grid_calibration/spot.hpp>
#include <mimic/image_files/image_io.hpp>
#include <mimic/rig_calibration.hpp>

namespace fs = std::filesystem;
namespace gc = mimic::grid_calibration;

namespace {

gc::GridCapture detect(const fs::path& dir, int cameras) {
  gc::GridCapture cap;
  cap.grid_file = (dir / "grid.csv").string();
  cap.nodes = mimic::read_grid_csv(dir / "grid.csv");
  cap.camera_count = cameras;
  for (int c = 0; c < cameras; ++c) {
    const auto files =
        mimic::image_files::glob((dir / ("cam" + std::to_string(c)) / "*.png").string());
    if (files.size() != cap.nodes.size())
      throw std::runtime_error("camera " + std::to_string(c) + ": " + std::to_string(files.size()) +
                               " images for " + std::to_string(cap.nodes.size()) + " nodes");
    for (size_t i = 0; i < files.size(); ++i) {
      const auto im = mimic::image_files::load_image(files[i], mimic::image_files::ReadFormat{});
      if (!im.ok) throw std::runtime_error(im.status);
      cap.image_width = im.image.width;
      cap.image_height = im.image.height;
      const gc::Spot s = gc::find_single_spot(im.image);
      if (s.status == gc::SpotStatus::found)
        cap.observations.push_back({c, static_cast<int>(i), s.pixel});
      else
        cap.skips.push_back({c, static_cast<int>(i), gc::to_string(s.status)});
    }
  }
  return cap;
}

void print(const char* name, const gc::ErrorStats& pure, const gc::ErrorStats& measured) {
  std::printf("%-44s %4zu  %8.4f %8.4f  | %4zu  %8.4f %8.4f\n", name, pure.count,
              pure.distance_mean_mm, pure.distance_max_mm, measured.count,
              measured.distance_mean_mm, measured.distance_max_mm);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: grid_calibration_figures CAPTURE_DIR [cameras]\n");
    return 2;
  }
  try {
    const fs::path dir = argv[1];
    const auto truth = mimic::read_rig_calibration(dir / "true.yaml");
    const int cameras = argc > 2 ? std::atoi(argv[2]) : static_cast<int>(truth.cameras.size());
    const gc::GridCapture cap = detect(dir, cameras);
    std::printf("%zu nodes x %d cameras, %zu detections, %zu skips\n", cap.nodes.size(), cameras,
                cap.observations.size(), cap.skips.size());
    std::printf("%-44s %4s  %8s %8s  | %4s  %8s %8s\n", "model (held-out nodes, mm)", "n", "pure",
                "max", "n", "measured", "max");
    for (double node_sigma : {0.0, 0.1}) {
      gc::CalibrationOptions o;
      o.bundle.node_sigma_mm = node_sigma;
      const gc::GridCalibration g = gc::calibrate_grid(cap, o);
      std::vector<Eigen::Vector3d> held;
      for (int n : g.holdout_nodes) held.push_back(cap.nodes[n].position_mm);
      for (const auto& e : g.evaluations) {
        if (node_sigma > 0 && e.name.rfind("bundle", 0) != 0) continue;
        const auto pure = gc::calibration_error(truth.cameras, e.cameras, held);
        std::string name = e.name.substr(0, e.name.find(" ("));
        if (e.name.rfind("bundle", 0) == 0)
          name += node_sigma > 0 ? ", nodes free (0.1 mm)" : ", nodes fixed";
        print(name.c_str(), pure, e.holdout);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grid_calibration_figures: %s\n", e.what());
    return 1;
  }
  return 0;
}

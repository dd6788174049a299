// Example plugin: shifts every pose by a fixed offset in the marker frame, e.g. to move the
// tracked point from the marker centre to a tool tip. A complete stage in one file.
#include <mimic/packets/pose.hpp>
#include <mimic/plugin.hpp>

namespace {

// The stage's parameters: the struct is their one declaration (the member initialisers are the
// defaults); declare() binds each to a name with its unit and doc.
struct PoseOffsetOptions {
  std::vector<double> offset_mm{0, 0, 0};
};

class PoseOffset : public mimic::Stage {
 public:
  using Options = PoseOffsetOptions;
  static void declare(mimic::StageSpec& s) {
    s.name("pose_offset").doc("moves each pose by a fixed offset given in the marker frame");
    s.input<mimic::MarkerPose>("poses");
    s.output<mimic::MarkerPose>("poses");
    s.bind("offset_mm", &Options::offset_mm)
        .unit("mm")
        .doc("x y z of the new point in the marker frame");
  }

  PoseOffset(const mimic::StageContext&, const Options& options) {
    const auto& v = options.offset_mm;
    if (v.size() != 3)
      throw std::runtime_error("offset_mm needs 3 values (x y z), got " + std::to_string(v.size()));
    offset_mm_ = Eigen::Vector3d(v[0], v[1], v[2]);
  }

  void process(const mimic::Input& in, mimic::Emitter& out) override {
    mimic::MarkerPose p = in.packet.get<mimic::MarkerPose>();
    // x_world = R * x_marker + position: the offset point moves with the marker's rotation.
    if (p.status == mimic::PoseStatus::ok) p.position_mm += p.orientation * offset_mm_;
    out.emit("poses", mimic::Packet::make(p, p.frame, p.t_s));
  }

 private:
  Eigen::Vector3d offset_mm_;
};

}  // namespace

MIMIC_PLUGIN("pose_offset", "example out-of-tree plugin: a fixed pose offset") {
  registrar.add_stage<PoseOffset>();
}

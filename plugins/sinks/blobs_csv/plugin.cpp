// blobs_csv sink: writes every blob to a CSV file (blobs_csv.hpp for the columns), under
// <path>.part until the end of the stream, then renamed to <path>.
#include <mimic/blobs_csv/blobs_csv.hpp>
#include <mimic/marker_model.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/part_file.hpp>
#include <mimic/plugin.hpp>

namespace {

using namespace mimic;

struct BlobsCsvOptions {
  std::string path;
};

class BlobsCsv : public Stage {
 public:
  using Options = BlobsCsvOptions;
  static void declare(StageSpec& s) {
    s.name("blobs_csv").doc("writes blobs as CSV: frame,camera,u,v,area,intensity,hue_deg,colour");
    s.input<BlobSet>("blobs", "blobs per camera (cameras with ok = false write no rows)");
    s.bind_path("path", &Options::path)
        .output()
        .required()
        .doc("the CSV file to write (overwritten)");
    s.resource("marker", "marker_model").doc("names of the colour classes");
  }
  BlobsCsv(const StageContext& ctx, const Options& o) : out_(o.path, "blobs_csv") {
    for (const auto& c : ctx.resource<MarkerModel>("marker")->colours) names_.push_back(c.name);
    out_.stream() << blobs_csv::kHeader << '\n';
  }
  void process(const Input& in, Emitter&) override {
    blobs_csv::write_rows(out_.stream(), in.packet.get<BlobSet>(), names_);
    out_.check();
  }
  void finish(Emitter&) override { out_.commit(); }

 private:
  std::vector<std::string> names_;
  PartFile out_;
};

}  // namespace

MIMIC_PLUGIN("blobs_csv", "blob table as CSV") { registrar.add_stage<BlobsCsv>(); }

// blobs_csv sink: writes every blob to a CSV file (blobs_csv.hpp for the columns).
#include <fstream>
#include <mimic/marker_model.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/plugin.hpp>

#include "blobs_csv.hpp"

namespace {

using namespace mimic;

class BlobsCsv : public Stage {
 public:
  static void declare(StageSpec& s) {
    s.name("blobs_csv").doc("writes blobs as CSV: frame,camera,u,v,area,intensity,hue_deg,colour");
    s.input<BlobSet>("blobs", "blobs per camera (cameras with ok = false write no rows)");
    s.required("path", ParamType::path).doc("the CSV file to write (overwritten)");
    s.resource("marker", "marker_model").doc("names of the colour classes");
  }
  explicit BlobsCsv(const StageContext& ctx) : path_(ctx.params.string("path")) {
    for (const auto& c : ctx.resource<MarkerModel>("marker")->colours) names_.push_back(c.name);
    out_.open(path_);
    if (!out_) throw std::runtime_error("blobs_csv: cannot write '" + path_ + "'");
    out_ << blobs_csv::kHeader << '\n';
  }
  void process(const Input& in, Emitter&) override {
    blobs_csv::write_rows(out_, in.packet.get<BlobSet>(), names_);
    if (!out_) throw std::runtime_error("blobs_csv: write to '" + path_ + "' failed (disk full?)");
  }
  void finish(Emitter&) override {
    out_.flush();
    if (!out_) throw std::runtime_error("blobs_csv: write to '" + path_ + "' failed (disk full?)");
  }

 private:
  std::string path_;
  std::vector<std::string> names_;
  std::ofstream out_;
};

}  // namespace

MIMIC_PLUGIN("blobs_csv", "blob table as CSV") { registrar.add_stage<BlobsCsv>(); }

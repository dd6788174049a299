#include "mimic/blobs_csv/blobs_csv.hpp"

#include "mimic/text_format.hpp"

namespace mimic::blobs_csv {

void write_rows(std::ostream& out, const BlobSet& set, const std::vector<std::string>& names) {
  for (size_t c = 0; c < set.cameras.size(); ++c) {
    const auto& cam = set.cameras[c];
    if (!cam.ok) continue;
    for (const auto& b : cam.blobs) {
      const char* colour = b.colour >= 0 && b.colour < static_cast<int>(names.size())
                               ? names[b.colour].c_str()
                               : "unknown";
      out << strformat("%lld,%zu,%.4f,%.4f,%d,%.1f,%.2f,%s\n", static_cast<long long>(set.frame), c,
                       b.u_px, b.v_px, b.area_px, b.intensity, b.hue_deg, colour);
    }
  }
}

}  // namespace mimic::blobs_csv

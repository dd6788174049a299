// Blob table as CSV: frame,camera,u,v,area,intensity,hue_deg,colour.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "mimic/packets/blobs.hpp"

namespace mimic::blobs_csv {

constexpr const char* kHeader = "frame,camera,u,v,area,intensity,hue_deg,colour";

// One row per blob of every camera whose frame is ok; `colour` is the colour's name from
// `colour_names` (the marker's colour set) or "unknown". u, v in pixels with 4 decimals.
void write_rows(std::ostream& out, const BlobSet& set,
                const std::vector<std::string>& colour_names);

}  // namespace mimic::blobs_csv

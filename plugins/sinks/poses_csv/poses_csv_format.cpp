#include "poses_csv_format.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mimic::poses_csv {

std::string format_row(const MarkerPose& p) {
  char buf[256];
  const bool ok = p.status == PoseStatus::ok;
  const double nan = std::nan("");
  const Eigen::Vector3d x = ok ? p.position_mm : Eigen::Vector3d::Constant(nan);
  const Eigen::Vector4d q = ok ? Eigen::Vector4d(p.orientation.w(), p.orientation.x(),
                                                 p.orientation.y(), p.orientation.z())
                               : Eigen::Vector4d::Constant(nan);
  std::snprintf(buf, sizeof buf, "%lld,%.6f,%.4f,%.4f,%.4f,%.8f,%.8f,%.8f,%.8f,",
                static_cast<long long>(p.frame), p.t_s, x.x(), x.y(), x.z(), q(0), q(1), q(2),
                q(3));
  std::string status = ok ? "ok" : "lost: " + p.lost_reason;
  for (char& c : status)
    if (c == ',' || c == '\n' || c == '\r') c = ';';
  char tail[64];
  std::snprintf(tail, sizeof tail, ",%d,%.4f", p.leds_used, p.rms_px);
  return buf + status + tail;
}

std::vector<MarkerPose> read_poses_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read pose file " + path);
  std::string line;
  std::vector<MarkerPose> out;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line.rfind("frame,t,x,y,z,qw,qx,qy,qz", 0) != 0)
        throw std::runtime_error(path + ":1: expected the header " + std::string(kHeader));
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() < 10)
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " +
                               std::to_string(f.size()) + " fields, expected 12");
    MarkerPose p;
    try {
      p.frame = std::stoll(f[0]);
      p.t_s = std::stod(f[1]);
      p.position_mm = {std::stod(f[2]), std::stod(f[3]), std::stod(f[4])};
      p.orientation =
          Eigen::Quaterniond(std::stod(f[5]), std::stod(f[6]), std::stod(f[7]), std::stod(f[8]));
      p.leds_used = f.size() > 10 ? std::stoi(f[10]) : 0;
      p.rms_px = f.size() > 11 ? std::stod(f[11]) : 0.0;
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": not a number in '" + line +
                               "'");
    }
    p.status = f[9] == "ok" ? PoseStatus::ok : PoseStatus::lost;
    if (p.status == PoseStatus::lost) p.lost_reason = f[9];
    out.push_back(p);
  }
  return out;
}

}  // namespace mimic::poses_csv

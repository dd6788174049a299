#include "mimic/trajectory_io.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "mimic/csv_table.hpp"
#include "mimic/line_buffer.hpp"
#include "mimic/text_format.hpp"

namespace mimic {

using csv::number;
using Columns = std::map<std::string, size_t>;
using Fields = std::vector<std::string>;

namespace {

MarkerPose pose_row(const Columns& col, int ln, const Fields& f, const std::string& where) {
  auto c = [&](const char* k) { return col.at(k); };
  MarkerPose p;
  const std::string& st = f[c("status")];
  p.status = st == "ok" ? PoseStatus::ok : PoseStatus::lost;
  if (st.rfind("lost: ", 0) == 0)
    p.lost_reason = st.substr(6);
  else if (st != "ok" && st != "lost")
    p.lost_reason = st;
  const double frame = number(f[c("frame")], where, ln, "frame");
  if (frame < -9e15 || frame > 9e15 || frame != std::floor(frame))
    throw std::runtime_error(where + ":" + std::to_string(ln) + ": frame '" + f[c("frame")] +
                             "' is not an integer frame index");
  p.frame = int64_t(frame);
  p.t_s = number(f[c("t")], where, ln, "t");
  if (p.status == PoseStatus::ok) {
    p.position_mm = {number(f[c("x")], where, ln, "x"), number(f[c("y")], where, ln, "y"),
                     number(f[c("z")], where, ln, "z")};
    Eigen::Quaterniond q(number(f[c("qw")], where, ln, "qw"), number(f[c("qx")], where, ln, "qx"),
                         number(f[c("qy")], where, ln, "qy"), number(f[c("qz")], where, ln, "qz"));
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw std::runtime_error(where + ":" + std::to_string(ln) + ": quaternion norm " +
                               std::to_string(q.norm()) + " is not 1");
    p.orientation = q.normalized();
  }
  // `leds`: the LEDs used, as the pose CSV writer names the column.
  if (col.count("leds") && !f[c("leds")].empty()) {
    const double leds = number(f[c("leds")], where, ln, "leds");
    if (leds < 0 || leds > 1e6 || leds != std::floor(leds))
      throw std::runtime_error(where + ":" + std::to_string(ln) + ": leds '" + f[c("leds")] +
                               "' is not a count");
    p.leds_used = int(leds);
  }
  if (col.count("rms_px") && !f[c("rms_px")].empty())
    p.rms_px = number(f[c("rms_px")], where, ln, "rms_px");
  return p;
}

std::vector<MarkerPose> read_poses(std::istream& in, const std::string& where) {
  static const std::vector<std::string> req = {"frame", "t",  "x",  "y",  "z",
                                               "qw",    "qx", "qy", "qz", "status"};
  std::vector<MarkerPose> out;
  csv::for_each_row(in, where, req, [&](const Columns& col, int ln, const Fields& f) {
    out.push_back(pose_row(col, ln, f, where));
  });
  return out;
}

std::vector<IoEvent> read_events(std::istream& in, const std::string& where) {
  std::vector<IoEvent> out;
  csv::for_each_row(
      in, where, {"t", "signal", "value"}, [&](const Columns& col, int ln, const Fields& f) {
        IoEvent e;
        e.t_s = number(f[col.at("t")], where, ln, "t");
        e.signal = f[col.at("signal")];
        if (e.signal.empty())
          throw std::runtime_error(where + ":" + std::to_string(ln) + ": empty signal name");
        e.value = number(f[col.at("value")], where, ln, "value");
        out.push_back(std::move(e));
      });
  return out;
}

}  // namespace

std::vector<MarkerPose> parse_pose_csv(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  return read_poses(in, where);
}

std::vector<MarkerPose> read_pose_csv(const std::filesystem::path& file) {
  auto in = csv::open_input(file, "pose CSV");
  return read_poses(in, file.string());
}

std::vector<IoEvent> parse_io_csv(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  return read_events(in, where);
}

std::vector<IoEvent> read_io_csv(const std::filesystem::path& file) {
  auto in = csv::open_input(file, "I/O CSV");
  return read_events(in, file.string());
}

namespace {
// The CSV's numbers are printf's "%.<digits>f" (LineBuffer::printf_fixed: the same bytes, also
// "-0.0000", "nan" and "inf"); each row is put together in a LineBuffer and appended whole.
constexpr size_t kRowChars = 128;  // a row is ~115 characters: one reservation for the file

// The columns frame..status, each followed by ','; the status is put as it is (any length).
void put_row(LineBuffer& line, int64_t frame, double t, const Eigen::Vector3d& p,
             const Eigen::Quaterniond& q, std::string_view status) {
  line.integer(frame).put(',').printf_fixed(t, 6);
  for (int k = 0; k < 3; ++k) line.put(',').printf_fixed(p[k], 4);
  for (const double c : {q.w(), q.x(), q.y(), q.z()}) line.put(',').printf_fixed(c, 8);
  line.put(',').put(status);
}

const char* source_name(SampleSource source) {
  return source == SampleSource::tracked  ? "tracked"
         : source == SampleSource::filled ? "filled"
                                          : "smoothed";
}

// One pose row without its newline (format_pose_row).
void put_pose_row(LineBuffer& line, const MarkerPose& p) {
  const bool ok = p.status == PoseStatus::ok;
  const double nan = std::nan("");
  const Eigen::Vector3d x = ok ? p.position_mm : Eigen::Vector3d::Constant(nan);
  const Eigen::Quaterniond q = ok ? p.orientation : Eigen::Quaterniond(nan, nan, nan, nan);
  if (ok) {
    put_row(line, p.frame, p.t_s, x, q, "ok");
  } else {
    std::string status = p.lost_reason.empty() ? "lost" : "lost: " + p.lost_reason;
    for (char& ch : status)
      if (ch == ',' || ch == '\n' || ch == '\r') ch = ';';
    put_row(line, p.frame, p.t_s, x, q, status);
  }
  line.put(',').integer(p.leds_used).put(',').printf_fixed(p.rms_px, 4);
}
}  // namespace

std::string format_trajectory_csv(const Trajectory& tr) {
  // The pose CSV's columns (so every pose CSV reader takes it), then the speed and where the
  // sample came from; only a tracked sample has an LED count and a residual of its own.
  std::string s = "frame,t,x,y,z,qw,qx,qy,qz,status,leds,rms_px,speed_mm_s,source\n";
  s.reserve(s.size() + tr.sample_count() * kRowChars);
  LineBuffer line(s);
  for (const auto& piece : tr.pieces)
    for (const auto& x : piece) {
      put_row(line, x.frame, x.t_s, x.position_mm, x.orientation, "ok");
      if (x.source == SampleSource::tracked && x.leds_used >= 0)
        line.put(',').integer(x.leds_used).put(',').printf_fixed(x.rms_px, 4);
      else
        line.put(",,");
      line.put(',').printf_fixed(x.speed_mm_s, 4).put(',').put(source_name(x.source)).put('\n');
      line.flush();
    }
  return s;
}

std::string format_pose_row(const MarkerPose& p) {
  std::string s;
  LineBuffer line(s);
  put_pose_row(line, p);
  line.flush();
  return s;
}

std::string format_pose_csv(const std::vector<MarkerPose>& poses) {
  std::string s = std::string(kPoseCsvHeader) + "\n";
  s.reserve(s.size() + poses.size() * kRowChars);
  LineBuffer line(s);
  for (const auto& p : poses) {
    put_pose_row(line, p);
    line.put('\n');
    line.flush();
  }
  return s;
}

std::string format_io_csv(const std::vector<IoEvent>& events) {
  std::string s = "t,signal,value\n";
  for (const auto& e : events) s += strformat("%.6f,%s,%g\n", e.t_s, e.signal.c_str(), e.value);
  return s;
}

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  namespace fs = std::filesystem;
  if (file.has_parent_path()) {
    std::error_code ec;
    const fs::path dir = file.parent_path();
    if (!fs::is_directory(dir, ec)) fs::create_directories(dir, ec);
    if (!fs::is_directory(dir))
      throw std::runtime_error("cannot create the output folder '" + dir.string() + "': " +
                               (ec ? ec.message() : std::string("it exists and is not a folder")));
  }
  // Written under a temporary name beside the target and renamed into place, so that a reader
  // (a robot controller, a later run) sees the old file or the new one, never a part.
  const fs::path tmp = file.string() + ".part";
  {
    // Binary: the text is written byte for byte (robot programs keep their CRLF line endings).
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot write '" + file.string() + "': " + std::strerror(errno));
    out.write(text.data(), std::streamsize(text.size()));
    out.close();
    if (!out) {
      const std::string reason = std::strerror(errno);
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("writing '" + file.string() + "' failed: " + reason);
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot move the new '" + file.string() +
                             "' into place: " + ec.message());
  }
}

}  // namespace mimic

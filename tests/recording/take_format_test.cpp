// The recorder through its .so, read back by an independent reader: Python's sqlite3 and struct
// modules decode the file by the schema of docs/recording.md, and every number must come back
// with its exact bits (NaN, -0.0 and subnormals included).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <mimic/harness.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/packets/io_event.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/recorder/take.hpp>
#include <random>
#include <sstream>

#include "recording/take_test_util.hpp"

namespace {

using namespace take_test;

// Prints every blob as "frame camera u v intensity hue area peak colour" with doubles in
// float.hex(), every pose as "pose frame t x y z qw qx qy qz status leds rms", and the header.
const char* kPythonReader = R"(
import sqlite3, struct, sys
db = sqlite3.connect(sys.argv[1])
print('user_version', db.execute('PRAGMA user_version').fetchone()[0])
print('application_id', db.execute('PRAGMA application_id').fetchone()[0])
print('journal', db.execute('PRAGMA journal_mode').fetchone()[0])
meta = dict(db.execute('SELECT key, value FROM meta'))
print('note', meta['note'])
print('stopped', 'stop_unix_s' in meta)
h = lambda v: 'nan' if v is None else float(v).hex()
for frame, cam, ok, count, data in db.execute(
        'SELECT frame, camera, ok, count, data FROM blobs ORDER BY frame, camera'):
    assert len(data) == 48 * count
    for i in range(count):
        u, v, inten, hue, area, peak, colour, _ = struct.unpack_from('<4d4i', data, 48 * i)
        print('blob', frame, cam, h(u), h(v), h(inten), h(hue), area, peak, colour)
for row in db.execute('SELECT frame,t_s,x_mm,y_mm,z_mm,qw,qx,qy,qz,status,leds,rms_px '
                      'FROM poses ORDER BY id'):
    print('pose', row[0], *[h(x) for x in row[1:9]], row[9], row[10], h(row[11]))
for t, sig, val in db.execute('SELECT t_s, signal, value FROM io ORDER BY id'):
    print('io', h(t), sig, h(val))
)";

std::string hex(double v) {
  if (std::isnan(v)) return "nan";
  // Python's float.hex(): 0x1.8000000000000p+1, -0x0.0p+0, 0x0.0000000000001p-1022
  if (v == 0) return std::signbit(v) ? "-0x0.0p+0" : "0x0.0p+0";
  char buf[64];
  const bool neg = std::signbit(v);
  int exp = 0;
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  const uint64_t mant = bits & ((1ull << 52) - 1);
  const int e = static_cast<int>((bits >> 52) & 0x7ff);
  exp = e == 0 ? -1022 : e - 1023;
  std::snprintf(buf, sizeof buf, "%s0x%d.%013llxp%+d", neg ? "-" : "", e == 0 ? 0 : 1,
                static_cast<unsigned long long>(mant), exp);
  return buf;
}

TEST(RecorderFile, IndependentReaderGetsExactBits) {
  const auto dir = fresh_dir("format");
  const auto take = dir / "take.sqlite";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> px(-5.0, 1300.0);
  std::vector<mimic::BlobSet> sets;
  for (int f = 0; f < 30; ++f) {
    mimic::BlobSet s{f, f * 0.04 + 1e-9 * f, {}};
    for (int c = 0; c < 3; ++c) {
      mimic::CameraBlobs cb;
      cb.ok = c != 2 || f % 5;
      cb.status = cb.ok ? "" : "frame lost";
      for (int b = 0; b < (f * 7 + c) % 9; ++b)
        cb.blobs.push_back({px(rng), px(rng), static_cast<int>(rng() % 400),
                            static_cast<int>(rng() % 256), px(rng) * 13.7,
                            std::fmod(px(rng) + 720, 360.0), static_cast<int>(rng() % 6) - 1});
      if (f == 3 && c == 0) {
        cb.blobs.push_back({std::numeric_limits<double>::quiet_NaN(), -0.0, 1, 2,
                            std::numeric_limits<double>::denorm_min(), 0.0, -1});
      }
      s.cameras.push_back(cb);
    }
    sets.push_back(s);
  }
  std::vector<mimic::MarkerPose> poses;
  for (int f = 0; f < 30; ++f) {
    mimic::MarkerPose p;
    p.frame = f;
    p.t_s = f * 0.04;
    p.position_mm = {px(rng), -px(rng), px(rng) / 3};
    p.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(px(rng), Eigen::Vector3d(1, 2, 3).normalized()));
    p.status = f % 4 ? mimic::PoseStatus::ok : mimic::PoseStatus::lost;
    p.leds_used = f % 4 ? 5 + f % 3 : 0;
    p.rms_px = f % 4 ? px(rng) / 1000 : std::numeric_limits<double>::quiet_NaN();
    poses.push_back(p);
  }
  {
    mimic::testing::StageHarness h("recorder",
                                   "{path: '" + take.string() + "', note: 'left door'}");
    for (int f = 0; f < 30; ++f) {
      h.push("blobs", mimic::Packet::make(sets[f], f, sets[f].t_s));
      h.push("pose", mimic::Packet::make(poses[f], f, poses[f].t_s));
      if (f % 10 == 0)
        h.push("io",
               mimic::Packet::make(mimic::IoEvent{f * 0.04 + 0.01, "spray", f % 20 ? 0.0 : 1.0}));
    }
    h.end();
  }
  write_text(dir / "reader.py", kPythonReader);
  const auto r = mimic_test::run_command(std::string(MIMIC_REFERENCE_PYTHON) + " " +
                                         (dir / "reader.py").string() + " " + take.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ostringstream want;
  want << "user_version " << mimic::recorder::kSchemaVersion << "\napplication_id "
       << mimic::recorder::kApplicationId << "\njournal wal\nnote left door\nstopped True\n";
  for (const auto& s : sets)
    for (size_t c = 0; c < s.cameras.size(); ++c)
      for (const auto& b : s.cameras[c].blobs)
        want << "blob " << s.frame << " " << c << " " << hex(b.u_px) << " " << hex(b.v_px) << " "
             << hex(b.intensity) << " " << hex(b.hue_deg) << " " << b.area_px << " " << b.peak
             << " " << b.colour << "\n";
  for (const auto& p : poses)
    want << "pose " << p.frame << " " << hex(p.t_s) << " " << hex(p.position_mm.x()) << " "
         << hex(p.position_mm.y()) << " " << hex(p.position_mm.z()) << " " << hex(p.orientation.w())
         << " " << hex(p.orientation.x()) << " " << hex(p.orientation.y()) << " "
         << hex(p.orientation.z()) << " " << (p.status == mimic::PoseStatus::ok ? "ok" : "lost")
         << " " << p.leds_used << " " << hex(p.rms_px) << "\n";
  for (int f = 0; f < 30; f += 10)
    want << "io " << hex(f * 0.04 + 0.01) << " spray " << hex(f % 20 ? 0.0 : 1.0) << "\n";
  EXPECT_EQ(r.output, want.str());
}

TEST(RecorderFile, ReaderRoundTripsBlobRecordsExactly) {
  std::vector<mimic::Blob> blobs = {
      {std::numeric_limits<double>::quiet_NaN(), -0.0, 7, 255, 1e308, 359.999999, 4},
      {std::numeric_limits<double>::denorm_min(), -1e-300, 0, 0, -0.0, 0.0, -1}};
  const std::string packed = mimic::recorder::pack_blobs(blobs);
  ASSERT_EQ(packed.size(), 2 * mimic::recorder::kBlobRecordBytes);
  const auto back = mimic::recorder::unpack_blobs(packed.data(), packed.size(), "test");
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(same_bits(back[i].u_px, blobs[i].u_px) ||
                (std::isnan(blobs[i].u_px) && std::isnan(back[i].u_px)));
    EXPECT_TRUE(same_bits(back[i].v_px, blobs[i].v_px));
    EXPECT_TRUE(same_bits(back[i].intensity, blobs[i].intensity));
    EXPECT_TRUE(same_bits(back[i].hue_deg, blobs[i].hue_deg));
    EXPECT_EQ(back[i].area_px, blobs[i].area_px);
    EXPECT_EQ(back[i].peak, blobs[i].peak);
    EXPECT_EQ(back[i].colour, blobs[i].colour);
  }
  EXPECT_THROW(mimic::recorder::unpack_blobs(packed.data(), 47, "test"), std::runtime_error);
}

TEST(RecorderFile, HashesMatchSha256sum) {
  const auto dir = fresh_dir("hash");
  const std::string text = "rig calibration\n\x01\x02 bytes";
  write_text(dir / "f.bin", text);
  const auto r = mimic_test::run_command("sha256sum " + (dir / "f.bin").string());
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.output.substr(0, 64), mimic::recorder::sha256_hex(text));
}

}  // namespace

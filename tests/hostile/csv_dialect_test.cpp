// The one CSV dialect (mimic/csv_table.hpp) on hostile tables: repeated column names, rows of
// another width, a byte order mark, and a million rows read with memory that follows the poses.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <mimic/csv_table.hpp>
#include <mimic/trajectory_io.hpp>
#include <stdexcept>
#include <string>

#include "support/command.hpp"

namespace {

std::string error_of(const std::string& text) {
  try {
    mimic::parse_pose_csv(text, "p.csv");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kHeader = "frame,t,x,y,z,qw,qx,qy,qz,status";

TEST(CsvDialect, RepeatedColumnNamesAreRefusedNamingBothPositions) {
  // The later 'x' lies beyond every row: this used to index past the row.
  EXPECT_EQ(error_of(std::string(kHeader) + ",x\n0,0,1,2,3,1,0,0,0,ok\n"),
            "p.csv:1: column 'x' is named twice (columns 3 and 11)");
  EXPECT_EQ(error_of("frame,t,x,y,z,qw,qx,qy,status,x,y,z\n"),
            "p.csv:1: column 'x' is named twice (columns 3 and 10)");
}

TEST(CsvDialect, EveryRowHasTheHeadersWidth) {
  EXPECT_EQ(error_of(std::string(kHeader) + "\n0,0,1,2,3,1,0,0\n"),
            "p.csv:2: 8 fields, the header has 10");
  EXPECT_EQ(error_of(std::string(kHeader) + "\n0,0,1,2,3,1,0,0,0,ok,7\n"),
            "p.csv:2: 11 fields, the header has 10");
  // Trailing empty fields are spreadsheet trailing commas: accepted, with the same values.
  const auto p = mimic::parse_pose_csv(std::string(kHeader) + "\n4,0.5,1,2,3,1,0,0,0,ok,,\n", "p");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].frame, 4);
  EXPECT_EQ(p[0].position_mm.z(), 3.0);
}

TEST(CsvDialect, ByteOrderMarkIsAccepted) {
  const std::string text = "\xEF\xBB\xBF" + std::string(kHeader) +
                           "\r\n7,0.25,10.5,-2,3,0,1,0,0,ok\r\n8,0.5,0,0,0,1,0,0,0,lost\r\n";
  const auto p = mimic::parse_pose_csv(text, "bom.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].frame, 7);
  EXPECT_EQ(p[0].t_s, 0.25);
  EXPECT_EQ(p[0].position_mm.x(), 10.5);
  EXPECT_EQ(p[0].orientation.x(), 1.0);
  EXPECT_EQ(p[1].status, mimic::PoseStatus::lost);
  // A BOM elsewhere is data, not a mark: the name is then unknown.
  EXPECT_NE(error_of("# c\n\xEF\xBB\xBF" + std::string(kHeader) + "\n").find("no column 'frame'"),
            std::string::npos);
}

TEST(CsvDialect, GenericTableKeepsItsColumnsWithoutRows) {
  const auto t = mimic::csv::parse_table("a,b,c\n", "t.csv", {"b"});
  EXPECT_EQ(t.col.at("c"), 2u);
  EXPECT_TRUE(t.rows.empty());
}

// A million rows: peak memory of a child that reads them stays near the poses' own size (the
// old reader held the text three times over: 3.17 GB for 66 MB).
TEST(CsvDialect, MillionRowsReadWithMemoryOfThePoses) {
  const auto dir = mimic_test::temp_dir("csv-million");
  const auto file = dir / "poses.csv";
  constexpr int kRows = 1'000'000;
  {
    std::ofstream out(file);
    out << kHeader << "\n";
    char line[160];
    for (int i = 0; i < kRows; ++i) {
      std::snprintf(line, sizeof line, "%d,%.3f,%d.5,-%d.25,%d,1,0,0,0,ok\n", i, i * 0.004, i % 977,
                    i % 331, i % 97);
      out << line;
    }
  }
  const auto text_bytes = std::filesystem::file_size(file);
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  pid_t pid = fork();
  if (pid == 0) {
    long result[3] = {0, 0, 0};
    try {
      const auto poses = mimic::read_pose_csv(file);
      rusage ru{};
      getrusage(RUSAGE_SELF, &ru);
      result[0] = long(poses.size());
      result[1] = ru.ru_maxrss;  // KiB
      result[2] = long(poses.back().position_mm.x() * 100);
    } catch (...) {
    }
    if (write(fds[1], result, sizeof result) != sizeof result) _exit(2);
    _exit(0);
  }
  close(fds[1]);
  long result[3] = {0, 0, 0};
  ASSERT_EQ(read(fds[0], result, sizeof result), ssize_t(sizeof result));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_EQ(result[0], kRows);
  EXPECT_EQ(result[2], long((((kRows - 1) % 977) + 0.5) * 100));
  const double poses_bytes = double(kRows) * sizeof(mimic::MarkerPose);
  const double peak_bytes = double(result[1]) * 1024.0;
  std::printf("1M rows: %.0f MB of text, peak RSS %.0f MB, poses %.0f MB\n", text_bytes / 1e6,
              peak_bytes / 1e6, poses_bytes / 1e6);
  // The poses (with vector growth slack, up to 2x) plus the process's libraries, well under the
  // text's size on top.
  EXPECT_LT(peak_bytes, 2.0 * poses_bytes + 0.5 * double(text_bytes) + 100e6)
      << "peak " << peak_bytes / 1e6 << " MB for " << text_bytes / 1e6 << " MB of text";
  std::filesystem::remove_all(dir);
}

}  // namespace

// Bad takes and misuse: a file that is not SQLite, a SQLite file that is not a take, another
// schema version, a take locked by a live run, two runs recording into one file. Each gets a
// clear error naming the file, and committed data is never lost.
#include <gtest/gtest.h>

#include <mimic/harness.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/recorder/take.hpp>

#include "recording/take_test_util.hpp"

namespace {

using namespace take_test;
namespace rec = mimic::recorder;

std::string replay_pipeline(const fs::path& take) {
  return demonstrator_head() + "  source: {plugin: recording, path: " + take.string() +
         "}\n"
         "  match: {plugin: epipolar_matcher, inputs: {blobs: source.blobs}}\n"
         "  pose: {plugin: marker_pose, inputs: {candidates: match.candidates}}\n"
         "  out: {plugin: poses_csv, inputs: {pose: pose.pose}, path: " +
         (take.parent_path() / "poses.csv").string() + "}\n";
}

mimic_test::CommandResult replay(const fs::path& dir, const fs::path& take) {
  return run_mimic("run --quiet " +
                   write_text(dir / "replay.yaml", replay_pipeline(take)).string());
}

void record(const fs::path& take, int frames) {
  mimic::testing::StageHarness h("recorder", "{path: '" + take.string() + "'}");
  for (int f = 0; f < frames; ++f) {
    const mimic::CameraBlobs cb{{{1.0 * f, 2.0, 3, 4, 5.0, 6.0, 1}}, true, ""};
    mimic::BlobSet s{f, f * 0.04, {cb, cb}};  // two cameras, as the rig
    h.push("blobs", mimic::Packet::make(s, f, s.t_s));
  }
  h.end();
}

void python_sql(const fs::path& file, const std::string& statements) {
  const auto r =
      mimic_test::run_command(std::string(MIMIC_REFERENCE_PYTHON) +
                              " -c \"import sqlite3,sys; db=sqlite3.connect(sys.argv[1]); "
                              "db.executescript(sys.argv[2]); db.commit()\" " +
                              file.string() + " '" + statements + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

TEST(BadTake, NotSqlite) {
  const auto dir = fresh_dir("bad-notsqlite");
  const auto f = write_text(dir / "take.sqlite", "frame,t,x,y,z\n0,0,1,2,3\n");
  const auto r = replay(dir, f);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(f.string() + ": not a SQLite file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "poses.csv"));
}

TEST(BadTake, EmptyFileAndMissingFile) {
  const auto dir = fresh_dir("bad-empty");
  const auto f = write_text(dir / "take.sqlite", "");
  EXPECT_NE(replay(dir, f).output.find("empty file, not a mimic take"), std::string::npos);
  const auto r = replay(dir, dir / "nothing.sqlite");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no such take file"), std::string::npos) << r.output;
}

TEST(BadTake, SqliteButNotATake) {
  const auto dir = fresh_dir("bad-othersqlite");
  const auto f = dir / "take.sqlite";
  python_sql(f, "CREATE TABLE t(x); INSERT INTO t VALUES(1);");
  const auto r = replay(dir, f);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("a SQLite file, but not a mimic take"), std::string::npos) << r.output;
}

TEST(BadTake, OtherSchemaVersion) {
  const auto dir = fresh_dir("bad-version");
  const auto f = dir / "take.sqlite";
  record(f, 5);
  python_sql(f, "PRAGMA user_version=7;");
  const auto r = replay(dir, f);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("take schema version 7; this mimic reads version 1"), std::string::npos)
      << r.output;
  python_sql(f, "PRAGMA user_version=1;");
  EXPECT_EQ(replay(dir, f).exit_code, 0) << "the refusal changed nothing in the take";
}

TEST(BadTake, LockedByALiveRunAndTheRunKeepsRecording) {
  const auto dir = fresh_dir("bad-locked");
  const auto f = dir / "take.sqlite";
  rec::TakeMeta meta;
  meta.note = "live";
  rec::TakeWriter live(f, meta, {});
  mimic::BlobSet s{0, 0.0, {mimic::CameraBlobs{{{1.0, 2.0, 3, 4, 5.0, 6.0, 1}}, true, ""}}};
  live.add_blobs(s, unix_now_s());
  live.commit();
  const auto r = replay(dir, f);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(f.string() + ": locked: a live run is recording this take"),
            std::string::npos)
      << r.output;
  const auto list = run_mimic("takes " + dir.string());
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_NE(list.output.find("locked"), std::string::npos) << list.output;
  s.frame = 1;
  live.add_blobs(s, unix_now_s());
  live.close("end of stream");
  rec::TakeReader reader(f);
  EXPECT_EQ(reader.summary().frames, 2);
}

TEST(BadTake, TwoRunsIntoOneFile) {
  const auto dir = fresh_dir("bad-twice");
  const auto f = dir / "take.sqlite";
  record(f, 12);
  EXPECT_THROW(record(f, 3), std::exception);
  try {
    rec::TakeWriter again(f, {}, {});
    ADD_FAILURE() << "a second writer opened a take";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a take is never overwritten"), std::string::npos)
        << e.what();
  }
  rec::TakeReader reader(f);
  EXPECT_EQ(reader.summary().frames, 12) << "the first take is intact";
  // Both at once: the second run is refused while the first records.
  const auto g = dir / "both.sqlite";
  rec::TakeWriter first(g, {}, {});
  EXPECT_THROW(rec::TakeWriter(g, {}, {}), std::runtime_error);
  first.close("end of stream");
}

TEST(BadTake, ImagesAskedOfATakeWithout) {
  const auto dir = fresh_dir("bad-noimages");
  const auto f = dir / "take.sqlite";
  record(f, 3);
  try {
    mimic::testing::StageHarness h("recording", "{path: '" + f.string() + "', feed: images}");
    h.produce();  // the harness builds the stage at its first use
    ADD_FAILURE() << "replaying images of a take without them";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("has no images"), std::string::npos) << e.what();
  }
}

// A row's camera index out of 0..4096 (set by Python's sqlite3) is refused naming the frame and
// the index as stored, not a wrapped unsigned value.
TEST(BadTake, CameraIndexOutOfRangeIsNamed) {
  const auto dir = fresh_dir("bad-camera-index");
  const auto f = dir / "take.sqlite";
  record(f, 3);
  python_sql(f,
             "UPDATE blobs SET camera=-1 WHERE frame=1 AND camera=1;"
             "UPDATE blobs SET camera=5000 WHERE frame=2 AND camera=1;");
  rec::TakeReader reader(f);
  std::string damage;
  const auto ok = reader.read_frame(0, false, damage);
  ASSERT_TRUE(ok) << damage;
  EXPECT_EQ(ok->blobs.size(), 2u);
  for (const auto& [frame, index] : {std::pair{1, "-1"}, std::pair{2, "5000"}}) {
    try {
      reader.read_frame(frame, false, damage);
      ADD_FAILURE() << "frame " << frame << " read with camera index " << index;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(f.string() + ": frame " + std::to_string(frame) +
                                           ": camera index " + index),
                std::string::npos)
          << e.what();
    }
  }
}

// A meta time that is not a number (edited by Python's sqlite3) is refused naming file and key.
TEST(BadTake, MetaTimeNotANumberIsNamed) {
  const auto dir = fresh_dir("bad-meta-time");
  const auto f = dir / "take.sqlite";
  record(f, 2);
  python_sql(f, "UPDATE meta SET value=\"soon\" WHERE key=\"start_unix_s\";");
  try {
    rec::TakeReader reader(f);
    ADD_FAILURE() << "a take with start_unix_s 'soon' was opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(f.string() + ": meta start_unix_s is 'soon'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace

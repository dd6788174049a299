// The loader accepts real plugins and refuses broken ones, each with one sentence naming the
// file, while the process keeps running.
#include <gtest/gtest.h>

#include <algorithm>
#include <mimic/registry.hpp>

namespace fs = std::filesystem;

namespace {

const mimic::RefusedPlugin* refusal(const mimic::Registry& r, const std::string& file) {
  for (const auto& x : r.refused())
    if (fs::path(x.file).filename() == file) return &x;
  return nullptr;
}

TEST(Loader, LoadsTestPluginAndItsStages) {
  mimic::Registry r({MIMIC_TEST_PLUGIN_DIR});
  ASSERT_TRUE(r.load_file(fs::path(MIMIC_TEST_PLUGIN_DIR) / "test_stages.so"));
  ASSERT_NE(r.find_stage("test_pose_source"), nullptr);
  EXPECT_EQ(r.find_stage("test_pose_source")->spec.role, mimic::StageRole::source);
  EXPECT_EQ(r.find_stage("test_slow")->spec.role, mimic::StageRole::stage);
  EXPECT_NE(r.find_resource("test_resource"), nullptr);
  EXPECT_TRUE(r.refused().empty());
}

TEST(Loader, RefusesAbiMismatchBeforeRunningPluginCode) {
  // The fixture aborts the process from a static constructor if any of its code runs.
  mimic::Registry r;
  EXPECT_FALSE(r.load_file(fs::path(MIMIC_BAD_PLUGIN_DIR) / "abi_mismatch.so"));
  auto* x = refusal(r, "abi_mismatch.so");
  ASSERT_NE(x, nullptr);
  EXPECT_NE(x->reason.find("abi_mismatch.so"), std::string::npos);
  EXPECT_NE(x->reason.find("built for plugin ABI 99.0 but this mimic expects 4.0"),
            std::string::npos)
      << x->reason;
}

TEST(Loader, RefusesLibraryWithoutEntrySymbol) {
  mimic::Registry r;
  EXPECT_FALSE(r.load_file(fs::path(MIMIC_BAD_PLUGIN_DIR) / "no_entry.so"));
  auto* x = refusal(r, "no_entry.so");
  ASSERT_NE(x, nullptr);
  EXPECT_NE(x->reason.find("is not a mimic plugin: it exports no 'mimic_plugin_entry' symbol"),
            std::string::npos)
      << x->reason;
}

TEST(Loader, RefusesTextFileNamedSo) {
  mimic::Registry r;
  EXPECT_FALSE(r.load_file(fs::path(MIMIC_BAD_PLUGIN_DIR) / "not_a_library.so"));
  auto* x = refusal(r, "not_a_library.so");
  ASSERT_NE(x, nullptr);
  EXPECT_NE(x->reason.find("not_a_library.so is not a shared library"), std::string::npos)
      << x->reason;
}

TEST(Loader, RefusesPluginWhoseRegistrationThrows) {
  mimic::Registry r;
  EXPECT_FALSE(r.load_file(fs::path(MIMIC_BAD_PLUGIN_DIR) / "throws.so"));
  auto* x = refusal(r, "throws.so");
  ASSERT_NE(x, nullptr);
  EXPECT_NE(x->reason.find("failed to register its stages: cannot find my calibration table"),
            std::string::npos)
      << x->reason;
}

TEST(Loader, RefusesOtherToolchain) {
  mimic::Registry r;
  EXPECT_FALSE(r.load_file(fs::path(MIMIC_BAD_PLUGIN_DIR) / "toolchain.so"));
  auto* x = refusal(r, "toolchain.so");
  ASSERT_NE(x, nullptr);
  EXPECT_NE(x->reason.find("was built with toolchain 'libc++-17000 mimic-0.0.1'"),
            std::string::npos)
      << x->reason;
}

TEST(Loader, RefusesDuplicateStageNamingBothFiles) {
  mimic::Registry r;
  EXPECT_TRUE(r.load_file(fs::path(MIMIC_BAD_PLUGIN_DIR) / "dup_a.so"));
  EXPECT_FALSE(r.load_file(fs::path(MIMIC_BAD_PLUGIN_DIR) / "dup_b.so"));
  auto* x = refusal(r, "dup_b.so");
  ASSERT_NE(x, nullptr);
  EXPECT_NE(x->reason.find("dup_b.so registers stage kind 'dup_stage'"), std::string::npos);
  EXPECT_NE(x->reason.find("dup_a.so already provides"), std::string::npos) << x->reason;
  // The first registration is kept and works.
  EXPECT_NE(r.find_stage("dup_stage"), nullptr);
}

TEST(Loader, ScanningABrokenFolderKeepsGoingAndListsEveryRefusal) {
  mimic::Registry r({MIMIC_BAD_PLUGIN_DIR});
  r.load_all();
  std::vector<std::string> refused;
  for (const auto& x : r.refused()) refused.push_back(fs::path(x.file).filename());
  for (const char* f : {"abi_mismatch.so", "no_entry.so", "not_a_library.so", "throws.so",
                        "toolchain.so", "dup_b.so"})
    EXPECT_NE(std::find(refused.begin(), refused.end(), f), refused.end()) << f;
  EXPECT_NE(r.find_stage("dup_stage"), nullptr);
}

TEST(Loader, MissingFileIsRefusedNotFatal) {
  mimic::Registry r;
  EXPECT_FALSE(r.load_file("/nonexistent/plugin.so"));
  ASSERT_EQ(r.refused().size(), 1u);
  EXPECT_NE(r.refused()[0].reason.find("/nonexistent/plugin.so does not exist"), std::string::npos);
}

TEST(Loader, LoadsOnlyThePluginNamedLikeTheStageKind) {
  mimic::Registry r({MIMIC_TEST_PLUGIN_DIR});
  ASSERT_NE(r.require_stage("fixture_b"), nullptr);
  ASSERT_EQ(r.loaded().size(), 1u);
  EXPECT_EQ(fs::path(r.loaded()[0].file).filename(), "fixture_b.so");
}

TEST(Loader, FallsBackToScanningForAKindInAnotherFile) {
  mimic::Registry r({MIMIC_TEST_PLUGIN_DIR});
  ASSERT_NE(r.require_stage("test_sink"), nullptr);  // lives in test_stages.so
  EXPECT_EQ(r.require_stage("no_such_kind"), nullptr);
}

TEST(Loader, SuggestsClosestNames) {
  auto c = mimic::closest_names("led_blob", {"led_blobs", "marker_pose", "blobs_csv"});
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c.front(), "led_blobs");
  EXPECT_TRUE(mimic::closest_names("zzzzzzzz", {"led_blobs"}).empty());
}

}  // namespace

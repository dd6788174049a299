// The stage harness drives one stage through its real .so.
#include <gtest/gtest.h>

#include <mimic/diagnostics.hpp>
#include <mimic/harness.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/packets/trajectory.hpp>

namespace {

TEST(Harness, PushEndAndCollect) {
  mimic::testing::StageHarness h("test_accumulator", "{}", {MIMIC_TEST_PLUGIN_DIR});
  for (int i = 0; i < 5; ++i) {
    mimic::MarkerPose p;
    p.frame = i;
    p.position_mm.x() = 10.0 * i;
    h.push("poses", mimic::Packet::make(p, i, 0.04 * i));
  }
  EXPECT_TRUE(h.packets("trajectory").empty());
  h.end();
  auto t = h.outputs<mimic::Trajectory>("trajectory");
  ASSERT_EQ(t.size(), 1u);
  ASSERT_EQ(t[0].pieces.at(0).size(), 5u);
  EXPECT_DOUBLE_EQ(t[0].pieces[0][4].position_mm.x(), 40.0);
}

TEST(Harness, RunsASource) {
  mimic::testing::StageHarness h("test_pose_source", "count: 7", {MIMIC_TEST_PLUGIN_DIR});
  EXPECT_EQ(h.run_source(), 8u);  // seven poses, then the end
  EXPECT_EQ(h.packets("poses").size(), 7u);
}

TEST(Harness, ValidatesParametersLikeAPipeline) {
  try {
    mimic::testing::StageHarness h("test_pose_source", "count: -3", {MIMIC_TEST_PLUGIN_DIR});
    FAIL() << "accepted count -3";
  } catch (const mimic::ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("must be >= 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mimic::testing::StageHarness("no_such_stage", "{}", {MIMIC_TEST_PLUGIN_DIR}),
               std::runtime_error);
}

TEST(Harness, ResourcesByKindAndWrongPortType) {
  mimic::testing::StageHarness h("test_params", "{}", {MIMIC_TEST_PLUGIN_DIR});
  EXPECT_THROW(h.push("poses", mimic::Packet::make(mimic::MarkerPose{})), std::runtime_error);
  h.resource("marker", "test_resource", "value: 3");
  EXPECT_THROW(h.push("poses", mimic::Packet::make(mimic::Trajectory{})), std::logic_error);
  h.push("poses", mimic::Packet::make(mimic::MarkerPose{}));
  EXPECT_EQ(h.packets("poses").size(), 1u);
}

}  // namespace

// Typed edges: a resource is read back only as the kind it was loaded as, a stage reads only the
// resources it declared, and which packets a live edge may drop is the packet type's declaration.
#include <gtest/gtest.h>

#include <mimic/marker_model.hpp>
#include <mimic/packets/blobs.hpp>
#include <mimic/packets/candidates.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/packets/io_event.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/packets/trajectory.hpp>
#include <mimic/rig_calibration.hpp>
#include <mimic/robot_cell.hpp>
#include <mimic/stage.hpp>

namespace {

struct Opts {
  std::string file;
};

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(Resources, ReadBackAsTheKindTheyWereLoadedAs) {
  mimic::Resources r;
  auto marker = std::make_shared<const mimic::MarkerModel>();
  r.add<mimic::MarkerModel>("marker", marker);
  r.add("rig", "rig_calibration", std::make_shared<const mimic::RigCalibration>());
  EXPECT_EQ(r.get<mimic::MarkerModel>("marker").get(), marker.get());
  EXPECT_NO_THROW(r.get<mimic::RigCalibration>("rig"));
  EXPECT_EQ(message_of([&] { r.get<mimic::RigCalibration>("marker"); }),
            "resource 'marker' is a 'marker_model', read as a 'rig_calibration'");
  EXPECT_EQ(message_of([&] { r.get<mimic::RobotCell>("rig"); }),
            "resource 'rig' is a 'rig_calibration', read as a 'robot'");
  EXPECT_EQ(message_of([&] { r.get<mimic::RobotCell>("robot"); }),
            "resource 'robot' is not available");
}

TEST(Resources, AStageReadsOnlyTheResourcesItDeclared) {
  mimic::StageSpec spec;
  spec.name("reader");
  spec.resource<mimic::MarkerModel>("marker");
  spec.bind_path("file", &Opts::file);
  mimic::Resources r;
  r.add<mimic::MarkerModel>("m1", std::make_shared<const mimic::MarkerModel>());
  mimic::StageContext ctx;
  ctx.name = "read";
  ctx.spec = &spec;
  ctx.resources = &r;
  ctx.params.set("marker", std::string("m1"));
  EXPECT_NO_THROW(ctx.resource<mimic::MarkerModel>("marker"));
  EXPECT_EQ(message_of([&] { ctx.resource<mimic::RigCalibration>("marker"); }),
            "stage 'read' (reader) declares resource parameter 'marker' of kind 'marker_model' "
            "but reads it as a 'rig_calibration'");
  EXPECT_EQ(message_of([&] { ctx.resource<mimic::RigCalibration>("rig"); }),
            "stage 'read' (reader) reads resource parameter 'rig', which it does not declare as "
            "a resource");
  EXPECT_EQ(spec.find_param("marker")->resource_kind, "marker_model");
}

TEST(PacketTypes, LiveEdgesMayDropOnlyWhatTheTypeAllows) {
  EXPECT_TRUE(mimic::packet_droppable<mimic::FrameSet>());
  EXPECT_TRUE(mimic::packet_droppable<mimic::BlobSet>());
  EXPECT_TRUE(mimic::packet_droppable<mimic::CandidateSet>());
  EXPECT_FALSE(mimic::packet_droppable<mimic::MarkerPose>());
  EXPECT_FALSE(mimic::packet_droppable<mimic::IoEvent>());
  EXPECT_FALSE(mimic::packet_droppable<mimic::Trajectory>());
  mimic::StageSpec s;
  s.input<mimic::BlobSet>("blobs").output<mimic::MarkerPose>("poses");
  EXPECT_TRUE(s.inputs()[0].droppable);
  EXPECT_FALSE(s.outputs()[0].droppable);
}

}  // namespace

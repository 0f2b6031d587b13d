// The simulated driver's camera path: events only for what the camera sees, with
// the text and observation the classifier and planner expect.
#include <gtest/gtest.h>

#include <cstdio>

#include "comuros/driver_sim/camera_watcher.h"
#include "fixture.h"

namespace comuros::driver_sim {
namespace {

using testing::entity;

perception::Scene scene() {
  perception::Scene s;
  s.robots = {testing::quadruped("robot_dog"), testing::wheeled("burger")};
  s.objects = {{"green_object", "green", 0.12}, {"blue_ball", "blue", 0.12}};
  perception::Fixture box;
  box.name = "box";
  box.kind = perception::FixtureKind::kContainer;
  box.x = 2.5;
  box.y = 0.6;
  box.size_x_m = 0.5;
  box.size_y_m = 0.4;
  box.height_m = 0.1;
  s.fixtures = {box};
  return s;
}

// burger watching (heading `burger_theta`) while the dog carries the object, or after it fell.
WorldState world(double t, bool fallen, double burger_theta = 1.57) {
  WorldState w;
  w.world("w");
  w.sim_time(t);
  w.entities().push_back(entity("robot_dog", "robot", 1.5, 0.0, 0.0, 0.0, "floor", "standing"));
  w.entities().push_back(entity("burger", "robot", 2.0, -1.2, 0.0, burger_theta));
  if (fallen) w.entities().push_back(entity("green_object", "object", 1.25, 0.0));
  else w.entities().push_back(entity("green_object", "object", 1.5, 0.0, 0.45, 0.0, "robot_dog"));
  return w;
}

CameraWatcher watcher(perception::PerceptionConfig config = testing::camera_config(testing::forward_camera())) {
  return CameraWatcher("burger", perception::Observer(scene(), std::move(config), "burger"));
}

TEST(CameraWatcher, OneEventForAFallSeenByTheCamera) {
  CameraWatcher w = watcher();
  EXPECT_TRUE(w.update(world(0.0, false)).empty());
  ASSERT_TRUE(w.last_frame());
  ASSERT_EQ(w.last_frame()->sightings.size(), 1u) << "the object is seen on the carrier";
  EXPECT_EQ(w.last_frame()->sightings[0].observation.support(), "robot_dog");
  auto events = w.update(world(0.25, true));
  ASSERT_EQ(events.size(), 1u);
  const RawEvent& event = events[0];
  EXPECT_EQ(event.source(), "burger");
  EXPECT_EQ(event.text().rfind("green_object fell from robot_dog onto the floor at (1.", 0), 0u) << event.text();
  ASSERT_EQ(event.observations().size(), 1u);
  const Observation& o = event.observations()[0];
  EXPECT_EQ(o.object(), "green_object");
  EXPECT_EQ(o.relation(), "fell");
  EXPECT_EQ(o.support(), "floor");
  EXPECT_TRUE(o.has_position());
  EXPECT_NEAR(o.x(), 1.25, 0.08);
  EXPECT_NEAR(o.y(), 0.0, 0.08);
  char where[64];
  std::snprintf(where, sizeof where, "(%.2f, %.2f)", o.x(), o.y());
  EXPECT_NE(event.text().find(where), std::string::npos) << "the text gives the camera's estimate";
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(w.update(world(0.5 + i * 0.25, true)).empty()) << "once per fall";
}

TEST(CameraWatcher, AFallOutOfViewIsReportedWhenTheCameraTurnsToIt) {
  CameraWatcher w = watcher();
  (void)w.update(world(0.0, false, -1.57));          // facing away
  EXPECT_TRUE(w.update(world(0.25, true, -1.57)).empty());
  EXPECT_TRUE(w.update(world(0.5, true, -1.57)).empty());
  EXPECT_EQ(w.update(world(0.75, true, 1.57)).size(), 1u);  // turned around
}

TEST(CameraWatcher, NothingWhenTheCameraCannotSeeIt) {
  perception::PerceptionConfig blind = testing::camera_config(testing::forward_camera());
  blind.noise.occluders = {cv::Rect2d(0.0, 0.0, 1.0, 1.0)};
  CameraWatcher w = watcher(blind);
  (void)w.update(world(0.0, false));
  for (int i = 1; i < 5; ++i) EXPECT_TRUE(w.update(world(i * 0.25, true)).empty());
}

TEST(CameraWatcher, FramesAtTheConfiguredPeriod) {
  CameraWatcher w = watcher();
  (void)w.update(world(0.0, false));
  EXPECT_TRUE(w.update(world(0.05, true)).empty()) << "no frame before 0.2 s: not seen yet";
  EXPECT_EQ(w.update(world(0.2, true)).size(), 1u);
}

TEST(CameraWatcher, AnObjectOutsideTheBoxItWasIn) {
  CameraWatcher w = watcher();
  WorldState in = world(0.0, false);
  in.entities().push_back(entity("blue_ball", "object", 2.5, 0.6, 0.0, 0.0, "box"));
  (void)w.update(in);
  WorldState out = world(0.25, false);
  out.entities().push_back(entity("blue_ball", "object", 2.2, 0.1));
  auto events = w.update(out);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].text().rfind("blue_ball outside box, on the floor at (2.", 0), 0u) << events[0].text();
  EXPECT_EQ(events[0].observations()[0].relation(), "outside");
  EXPECT_EQ(events[0].observations()[0].support(), "floor");
}

TEST(CameraWatcher, AnObjectTheTeamDoesNotKnowIsReportedFoundOnceWhenSeen) {
  CameraWatcher w = watcher();
  w.look_out_for({"blue_ball"});
  WorldState hidden = world(0.0, false, -1.57);  // facing away
  hidden.entities().push_back(entity("blue_ball", "object", 2.2, 0.1));
  EXPECT_TRUE(w.update(hidden).empty()) << "not found while out of view";
  WorldState seen = world(0.25, false);
  seen.entities().push_back(entity("blue_ball", "object", 2.2, 0.1));
  auto events = w.update(seen);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].text().rfind("found blue_ball at (2.", 0), 0u) << events[0].text();
  ASSERT_EQ(events[0].observations().size(), 1u);
  const Observation& o = events[0].observations()[0];
  EXPECT_EQ(o.relation(), "found");
  EXPECT_EQ(o.support(), "floor");
  EXPECT_NEAR(o.x(), 2.2, 0.08);
  EXPECT_NEAR(o.y(), 0.1, 0.08);
  for (int i = 0; i < 4; ++i) {
    WorldState again = world(0.5 + i * 0.25, false);
    again.entities().push_back(entity("blue_ball", "object", 2.2, 0.1));
    EXPECT_TRUE(w.update(again).empty()) << "found once";
  }
}

}  // namespace
}  // namespace comuros::driver_sim

// People in scenarios: the walking modes (back and forth, once then stand or leave, stand) and
// their scenario keys.
#include <gtest/gtest.h>

#include <cmath>

#include "edgeloc/core/geometry.h"
#include "edgeloc/sim/people.h"
#include "edgeloc/sim/scenario.h"

#include "sim_test_camera.h"

using namespace edgeloc;
using namespace edgeloc::sim;

namespace {

PersonSpec straightWalker() {
  PersonSpec s;
  s.path = {Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0), Eigen::Vector2d(2, 2)};  // 4 m
  s.speed = 1.0;
  s.start_time = 1.0;
  return s;
}

const char* kHead = "start: {x: 1, y: 2, theta_deg: 0}\nsegments:\n  - {straight: 1.0}\n";

}  // namespace

TEST(SimPeople, DefaultModeStillWalksBackAndForth) {
  const PersonSpec s = straightWalker();
  EXPECT_EQ(s.mode, PersonSpec::Mode::BackAndForth);
  // 4 m path, start at 1 s: at t = 7 s it has walked 6 m, i.e. 2 m back from the end.
  const PersonState st = personStateAt(s, 7.0);
  EXPECT_NEAR((st.p - Eigen::Vector2d(2, 0)).norm(), 0.0, 1e-9);
  EXPECT_TRUE(st.moving);
  EXPECT_TRUE(st.visible);
}

TEST(SimPeople, OnceWalksThePathAndStandsAtItsEnd) {
  PersonSpec s = straightWalker();
  s.mode = PersonSpec::Mode::Once;
  EXPECT_NEAR(personStateAt(s, 0.5).p.norm(), 0.0, 1e-12);  // before the start: at path[0]
  EXPECT_FALSE(personStateAt(s, 0.5).moving);
  const PersonState mid = personStateAt(s, 4.0);  // 3 m walked: on the second leg
  EXPECT_NEAR((mid.p - Eigen::Vector2d(2, 1)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(angleDiff(mid.heading, kPi / 2)), 0.0, 1e-9);
  EXPECT_TRUE(mid.moving);
  for (double t : {5.0, 6.0, 100.0}) {  // done at 5 s; stands at the end, facing the last leg
    const PersonState end = personStateAt(s, t);
    EXPECT_NEAR((end.p - Eigen::Vector2d(2, 2)).norm(), 0.0, 1e-9) << t;
    EXPECT_NEAR(std::abs(angleDiff(end.heading, kPi / 2)), 0.0, 1e-9) << t;
    EXPECT_FALSE(end.moving) << t;
    EXPECT_TRUE(end.visible) << t;
  }
  // Standing still: the legs do not swing (the same body at two later times).
  const auto a = personParts(s, personStateAt(s, 6.0)), b = personParts(s, personStateAt(s, 7.3));
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE(a[i].pose.isApprox(b[i].pose, 1e-12)) << "part " << i;
}

TEST(SimPeople, OnceWithLeaveDisappearsAtTheEnd) {
  PersonSpec s = straightWalker();
  s.mode = PersonSpec::Mode::Once;
  s.leave = true;
  EXPECT_TRUE(personStateAt(s, 4.9).visible);
  EXPECT_FALSE(personStateAt(s, 5.1).visible);
  PersonSpec bad = straightWalker();
  bad.leave = true;  // leave only makes sense for once
  EXPECT_THROW(bad.validate("people[0]"), std::invalid_argument);
}

TEST(SimPeople, StandStaysPutFacingTheSecondPoint) {
  PersonSpec s;
  s.mode = PersonSpec::Mode::Stand;
  s.path = {Eigen::Vector2d(3, 1)};  // one point is enough for a standing person
  EXPECT_NO_THROW(s.validate());
  EXPECT_NEAR((personStateAt(s, 10.0).p - Eigen::Vector2d(3, 1)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(personStateAt(s, 10.0).moving);
  s.path.push_back(Eigen::Vector2d(3, 0));
  EXPECT_NEAR(std::abs(angleDiff(personStateAt(s, 3.0).heading, -kPi / 2)), 0.0, 1e-12);
  PersonSpec none;
  none.mode = PersonSpec::Mode::Stand;
  EXPECT_THROW(none.validate(), std::invalid_argument);
}

TEST(SimPeople, ScenarioModeKeys) {
  const Scenario sc =
      parseScenarioYaml(std::string(kHead) +
                            "people:\n"
                            "  - {path: [[0, 0], [4, 0]]}\n"
                            "  - {path: [[0, 0], [4, 0]], mode: once, leave: true}\n"
                            "  - {path: [[1, 1]], mode: stand}\n",
                        "t");
  ASSERT_EQ(sc.people.size(), 3u);
  EXPECT_EQ(sc.people[0].mode, PersonSpec::Mode::BackAndForth);
  EXPECT_EQ(sc.people[1].mode, PersonSpec::Mode::Once);
  EXPECT_TRUE(sc.people[1].leave);
  EXPECT_EQ(sc.people[2].mode, PersonSpec::Mode::Stand);
  EXPECT_NE(errorOf(std::string(kHead) + "people:\n  - {path: [[0, 0], [4, 0]], mode: run}\n")
                .find("people[0].mode"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kHead) + "people:\n  - {path: [[0, 0], [4, 0]], leave: true}\n")
                .find("leave"),
            std::string::npos);
}

// The table-1 scenario generator (tools/eval_recognition.cpp): every run's five objects stand
// apart (none inside another, also when standing still, where five do not fit 0.7 m apart along
// the path), beside the path, and the same seed gives the same layout.
#include <cmath>

#include <gtest/gtest.h>

#include "tools/eval_recognition.hpp"

namespace fovea::testing {
namespace {

double radius(const json& o) {
  if (o.contains("size")) return 0.5 * std::hypot(o["size"][0].get<double>(), o["size"][1].get<double>());
  return 0.5 * o["diameter"].get<double>();
}

TEST(RecognitionLayout, ObjectsNeverStandInsideEachOther) {
  for (double speed : {0.0, 0.1, 0.2, 0.3})
    for (uint64_t seed = 1; seed <= 300; ++seed) {
      const json s = cli::recognition_scenario(speed, seed * 7919, "robot.json");
      const json& objects = s["world"]["objects"];
      ASSERT_EQ(objects.size(), 5u);
      for (size_t i = 0; i < objects.size(); ++i) {
        const double y = objects[i]["pos"][1].get<double>();
        EXPECT_GE(y, 1.2);
        EXPECT_LE(y, 3.0);
        for (size_t j = 0; j < i; ++j) {
          const double gap = std::hypot(objects[i]["pos"][0].get<double>() - objects[j]["pos"][0].get<double>(),
                                        objects[i]["pos"][1].get<double>() - objects[j]["pos"][1].get<double>());
          EXPECT_GE(gap, radius(objects[i]) + radius(objects[j]) + 0.05)
              << "speed " << speed << " seed " << seed * 7919 << ": objects " << j << " and " << i;
        }
      }
    }
}

TEST(RecognitionLayout, TheSeedFixesTheLayout) {
  EXPECT_EQ(cli::recognition_scenario(0, 42, "r.json"), cli::recognition_scenario(0, 42, "r.json"));
  EXPECT_NE(cli::recognition_scenario(0, 42, "r.json")["world"]["objects"],
            cli::recognition_scenario(0, 43, "r.json")["world"]["objects"]);
}

}  // namespace
}  // namespace fovea::testing

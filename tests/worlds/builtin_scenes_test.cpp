#include "groundstar/worlds/builtin_scenes.hpp"

#include <gtest/gtest.h>

#include "groundstar/worlds/voxelizer.hpp"
#include "support/test_util.hpp"

namespace groundstar::worlds {
namespace {

TEST(BuiltinScenes, PaperScenesHaveThePapersObstacleCounts) {
  const World s1 = builtin_scene("paper-s1");
  const World s2 = builtin_scene("paper-s2");
  EXPECT_EQ(s1.boxes.size(), 47u);
  EXPECT_EQ(s2.boxes.size(), 78u);
  for (const World* w : {&s1, &s2}) {
    EXPECT_EQ(w->grid.size_cells, (std::array<std::int32_t, 3>{128, 128, 128}));
    EXPECT_DOUBLE_EQ(w->grid.resolution_m, 0.5);
    EXPECT_TRUE(w->floor);
    ASSERT_TRUE(w->start_m && w->goal_m);
    const VoxelizedWorld v = voxelize(*w);
    // Start and goal rest on the free floor.
    EXPECT_FALSE(v.occupancy.occupied(w->grid.cell_of(*w->start_m)));
    EXPECT_FALSE(v.occupancy.occupied(w->grid.cell_of(*w->goal_m)));
  }
}

TEST(BuiltinScenes, SameSeedSameSceneOtherSeedOtherScene) {
  const World a = builtin_scene("paper-s2", {7});
  const World b = builtin_scene("paper-s2", {7});
  const World c = builtin_scene("paper-s2", {8});
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_NE(a.mesh.vertices, c.mesh.vertices);
}

TEST(BuiltinScenes, UnknownNameIsAnInputError) {
  EXPECT_FALSE(is_builtin_scene("paper-s3"));
  EXPECT_TRUE(::groundstar::testing::FailsWith([] { builtin_scene("paper-s3"); },
                                               {"paper-s3", "paper-s1"}));
}

}  // namespace
}  // namespace groundstar::worlds

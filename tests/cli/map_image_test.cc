// ffsm map --image: the colour bar's red floor label and its title do not overlap,
// measured on librsvg's rendering of the written SVG (the PNG is drawn from it).
#include <gtest/gtest.h>
#include <librsvg/rsvg.h>

#include "tests/cli/cli_run.h"

namespace proofline::cli_test {
namespace {

TEST(MapImage, FloorLabelAndColourBarTitleDoNotOverlapAndFitTheCanvas) {
  ScratchDirectory dir("cli-map");
  const Outcome run = shell(
      dir,
      bin("ffsm") +
          " map --q 0 -1.2 0.35 -0.9 1.3 0 --axes 3 5 --resolution 16 --floor 0.025 --image m.svg");
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string svg = read_file(dir.file("m.svg"));
  GError* error = nullptr;
  RsvgHandle* handle =
      rsvg_handle_new_from_data(reinterpret_cast<const guint8*>(svg.data()), svg.size(), &error);
  ASSERT_NE(handle, nullptr);
  double width = 0, height = 0;
  rsvg_handle_get_intrinsic_size_in_pixels(handle, &width, &height);
  const RsvgRectangle viewport{0, 0, width, height};
  RsvgRectangle floor{}, title{}, logical{};
  ASSERT_TRUE(rsvg_handle_has_sub(handle, "#floor-label"))
      << "the floor is outside the map's range";
  ASSERT_TRUE(rsvg_handle_get_geometry_for_layer(handle, "#floor-label", &viewport, &floor,
                                                 &logical, &error));
  ASSERT_TRUE(rsvg_handle_get_geometry_for_layer(handle, "#bar-title", &viewport, &title, &logical,
                                                 &error));
  g_object_unref(handle);
  const bool apart = floor.x + floor.width <= title.x || title.x + title.width <= floor.x ||
                     floor.y + floor.height <= title.y || title.y + title.height <= floor.y;
  EXPECT_TRUE(apart) << "floor label x " << floor.x << "+" << floor.width << ", title x " << title.x
                     << "+" << title.width;
  EXPECT_LE(title.x + title.width, width);
  EXPECT_LE(floor.x + floor.width, width);
}

}  // namespace
}  // namespace proofline::cli_test

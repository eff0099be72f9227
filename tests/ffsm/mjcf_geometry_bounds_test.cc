// The loader refuses non-finite or absurd geometry that MuJoCo compiles without
// complaint: each case is the shipped default model with one number changed.
#include <gtest/gtest.h>

#include <string>

#include "src/common/error.h"
#include "src/ffsm/mjcf_loader.h"
#include "src/models/default_model.h"

namespace proofline::ffsm {
namespace {

// The default model with the first `from` after `anchor` replaced by `to`.
std::string edited(const std::string& anchor, const std::string& from, const std::string& to) {
  std::string xml = models::default_model_xml();
  const std::size_t at = xml.find(from, xml.find(anchor));
  EXPECT_NE(at, std::string::npos) << from;
  return xml.replace(at, from.size(), to);
}

// The loader's one-line error for `xml`, or "" when it loads.
std::string load_error(const std::string& xml) {
  try {
    const MjModelPtr compiled = compile_mjcf_text(xml, "edited.xml");
    model_from_mujoco(*compiled, kDefaultFrame, "edited.xml");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(MjcfGeometryBoundsTest, TheUneditedModelLoads) {
  EXPECT_EQ(load_error(models::default_model_xml()), "");
}

TEST(MjcfGeometryBoundsTest, NanPositionIsRefused) {
  const std::string error =
      load_error(edited("<body name=\"link3\"", "pos=\"-0.287507 0 0\"", "pos=\"nan 0 0\""));
  // MuJoCo reads it as 0 with a warning; the loader refuses the file.
  EXPECT_EQ(error.rfind("edited.xml: expected finite numbers, found NaN", 0), 0u) << error;
}

TEST(MjcfGeometryBoundsTest, InfinitePositionIsRefused) {
  const std::string error =
      load_error(edited("<body name=\"link3\"", "pos=\"-0.287507 0 0\"", "pos=\"-inf 0 0\""));
  EXPECT_NE(error.find("body 'link3' pos (m): expected finite numbers"), std::string::npos)
      << error;
}

TEST(MjcfGeometryBoundsTest, HugeOffsetIsRefused) {
  const std::string error =
      load_error(edited("<body name=\"link3\"", "pos=\"-0.287507 0 0\"", "pos=\"1e300 0 0\""));
  EXPECT_NE(error.find("body 'link3' pos (m): expected values within ±1000"), std::string::npos)
      << error;
}

TEST(MjcfGeometryBoundsTest, ZeroQuaternionIsRefused) {
  const std::string error =
      load_error(edited("<body name=\"link2\"",
                        "quat=\"0.7071067811865476 0.7071067811865476 0 0\"", "quat=\"0 0 0 0\""));
  EXPECT_NE(error.find("quat"), std::string::npos) << error;
  EXPECT_NE(error.find("edited.xml"), std::string::npos) << error;
}

TEST(MjcfGeometryBoundsTest, TooManyBodiesAreRefused) {
  std::string extra;
  for (int i = 0; i <= kMaxBodies; ++i) extra += "<body name=\"extra" + std::to_string(i) + "\"/>";
  std::string xml = models::default_model_xml();
  xml.insert(xml.find("<worldbody>") + std::string("<worldbody>").size(), extra);
  const std::string error = load_error(xml);
  EXPECT_NE(error.find("expected at most " + std::to_string(kMaxBodies) + " bodies"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace proofline::ffsm

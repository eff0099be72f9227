// Loading MJCF of several styles, and refusing what is not a free flyer with one line
// that names the file and the problem.
#include "src/ffsm/mjcf_loader.h"

#include <gtest/gtest.h>
#include <linux/capability.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "src/common/error.h"
#include "tests/ffsm/mujoco_reference.h"

namespace proofline::ffsm {
namespace {

class Loader : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& xml) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << xml;
    return path;
  }
  // The message of the InputError that loading `path` throws ("" if none).
  std::string load_error(const std::string& path, const std::string& frame = "cam") {
    try {
      load_model(path, frame);
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  }
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() / ("ffsm_loader_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

// A minimal free flyer with `hinges` hinges and the site "cam" on the last link.
std::string chain_xml(int hinges, bool free_joint = true, const std::string& site = "cam") {
  std::string xml = "<mujoco><worldbody><body name=\"b\">";
  if (free_joint) xml += "<freejoint/>";
  xml += "<geom size=\"0.1\" mass=\"5\"/>";
  for (int i = 0; i < hinges; ++i) {
    xml +=
        "<body pos=\"0 0 0.1\"><joint type=\"hinge\" axis=\"0 1 0\"/><geom size=\"0.02\" "
        "mass=\"1\"/>";
  }
  xml += "<site name=\"" + site + "\"/>";
  for (int i = 0; i < hinges; ++i) xml += "</body>";
  xml += "</body></worldbody></mujoco>";
  return xml;
}

bool one_line(const std::string& text) { return text.find('\n') == std::string::npos; }

TEST_F(Loader, EmbeddedDefaultEqualsTheShippedFile) {
  const Model embedded = load_default_model();
  const Model file = load_model(testing::default_model_path());
  EXPECT_EQ(embedded.name, "free_flyer_ur3_x118");
  EXPECT_EQ(embedded.total_mass(), file.total_mass());
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(embedded.joint_placement[i].translation, file.joint_placement[i].translation);
    EXPECT_EQ(embedded.link[i].inertia, file.link[i].inertia);
  }
}

TEST_F(Loader, DefaultModelLinkInertiaIsTheDesignCylinder) {
  // Link 2 (upper arm): 3.42 kg, CoM at mid-segment, cylinder r = 0.04 along x.
  const Model model = load_default_model();
  const double length = 0.24365 * 1.18, mass = 3.42, r = 0.04;
  EXPECT_NEAR(model.link[1].mass, mass, 1e-15);
  EXPECT_NEAR(model.link[1].com.x(), -length / 2, 1e-15);
  EXPECT_NEAR(model.link[1].inertia(0, 0), mass * r * r / 2, 1e-9);
  EXPECT_NEAR(model.link[1].inertia(1, 1), mass * (3 * r * r + length * length) / 12, 1e-9);
  EXPECT_NEAR(model.base.inertia(2, 2), 10.0 * (0.25 * 0.25 + 0.2 * 0.2) / 5, 1e-12);
}

TEST_F(Loader, StyledModelLoadsWithWeldedBodiesMerged) {
  const Model model = load_model(testing::testdata("styled_defaults.xml"));
  EXPECT_EQ(model.base_name, "spacecraft");
  EXPECT_EQ(model.joint_names[0], "shoulder_pan");
  EXPECT_EQ(model.joint_names[5], "wrist_3");
  EXPECT_NEAR(model.base.mass, 45.0, 1e-12);  // spacecraft 42 + solar panel 3
}

TEST_F(Loader, SiteNameIsSelectable) {
  const Model model = load_model(testing::testdata("dh_site_named.xml"), "tool_camera");
  EXPECT_EQ(model.frame_name, "tool_camera");
  EXPECT_EQ(model.base_name, "bus");
}

TEST_F(Loader, MissingFileIsNamed) {
  const std::string message = load_error((dir_ / "absent.xml").string());
  EXPECT_NE(message.find("absent.xml: cannot open the file"), std::string::npos) << message;
}

// A file that is there but cannot be read is the system's failure, not bad input:
// EnvironmentError (exit 4). Root reads any file, so the child drops the two
// capabilities that let it, and reports which error it got by its exit status.
TEST_F(Loader, UnreadableFileIsAnEnvironmentError) {
  const std::string path = write("unreadable.xml", "<mujoco/>\n");
  std::filesystem::permissions(path, std::filesystem::perms::none);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct data[2] = {};
    if (::syscall(SYS_capget, &header, data) != 0) ::_exit(10);
    for (int cap : {CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH}) data[0].effective &= ~(1u << cap);
    if (::syscall(SYS_capset, &header, data) != 0) ::_exit(11);
    try {
      load_model(path, "cam");
    } catch (const EnvironmentError& error) {
      ::_exit(std::string(error.what()).find("Permission denied") != std::string::npos ? 0 : 12);
    } catch (const InputError&) {
      ::_exit(13);
    } catch (...) {
      ::_exit(14);
    }
    ::_exit(15);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10/11: capabilities not dropped, 13: InputError, "
                                       "14: another exception, 15: the file was read";
}

TEST_F(Loader, InvalidXmlIsOneLineNamingTheFile) {
  const std::string path = write("broken.xml", "<mujoco><worldbody><body>\n</mujoco>\n");
  const std::string message = load_error(path);
  EXPECT_EQ(message.rfind(path + ": MuJoCo could not compile the MJCF", 0), 0u) << message;
  EXPECT_TRUE(one_line(message));
}

TEST_F(Loader, ModelWithoutFreeJointIsRefused) {
  const std::string message = load_error(write("fixed.xml", chain_xml(6, false)));
  EXPECT_NE(message.find("expected a free joint"), std::string::npos) << message;
}

TEST_F(Loader, ModelWithoutTheFrameSiteIsRefused) {
  const std::string message = load_error(write("nosite.xml", chain_xml(6, true, "other")));
  EXPECT_NE(message.find("expected a site named 'cam'"), std::string::npos) << message;
}

TEST_F(Loader, ChainsOfAnyLengthUpToTheBoundLoad) {
  for (int n : {1, 5, 7, kMaxJoints}) {
    const std::string path = write("chain" + std::to_string(n) + ".xml", chain_xml(n));
    EXPECT_EQ(load_error(path), "") << n;
    EXPECT_EQ(load_model(path).joints(), n);
  }
}

TEST_F(Loader, ChainLongerThanTheBoundIsRefused) {
  const std::string message = load_error(write("long.xml", chain_xml(kMaxJoints + 1)));
  EXPECT_NE(message.find("expected 1 to 16 hinge joints"), std::string::npos) << message;
  EXPECT_NE(message.find("found 17"), std::string::npos) << message;
}

TEST_F(Loader, MinimalSixHingeChainLoads) {
  EXPECT_EQ(load_error(write("six.xml", chain_xml(6))), "");
}

TEST_F(Loader, HingeOffTheChainIsRefused) {
  std::string xml = chain_xml(6);
  const std::string extra =
      "<body pos=\"0 1 0\"><joint type=\"hinge\"/><geom size=\"0.01\" mass=\"1\"/></body>";
  xml.insert(xml.find("<geom size=\"0.1\" mass=\"5\"/>") + 27, extra);
  const std::string message = load_error(write("branch.xml", xml));
  EXPECT_NE(message.find("expected only the free joint and the 6 hinges"), std::string::npos)
      << message;
}

TEST_F(Loader, SlideJointOnTheChainIsRefused) {
  std::string xml = chain_xml(6);
  const size_t at = xml.find("type=\"hinge\"");
  xml.replace(at, 12, "type=\"slide\"");
  const std::string message = load_error(write("slide.xml", xml));
  EXPECT_NE(message.find("at most one hinge joint"), std::string::npos) << message;
}

}  // namespace
}  // namespace proofline::ffsm

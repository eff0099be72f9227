// The shipped presentation-only amendments (claims/amendments/*, issue 15): each
// version differs from the one before it by its "report" section alone, so no rule,
// metric, agent or quorum of a pre-registered claim changed; each section is valid
// for its claim and every series it names is drawn under a truthful x.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "src/claims/claim.h"
#include "src/claims/report_section.h"
#include "src/common/json_file.h"
#include "tests/support/build_paths.h"

namespace proofline::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kClaims = fs::path(proofline::test_paths::source_dir()) / "claims";

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The claim document of version `n` of `id`: claims/ID.json or amendments/ID.vN.json.
json version_document(const std::string& id, int n) {
  const fs::path file = n == 1 ? kClaims / (id + ".json")
                               : kClaims / "amendments" / (id + ".v" + std::to_string(n) + ".json");
  return read_json_file(file.string());
}

TEST(ShippedAmendments, APresentationAmendmentChangesOnlyTheReportSection) {
  const std::regex name(R"(([a-z0-9-]+)\.v([0-9]+)\.json)");
  int presentation = 0;
  for (const auto& entry : fs::directory_iterator(kClaims / "amendments")) {
    std::smatch match;
    const std::string file = entry.path().filename().string();
    if (!std::regex_match(file, match, name)) continue;
    const std::string reason = read_text(fs::path(entry.path()).replace_extension(".reason"));
    if (reason.rfind("Presentation only", 0) != 0) continue;
    ++presentation;
    const std::string id = match[1];
    const int n = std::stoi(match[2]);
    json amended = version_document(id, n);
    json previous = version_document(id, n - 1);
    ASSERT_TRUE(amended.contains("report")) << file;
    EXPECT_EQ(previous.contains("report") ? previous["report"] : json(), json()) << file;
    amended.erase("report");
    EXPECT_EQ(amended, previous) << file << ": more than the report section changed";
    // The section is valid for the claim, as registration checks it.
    EXPECT_NO_THROW(claims::claim_from_document(version_document(id, n), file,
                                                (kClaims / "amendments").string()))
        << file;
  }
  EXPECT_GE(presentation, 11);
}

TEST(ShippedAmendments, EveryDeclaredUnitIsWrittenAndEveryAlphaAxisSaysWhatAlphaScales) {
  for (const auto& entry : fs::directory_iterator(kClaims / "amendments")) {
    if (entry.path().extension() != ".json") continue;
    const json document = read_json_file(entry.path().string());
    for (const PlotSpec& plot : report_section_of(document, entry.path().string()).plots) {
      EXPECT_FALSE(plot.y.unit.empty()) << entry.path() << ": " << plot.title;
      EXPECT_FALSE(plot.x.unit.empty()) << entry.path() << ": " << plot.title;
      EXPECT_FALSE(plot.x.param.empty()) << entry.path() << ": " << plot.title;
      if (plot.x.param == "alpha") {
        EXPECT_NE(plot.x.label.find("A2, A3"), std::string::npos) << entry.path();
      }
    }
  }
}

}  // namespace
}  // namespace proofline::report

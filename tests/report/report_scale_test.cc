// The report at scale: rendered on several threads it is the same bytes as on one;
// written again it leaves every unchanged plot file alone (bytes and modification
// time) and rewrites only a changed claim's plot; and planning's per-process file
// hashes follow a file whose bytes change, however its size and mtime are kept.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <thread>

#include "src/claims/plan.h"
#include "src/common/sha256.h"
#include "src/report/claims_report.h"
#include "src/report/html_report.h"
#include "tests/support/report_fixture.h"
#include "tests/support/scratch_directory.h"

namespace proofline::report {
namespace {

namespace fs = std::filesystem;
using test_support::read_file;
using test_support::ScratchDirectory;
using test_support::write_file;

ReportOptions with_threads(int threads) {
  ReportOptions options;
  options.threads = threads;
  return options;
}

TEST(ReportScaleTest, ParallelRenderingIsByteIdenticalToSerial) {
  const ReportInput input = many_claims(300);  // several windows of claim sections
  const RenderedReport serial = render_claims_report(input, with_threads(1));
  for (int threads : {2, 3, 8}) {
    const RenderedReport parallel = render_claims_report(input, with_threads(threads));
    EXPECT_EQ(parallel.markdown, serial.markdown) << threads << " threads";
    EXPECT_EQ(parallel.plots, serial.plots) << threads << " threads";
  }
  // Every claim has its section, in the order of the statuses.
  std::size_t at = 0;
  for (const ClaimStatus& status : input.statuses) {
    at = serial.markdown.find("<a id=\"claim-" + status.id + "\"></a>", at);
    ASSERT_NE(at, std::string::npos) << status.id;
  }
  EXPECT_EQ(render_html_report(input, with_threads(2)), render_html_report(input, with_threads(1)));
}

TEST(ReportScaleTest, StreamedHtmlFileIsTheRenderedDocument) {
  const ReportInput input = many_claims(150);
  ScratchDirectory dir;
  write_html_report(dir.file("CLAIMS.html"), input, with_threads(2));
  const std::string html = read_file(dir.file("CLAIMS.html"));
  EXPECT_EQ(html, render_html_report(input, with_threads(1)));
  // Inline plot ids stay unique across the document.
  std::map<std::string, int> ids;
  for (std::size_t at = html.find(" id=\"plot"); at != std::string::npos;
       at = html.find(" id=\"plot", at + 1)) {
    ++ids[html.substr(at, html.find('"', at + 5) - at)];
  }
  ASSERT_FALSE(ids.empty());
  for (const auto& [id, count] : ids) EXPECT_EQ(count, 1) << id;
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "CLAIMS.html") << "a temporary was left behind";
}

struct FileState {
  std::string bytes;
  std::int64_t mtime_ns = 0;
  ino_t inode = 0;
};

FileState state_of(const std::string& path) {
  struct stat info {};
  EXPECT_EQ(::stat(path.c_str(), &info), 0) << path;
  return {read_file(path),
          static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000 + info.st_mtim.tv_nsec,
          info.st_ino};
}

// Sets the file's modification time an hour back, so a rewrite cannot keep it by chance.
void age(const std::string& path) {
  struct stat info {};
  ASSERT_EQ(::stat(path.c_str(), &info), 0);
  timespec times[2] = {info.st_atim, info.st_mtim};
  times[0].tv_sec -= 3600;
  times[1].tv_sec -= 3600;
  ASSERT_EQ(::utimensat(AT_FDCWD, path.c_str(), times, 0), 0);
}

TEST(ReportScaleTest, RewritingLeavesUnchangedPlotsAloneAndRewritesAChangedOne) {
  ReportInput input = many_claims(20);
  ScratchDirectory dir;
  const std::string report = dir.file("CLAIMS.md");
  const ReportFiles first = write_claims_report(report, input, with_threads(2));
  const RenderedReport rendered = render_claims_report(input, with_threads(1));
  ASSERT_EQ(first.plots, rendered.plots.size());
  EXPECT_EQ(first.plots_written, first.plots);
  EXPECT_EQ(read_file(report), rendered.markdown);
  std::map<std::string, FileState> before;
  for (const auto& [relative, svg] : rendered.plots) {
    const std::string path = dir.file(relative);
    EXPECT_EQ(read_file(path), svg) << relative;
    age(path);
    before[relative] = state_of(path);
  }

  // c7's first rebuild now reports another σ_arm curve: its plot changes, no other.
  input.statuses[7].jobs[0].verdict->record.metrics["sigma_arm"] =
      alpha_series({1, 1.5, 2}, {0.05, 0.07, 0.09});
  const RenderedReport changed = render_claims_report(input, with_threads(1));
  const ReportFiles second = write_claims_report(report, input, with_threads(2));
  EXPECT_EQ(read_file(report), changed.markdown);
  std::size_t differing = 0;
  for (const auto& [relative, svg] : changed.plots) {
    const FileState now = state_of(dir.file(relative));
    EXPECT_EQ(now.bytes, svg) << relative;
    if (svg != before.at(relative).bytes) {
      ++differing;
      EXPECT_EQ(relative.rfind("plots/c7--", 0), 0u) << relative;
      EXPECT_NE(now.mtime_ns, before.at(relative).mtime_ns) << relative << " was not rewritten";
    } else {
      EXPECT_EQ(now.mtime_ns, before.at(relative).mtime_ns) << relative << " was rewritten";
      EXPECT_EQ(now.inode, before.at(relative).inode) << relative << " was replaced";
    }
  }
  EXPECT_GE(differing, 1u);
  EXPECT_EQ(second.plots_written, differing);
}

TEST(ReportScaleTest, AFileReplacedByAnotherKindIsRewritten) {
  const ReportInput input = many_claims(2);
  ScratchDirectory dir;
  const RenderedReport rendered = render_claims_report(input, with_threads(1));
  ASSERT_FALSE(rendered.plots.empty());
  const std::string plot = dir.file(rendered.plots.front().first);
  fs::create_directories(fs::path(plot).parent_path());
  // A symbolic link to a file holding the very bytes is not taken for the plot.
  write_file(dir.file("elsewhere.svg"), rendered.plots.front().second);
  ASSERT_EQ(::symlink(dir.file("elsewhere.svg").c_str(), plot.c_str()), 0);
  write_claims_report(dir.file("CLAIMS.md"), input, with_threads(1));
  struct stat info {};
  ASSERT_EQ(::lstat(plot.c_str(), &info), 0);
  EXPECT_TRUE(S_ISREG(info.st_mode)) << "the link was left in place of the plot";
  EXPECT_EQ(read_file(plot), rendered.plots.front().second);
  // A FIFO in the plot's place neither blocks the report nor stays.
  ASSERT_EQ(::unlink(plot.c_str()), 0);
  ASSERT_EQ(::mkfifo(plot.c_str(), 0644), 0);
  write_claims_report(dir.file("CLAIMS.md"), input, with_threads(1));
  ASSERT_EQ(::lstat(plot.c_str(), &info), 0);
  EXPECT_TRUE(S_ISREG(info.st_mode)) << "the FIFO was left in place of the plot";
  EXPECT_EQ(read_file(plot), rendered.plots.front().second);
}

// The planner's hash of a file against SHA-256 of its bytes read here.
void expect_hash_of_bytes(const std::string& path) {
  EXPECT_EQ(claims::file_sha256(path), sha256_hex(read_file(path))) << path;
}

// The file was last changed more than a second ago, so file_sha256 remembers its hash.
void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(1100)); }

TEST(PlanHashCacheTest, SameSizeAndMtimeRestoredLikeTouchDashRIsHashedAgain) {
  ScratchDirectory dir;
  const std::string agent = dir.file("agent.sh");
  write_file(agent, "#!/bin/sh\necho one\n");
  settle();
  expect_hash_of_bytes(agent);
  struct stat before {};
  ASSERT_EQ(::stat(agent.c_str(), &before), 0);
  write_file(agent, "#!/bin/sh\necho two\n");  // same size
  const timespec times[2] = {before.st_atim, before.st_mtim};
  ASSERT_EQ(::utimensat(AT_FDCWD, agent.c_str(), times, 0), 0);  // touch -r
  struct stat after {};
  ASSERT_EQ(::stat(agent.c_str(), &after), 0);
  ASSERT_EQ(after.st_size, before.st_size);
  ASSERT_EQ(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec);
  ASSERT_EQ(after.st_ino, before.st_ino);
  expect_hash_of_bytes(agent);
  settle();
  expect_hash_of_bytes(agent);  // and once more from the cache
}

TEST(PlanHashCacheTest, ChangedSizeOrInodeIsHashedAgain) {
  ScratchDirectory dir;
  const std::string agent = dir.file("agent.sh");
  write_file(agent, "#!/bin/sh\necho one\n");
  settle();
  expect_hash_of_bytes(agent);
  write_file(agent, "#!/bin/sh\necho longer\n");
  expect_hash_of_bytes(agent);
  settle();
  expect_hash_of_bytes(agent);
  // Another file of the same size and times renamed over it: a new inode.
  struct stat before {};
  ASSERT_EQ(::stat(agent.c_str(), &before), 0);
  write_file(dir.file("next"), "#!/bin/sh\necho orange\n");
  const timespec times[2] = {before.st_atim, before.st_mtim};
  ASSERT_EQ(::utimensat(AT_FDCWD, dir.file("next").c_str(), times, 0), 0);
  ASSERT_EQ(::rename(dir.file("next").c_str(), agent.c_str()), 0);
  expect_hash_of_bytes(agent);
}

}  // namespace
}  // namespace proofline::report

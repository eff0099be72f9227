// Reading array task states from squeue and sacct output (slurm_queue.h), on text
// in the formats the two programs print (Slurm 22.05, checked against the local
// cluster for squeue; sacct's from its documentation, since the local cluster keeps
// no accounting).

#include "src/orchestrator/slurm_queue.h"

#include <gtest/gtest.h>

namespace proofline::orchestrator {
namespace {

TEST(SlurmQueueTest, SqueueGivesOneStatePerTaskAndLeavesPlainJobsOut) {
  const TaskStates states = parse_squeue(
      "1215|0|COMPLETED|None|proofline-ab\n"
      "1215|2|PENDING|Resources|proofline-ab\n"
      "1300|N/A|RUNNING|None|someone-else\n"
      "garbage\n"
      "1216|7|RUNNING|None|name|with|bars\n");
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states.at({1215, 0}).state, "COMPLETED");
  EXPECT_EQ(states.at({1215, 2}).reason, "Resources");
  EXPECT_EQ(states.at({1215, 2}).name, "proofline-ab");
  EXPECT_EQ(states.at({1216, 7}).name, "name|with|bars");
}

TEST(SlurmQueueTest, SacctRangesAreExpandedAndStateSuffixesCut) {
  const TaskStates states = parse_sacct(
      "1215_0|COMPLETED|None|proofline-ab\n"
      "1215_1|CANCELLED by 0|None|proofline-ab\n"
      "1215_[4-6,9%2]|PENDING|JobHeldUser|proofline-ab\n"
      "1400|COMPLETED|None|plain\n"
      "1401_[x-2]|PENDING|None|broken\n");
  ASSERT_EQ(states.size(), 6u);
  EXPECT_EQ(states.at({1215, 1}).state, "CANCELLED");
  EXPECT_EQ(states.at({1215, 0}).reason, "");
  for (int index : {4, 5, 6, 9}) {
    EXPECT_EQ(states.at({1215, index}).state, "PENDING") << index;
    EXPECT_EQ(states.at({1215, index}).reason, "JobHeldUser") << index;
  }
  EXPECT_EQ(states.count({1215, 7}), 0u);
}

TEST(SlurmQueueTest, TaskIsNamedInSlurmsNotation) { EXPECT_EQ(task_text({1215, 3}), "1215_3"); }

TEST(SlurmQueueTest, NodeFailuresAreRetriableAndFinishedStatesInactive) {
  EXPECT_TRUE(is_node_failure_state("NODE_FAIL"));
  EXPECT_TRUE(is_node_failure_state("PREEMPTED"));
  EXPECT_FALSE(is_node_failure_state("FAILED"));
  EXPECT_TRUE(is_active_state("PENDING"));
  EXPECT_FALSE(is_active_state("COMPLETED"));
  EXPECT_FALSE(is_active_state("CANCELLED"));
}

}  // namespace
}  // namespace proofline::orchestrator

#pragma once
// The command line every agent shares: `AGENT --job JOB.json` (and `--help`).
//
// run_agent reads the job, calls the measurement and prints the result document
// on stdout (one JSON object, nothing else); logs go to stderr. Exit status:
//   0  measured (even when some points are null: the rule decides what that means);
//   2  bad usage or a job the agent cannot measure (unreadable job, missing model,
//      unknown mass law or study, parameters out of range) — one line on stderr;
//   4  the environment failed (EnvironmentError: a file the system would not let
//      it read, a full disk) — one line on stderr;
//   1  an unexpected internal failure — one line on stderr.

#include <functional>
#include <string>

#include "agents/common/job.h"
#include "agents/common/result.h"

namespace proofline::agents {

using Measure = std::function<Measurement(const Job&)>;

/// `description` is the one-paragraph --help text: what the agent assumes and measures.
int run_agent(int argc, char** argv, const AgentInfo& info, const std::string& description,
              const Measure& measure);

}  // namespace proofline::agents

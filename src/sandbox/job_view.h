#pragma once
// The per-job part of a confined agent's view (sandbox.h), shared by the local
// executor and the Slurm launcher: what one job's agent is shown besides the system.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "src/sandbox/sandbox.h"

namespace proofline::sandbox {

struct JobView {
  /// Where the job's own files appear in the view, with work/ beneath it (the cwd,
  /// HOME and TMPDIR); nothing of the host is there.
  std::string job_directory;
  /// The agent's path on the host and `agent_bytes`, the sealed copy of it (the
  /// bytes the caller hashed), which is what runs. The view shows the agent's folder
  /// (agent_folder, from agent_folder_view()). A script (#!) is written at its own
  /// path, in the view's tmpfs, so that its interpreter reads the sealed bytes and
  /// "$0" and its folder are the real ones; an executable is written to
  /// JOB/.agent and run from a descriptor of that copy (exec_file_of()).
  std::string agent_path;
  const std::string* agent_bytes = nullptr;
  const std::vector<ViewEntry>* agent_folder = nullptr;
  /// The fixed part the view will hold (Policy::fixed), to see whether it already
  /// binds the agent's path (an agent in /usr/local/bin).
  const std::vector<ViewEntry>* fixed = nullptr;
  /// Files written into job_directory (name, bytes), read-only: job.json, the model.
  std::vector<std::pair<std::string, const std::string*>> files;
  /// Declared inputs shown read-only at their own path (view_of(inputs, protected)).
  std::vector<ViewEntry> inputs;
};

/// Whether these bytes are a script the kernel runs through an interpreter (#!).
bool is_script(const std::string& bytes);

/// The view of an agent's folder minus `protected_paths`; for a script, minus the
/// script itself too, which job_entries() writes in its place. (A mount over a path
/// of the host would be undone by the kernel the moment someone on the host renamed
/// a file over that path: it detaches mounts whose mount point is deleted.)
std::vector<ViewEntry> agent_folder_view(const std::string& agent_path, bool script,
                                         const std::vector<std::string>& protected_paths);

/// The entries of a JobView, in assembly order.
std::vector<ViewEntry> job_entries(const JobView& view);

/// The file in the view to run from a descriptor (SpawnRequest::exec_file): the
/// copy in JOB/.agent for an executable, "" for a script (run by its path).
std::string exec_file_of(const JobView& view);

/// Points a job document at the model copy a view shows in `job_directory`:
/// "model_path", and "params"."model" when there is one, become JOB/NAME, NAME being
/// the model file's name. A document whose model_path is empty (a claim with no
/// study has no robot) gets no model file, and a params.model is emptied too.
/// Returns NAME, which the caller writes into the view (JobView::files) with the
/// model's bytes, or "" when the view shows no model.
std::string point_at_model_copy(const std::string& job_directory, nlohmann::json* document);

/// The view path of the work directory of a JobView.
std::string work_of(const JobView& view);

}  // namespace proofline::sandbox

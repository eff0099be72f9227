#include "src/sandbox/job_view.h"

#include <algorithm>
#include <filesystem>

namespace proofline::sandbox {
namespace {

bool covers(const ViewEntry& entry, const std::string& path) {
  if (entry.kind != ViewEntry::Kind::kBind) return false;
  return path == entry.path ||
         (path.size() > entry.path.size() && path.compare(0, entry.path.size(), entry.path) == 0 &&
          path[entry.path.size()] == '/');
}

}  // namespace

std::string point_at_model_copy(const std::string& job_directory, nlohmann::json* document) {
  nlohmann::json& model = (*document)["model_path"];
  const std::string path = model.is_string() ? model.get<std::string>() : std::string();
  const std::string name = std::filesystem::path(path).filename().string();
  const std::string copy = path.empty() ? std::string() : job_directory + "/" + name;
  model = copy;
  nlohmann::json& params = (*document)["params"];
  if (params.is_object() && params.contains("model")) params["model"] = copy;
  return path.empty() ? std::string() : name;
}

std::string work_of(const JobView& view) { return view.job_directory + "/work"; }

bool is_script(const std::string& bytes) { return bytes.compare(0, 2, "#!") == 0; }

std::vector<ViewEntry> agent_folder_view(const std::string& agent_path, bool script,
                                         const std::vector<std::string>& protected_paths) {
  std::vector<std::string> hidden = protected_paths;
  if (script) hidden.push_back(agent_path);
  return view_of({std::filesystem::path(agent_path).parent_path().string()}, hidden);
}

std::string exec_file_of(const JobView& view) {
  return view.agent_bytes != nullptr && is_script(*view.agent_bytes)
             ? std::string()
             : view.job_directory + "/.agent";
}

std::vector<ViewEntry> job_entries(const JobView& view) {
  std::vector<ViewEntry> out;
  if (view.agent_folder != nullptr) out = *view.agent_folder;
  out.insert(out.end(), view.inputs.begin(), view.inputs.end());
  for (const auto& [name, bytes] : view.files) {
    ViewEntry file;
    file.kind = ViewEntry::Kind::kFile;
    file.path = view.job_directory + "/" + name;
    file.bytes = bytes;
    file.mode = 0444;
    out.push_back(std::move(file));
  }
  ViewEntry copy;
  copy.kind = ViewEntry::Kind::kFile;
  copy.bytes = view.agent_bytes;
  copy.mode = 0555;
  auto bound_in = [&](const std::vector<ViewEntry>& entries) {
    return std::any_of(entries.begin(), entries.end(),
                       [&](const ViewEntry& entry) { return covers(entry, view.agent_path); });
  };
  const bool bound = bound_in(out) || (view.fixed != nullptr && bound_in(*view.fixed));
  if (!exec_file_of(view).empty()) {
    copy.path = exec_file_of(view);
    out.push_back(std::move(copy));
  } else if (!bound) {
    copy.path = view.agent_path;
    out.push_back(std::move(copy));
  } else {
    // A script inside a directory bound whole (a system directory): its copy is bound
    // over its path, which only the host's administrator could undo.
    copy.path = view.job_directory + "/.agent";
    out.push_back(copy);
    ViewEntry over;
    over.kind = ViewEntry::Kind::kOver;
    over.path = view.agent_path;
    over.source = copy.path;
    out.push_back(std::move(over));
  }
  return out;
}

}  // namespace proofline::sandbox

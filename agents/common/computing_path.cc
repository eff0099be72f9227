#include "agents/common/computing_path.h"

#include "agents/common/configurations.h"

namespace proofline::agents {
namespace {

std::string q_ref_text(const JointAngles& q) { return "q_ref (" + angles_text(q, ", ") + ")"; }

std::string joined(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (const std::string& part : parts) out += (out.empty() ? "" : separator) + part;
  return out;
}

}  // namespace

std::string mass_law_description(const Job& job, const std::string& fallback) {
  if (job.has("mass_laws")) return joined(job.string_list_param("mass_laws"), ", ");
  if (job.has("mass_law")) return job.string_param("mass_law");
  return fallback;
}

std::string standoff_description(const Job& job, const std::string& fallback) {
  std::vector<std::string> parts;
  if (job.has("standoff")) parts.push_back(q_ref_text(job.standoff_param("standoff")));
  if (job.has("standoffs")) {
    std::vector<std::string> each;
    for (const JointAngles& q : job.standoff_list_param("standoffs")) each.push_back(q_ref_text(q));
    parts.push_back(std::to_string(each.size()) + " standoffs: " + joined(each, "; "));
  }
  return parts.empty() ? fallback : joined(parts, "; and ");
}

ComputingPath computing_path_of(const Job& job, std::string engine, std::string sampling,
                                std::string aggregation, std::vector<std::string> sources,
                                const std::string& mass_law_fallback,
                                const std::string& standoff_fallback) {
  ComputingPath path;
  path.engine = std::move(engine);
  path.sampling = std::move(sampling);
  path.aggregation = std::move(aggregation);
  path.mass_law = mass_law_description(job, mass_law_fallback);
  path.standoff = standoff_description(job, standoff_fallback);
  path.sources = std::move(sources);
  return path;
}

}  // namespace proofline::agents

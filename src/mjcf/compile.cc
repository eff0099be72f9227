#include "src/mjcf/compile.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>

#include "src/common/error.h"

namespace proofline::mjcf {
namespace {

// MuJoCo's messages may span lines; ours are one line.
std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

thread_local std::string* compile_warnings = nullptr;

void route_warning(const char* message) {
  if (compile_warnings != nullptr) {
    *compile_warnings += std::string(message) + " ";
    return;
  }
  std::fprintf(stderr, "MuJoCo warning: %s\n", one_line(message).c_str());
}

// Sets this thread's collector for the lifetime of one compile.
class CollectWarnings {
 public:
  explicit CollectWarnings(std::string* into) { compile_warnings = into; }
  ~CollectWarnings() { compile_warnings = nullptr; }
  CollectWarnings(const CollectWarnings&) = delete;
  CollectWarnings& operator=(const CollectWarnings&) = delete;
};

MjModelPtr compile(const std::string& filename, const mjVFS* vfs, const std::string& shown) {
  install_warning_hook();
  std::array<char, 1024> error{};
  std::string warnings;
  mjModel* raw = nullptr;
  {
    const CollectWarnings collect(&warnings);
    raw = mj_loadXML(filename.c_str(), vfs, error.data(), static_cast<int>(error.size()));
  }
  if (raw == nullptr) {
    throw InputError(shown + ": MuJoCo could not compile the MJCF: " + one_line(error.data()));
  }
  MjModelPtr model(raw);
  if (warnings.find("NaN") != std::string::npos) {
    throw InputError(shown + ": expected finite numbers, found NaN (MuJoCo: " + one_line(warnings) +
                     ")");
  }
  check_geometry(*model, shown);
  return model;
}

std::string body_label(const mjModel& m, int body) {
  const char* name = mj_id2name(&m, mjOBJ_BODY, body);
  return name != nullptr ? "body '" + std::string(name) + "'" : "body #" + std::to_string(body);
}

}  // namespace

void install_warning_hook() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = route_warning; });
}

void check_geometry(const mjModel& m, const std::string& source) {
  auto fail = [&source](const std::string& what) { throw InputError(source + ": " + what); };
  if (m.nbody - 1 > kMaxBodies) {
    fail("expected at most " + std::to_string(kMaxBodies) + " bodies, found " +
         std::to_string(m.nbody - 1));
  }
  auto check_vector = [&](const mjtNum* v, int n, double bound, const std::string& what) {
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(v[i]))
        fail(what + ": expected finite numbers, found " + std::to_string(v[i]));
      if (std::abs(v[i]) > bound) {
        fail(what + ": expected values within ±" + std::to_string(static_cast<long>(bound)) +
             ", found " + std::to_string(v[i]));
      }
    }
  };
  auto check_quaternion = [&](const mjtNum* q, const std::string& what) {
    check_vector(q, 4, 2.0, what);
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(norm - 1.0) > 1e-6)
      fail(what + ": expected a non-zero quaternion, found a zero one");
  };
  for (int b = 1; b < m.nbody; ++b) {
    const std::string body = body_label(m, b);
    check_vector(m.body_pos + 3 * b, 3, kMaxLength, body + " pos (m)");
    check_quaternion(m.body_quat + 4 * b, body + " quat");
    check_vector(m.body_ipos + 3 * b, 3, kMaxLength, body + " inertial pos (m)");
    check_quaternion(m.body_iquat + 4 * b, body + " inertial quat");
    check_vector(m.body_mass + b, 1, kMaxMass, body + " mass (kg)");
    check_vector(m.body_inertia + 3 * b, 3, kMaxMass * kMaxLength * kMaxLength,
                 body + " inertia (kg m²)");
  }
  for (int j = 0; j < m.njnt; ++j) {
    const std::string joint = "joint #" + std::to_string(j);
    check_vector(m.jnt_pos + 3 * j, 3, kMaxLength, joint + " pos (m)");
    check_vector(m.jnt_axis + 3 * j, 3, 2.0, joint + " axis");
  }
  for (int s = 0; s < m.nsite; ++s) {
    const std::string site = "site #" + std::to_string(s);
    check_vector(m.site_pos + 3 * s, 3, kMaxLength, site + " pos (m)");
    check_quaternion(m.site_quat + 4 * s, site + " quat");
  }
}

MjModelPtr compile_mjcf_file(const std::string& path) {
  // A missing file is the user's input (exit 2); an unreadable one the system's (4).
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw_os_error(path + ": cannot open the file", errno);
  return compile(path, nullptr, path);
}

MjModelPtr compile_mjcf_text(const std::string& xml, const std::string& name) {
  // mjVFS is about 2 MB of fixed arrays: keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw InputError(name + ": MuJoCo's virtual file system refused the file");
  }
  const int index = mj_findFileVFS(vfs.get(), name.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  try {
    MjModelPtr model = compile(name, vfs.get(), name);
    mj_deleteVFS(vfs.get());
    return model;
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
}

}  // namespace proofline::mjcf

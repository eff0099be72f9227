// The allowlisted view of a confined child (sandbox.h view_of, system_view).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "src/sandbox/sandbox.h"

namespace proofline::sandbox {
namespace {

namespace fs = std::filesystem;

bool is_beneath(const std::string& path, const std::string& ancestor) {
  if (ancestor == "/") return path.size() > 1 && path[0] == '/';
  return path.size() > ancestor.size() && path.compare(0, ancestor.size(), ancestor) == 0 &&
         path[ancestor.size()] == '/';
}

std::string canonical_form(const std::string& path) {
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = path;
  fs::path canonical = fs::weakly_canonical(absolute, error);
  if (error) canonical = absolute.lexically_normal();
  std::string text = canonical.string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  return text;
}

// What of `path` (not protected, not beneath a protected path) a view may show.
void add_visible(const std::string& path, const std::set<std::string>& protected_set,
                 std::vector<ViewEntry>* out) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) return;
  ViewEntry entry;
  entry.path = path;
  if (S_ISLNK(info.st_mode)) {
    std::error_code error;
    entry.kind = ViewEntry::Kind::kSymlink;
    entry.source = fs::read_symlink(path, error).string();
    if (!error) out->push_back(std::move(entry));
    return;
  }
  if (!S_ISDIR(info.st_mode) && !S_ISREG(info.st_mode)) return;  // no socket, FIFO, device
  const bool holds_protected =
      std::any_of(protected_set.begin(), protected_set.end(),
                  [&](const std::string& p) { return is_beneath(p, path); });
  if (!holds_protected) {
    entry.kind = ViewEntry::Kind::kBind;
    entry.source = path;
    entry.directory = S_ISDIR(info.st_mode);
    out->push_back(std::move(entry));
    return;
  }
  std::error_code error;
  for (fs::directory_iterator it(path, error), end; !error && it != end; it.increment(error)) {
    const std::string child = it->path().string();
    if (protected_set.count(child) == 0) add_visible(child, protected_set, out);
  }
}

// A bound regular file that everyone may read, small enough to copy, becomes a kFile
// holding its bytes (read through a descriptor of the file checked).
void copy_if_public(ViewEntry* entry) {
  constexpr off_t kLargest = 1 << 20;
  const int fd = ::open(entry->source.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return;
  struct stat info {};
  auto bytes = std::make_shared<std::string>();
  bool whole = ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode) && (info.st_mode & S_IROTH) &&
               info.st_size <= kLargest;
  if (whole) {
    bytes->resize(static_cast<std::size_t>(info.st_size));
    std::size_t done = 0;
    while (whole && done < bytes->size()) {
      const ssize_t n = ::pread(fd, bytes->data() + done, bytes->size() - done, done);
      if (n < 0 && errno == EINTR) continue;
      whole = n > 0;
      if (whole) done += static_cast<std::size_t>(n);
    }
  }
  ::close(fd);
  if (!whole) return;
  entry->kind = ViewEntry::Kind::kFile;
  entry->mode = info.st_mode & 0555;
  entry->held = std::move(bytes);
  entry->bytes = entry->held.get();
  entry->source.clear();
}

std::set<std::string> canonical_set(const std::vector<std::string>& paths) {
  std::set<std::string> out;
  for (const std::string& path : paths) out.insert(canonical_form(path));
  return out;
}

}  // namespace

std::vector<ViewEntry> view_of(const std::vector<std::string>& roots,
                               const std::vector<std::string>& protected_paths) {
  const std::set<std::string> protected_set = canonical_set(protected_paths);
  std::vector<ViewEntry> out;
  // Roots share their parents (most of system_view's are in /etc): each parent is
  // resolved once, which is most of what computing a view costs.
  std::map<std::string, std::string> parents;
  for (const std::string& root : roots) {
    std::error_code error;
    const fs::path absolute = fs::absolute(root, error);
    if (error) continue;
    // The root's own components resolved (a link to a protected path shows nothing);
    // its last component stays a link when it is one.
    const std::string unresolved = absolute.parent_path().string();
    auto known = parents.find(unresolved);
    if (known == parents.end())
      known = parents.emplace(unresolved, canonical_form(unresolved)).first;
    const std::string& parent = known->second;
    const std::string path = (fs::path(parent) / absolute.filename()).lexically_normal().string();
    const std::string canonical = canonical_form(path);
    const bool hidden =
        protected_set.count(path) != 0 || protected_set.count(canonical) != 0 ||
        std::any_of(protected_set.begin(), protected_set.end(), [&](const std::string& p) {
          return is_beneath(path, p) || is_beneath(canonical, p);
        });
    if (!hidden) add_visible(path, protected_set, &out);
  }
  return out;
}

std::vector<ViewEntry> system_view(const std::vector<std::string>& protected_paths) {
  std::vector<std::string> roots = {"/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"};
  // Of /etc, what the loader, the C library, locales, time zones and interpreters
  // read; no host secret (shadow, ssh, ssl/private) and no machine identity.
  for (const char* etc :
       {"ld.so.cache", "ld.so.conf", "ld.so.conf.d", "passwd", "group", "nsswitch.conf",
        "localtime", "timezone", "alternatives", "locale.alias", "locale.gen", "mime.types",
        "debian_version", "os-release", "protocols", "services", "environment", "ssl/openssl.cnf"})
    roots.push_back(std::string("/etc/") + etc);
  std::error_code error;
  for (fs::directory_iterator it("/etc", error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("python", 0) == 0 || name.rfind("perl", 0) == 0) roots.push_back(it->path());
  }
  std::vector<ViewEntry> out = view_of(roots, protected_paths);
  for (ViewEntry& entry : out)
    if (entry.kind == ViewEntry::Kind::kBind && !entry.directory && is_beneath(entry.path, "/etc"))
      copy_if_public(&entry);
  for (const char* device :
       {"/dev/null", "/dev/zero", "/dev/full", "/dev/random", "/dev/urandom"}) {
    ViewEntry entry;
    entry.kind = ViewEntry::Kind::kDevice;
    entry.path = entry.source = device;
    out.push_back(std::move(entry));
  }
  for (const auto& [link, target] :
       std::vector<std::pair<const char*, const char*>>{{"/dev/fd", "/proc/self/fd"},
                                                        {"/dev/stdin", "/proc/self/fd/0"},
                                                        {"/dev/stdout", "/proc/self/fd/1"},
                                                        {"/dev/stderr", "/proc/self/fd/2"}}) {
    ViewEntry entry;
    entry.kind = ViewEntry::Kind::kSymlink;
    entry.path = link;
    entry.source = target;
    out.push_back(std::move(entry));
  }
  return out;
}

namespace {
// A step of held_on_host() that failed: its path and the reason, as the caller reports it.
struct HoldFailure {
  std::string message;
};
}  // namespace

bool held_on_host(const std::vector<ViewEntry>& view, const std::string& root,
                  const std::string& directory, std::vector<ViewEntry>* held_view,
                  std::string* error) try {
  auto made = [&](const std::string& path, int result) {
    if (result != 0)
      throw HoldFailure{path + ": cannot hold the view's " + root +
                        " here: " + std::strerror(errno)};
  };
  // Modes as given, whatever the umask would take from them: the agent reads these.
  auto make_directory = [&](const std::string& path) {
    made(path, ::mkdir(path.c_str(), 0755) != 0 || ::chmod(path.c_str(), 0755) != 0 ? -1 : 0);
  };
  made(directory, ::chmod(directory.c_str(), 0755));
  std::set<std::string> directories{directory};
  // The directories between `directory` and a host path for `path`, made once each.
  auto host_path_of = [&](const std::string& path) {
    const std::string host = directory + path.substr(root.size());
    for (std::size_t slash = host.find('/', directory.size() + 1); slash != std::string::npos;
         slash = host.find('/', slash + 1)) {
      const std::string parent = host.substr(0, slash);
      if (directories.insert(parent).second) make_directory(parent);
    }
    return host;
  };
  std::vector<ViewEntry> out, kept;
  std::size_t at = std::string::npos;
  for (const ViewEntry& entry : view) {
    if (!is_beneath(entry.path, root)) {
      out.push_back(entry);
      continue;
    }
    if (at == std::string::npos) at = out.size();
    const std::string host = host_path_of(entry.path);
    switch (entry.kind) {
      case ViewEntry::Kind::kFile: {
        const int fd =
            ::open(host.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, entry.mode);
        made(host, fd < 0 ? -1 : 0);
        const std::string empty;
        const std::string& bytes = entry.bytes != nullptr ? *entry.bytes : empty;
        bool whole = true;
        for (std::size_t done = 0; whole && done < bytes.size();) {
          const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
          if (n < 0 && errno == EINTR) continue;
          if (n == 0) errno = EIO;
          whole = n > 0;
          if (whole) done += static_cast<std::size_t>(n);
        }
        whole = whole && ::fchmod(fd, entry.mode) == 0;
        const int reason = errno;
        const bool closed = ::close(fd) == 0;
        if (!whole) errno = reason;
        made(host, whole && closed ? 0 : -1);
        break;
      }
      case ViewEntry::Kind::kSymlink:
        made(host, ::symlink(entry.source.c_str(), host.c_str()));
        break;
      case ViewEntry::Kind::kBind:
      case ViewEntry::Kind::kOver:
      case ViewEntry::Kind::kDevice:
        if (entry.kind == ViewEntry::Kind::kBind && entry.directory) {
          if (directories.insert(host).second) make_directory(host);
        } else {
          const int fd =
              ::open(host.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0444);
          made(host, fd < 0 ? -1 : ::close(fd));
        }
        kept.push_back(entry);
        break;
    }
  }
  if (at == std::string::npos) {
    *held_view = view;  // nothing beneath `root`: no view shows it, and none will
    return true;
  }
  ViewEntry held;
  held.kind = ViewEntry::Kind::kBind;
  held.path = root;
  held.source = directory;
  held.directory = true;
  kept.insert(kept.begin(), std::move(held));
  out.insert(out.begin() + static_cast<std::ptrdiff_t>(at), kept.begin(), kept.end());
  *held_view = std::move(out);
  return true;
} catch (const HoldFailure& failure) {
  *error = failure.message;
  return false;
}

}  // namespace proofline::sandbox

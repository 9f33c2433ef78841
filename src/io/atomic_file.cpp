#include "ofnav/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "staging.hpp"

namespace ofnav::io {

namespace fs = std::filesystem;

namespace detail {

std::string stagingHost() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "host";
  std::string h(buf);
  for (char& c : h) {
    if (c == '/' || c == '.') c = '_';
  }
  return h;
}

bool processGone(long pid) {
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

std::string stagedPrefix(const fs::path& destination, const char* kind) {
  std::string prefix(1, '.');
  prefix += destination.filename().string();
  prefix += ".ofnav-";
  prefix += kind;
  prefix += '-';
  prefix += stagingHost();
  prefix += '-';
  return prefix;
}

void removeLeftovers(const fs::path& folder, const std::string& prefix) {
  std::error_code ec;
  for (auto it = fs::directory_iterator(folder, ec); !ec && it != fs::end(it); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // PID, PID-N or PID-old
    const std::string pid = rest.substr(0, rest.find('-'));
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    const long p = std::strtol(pid.c_str(), nullptr, 10);
    if (p == ::getpid() || !processGone(p)) continue;
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}

}  // namespace detail

void writeAndSync(const fs::path& path, const std::string& content, const fs::path& shown) {
  const fs::path& name = shown.empty() ? path : shown;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw std::runtime_error(name.string() + ": cannot open for writing: " + std::strerror(errno));
  }
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw std::runtime_error(name.string() + ": write failed: " + std::strerror(err));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int err = errno;
    ::close(fd);
    throw std::runtime_error(name.string() + ": cannot flush to disk: " + std::strerror(err));
  }
  if (::close(fd) != 0) {
    throw std::runtime_error(name.string() + ": write failed: " + std::strerror(errno));
  }
}

void syncToDisk(const fs::path& p, const fs::path& shown) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    // Some filesystems cannot sync a folder (EINVAL): the rename is still atomic there.
    if (err == EINVAL && fs::is_directory(p)) return;
    throw std::runtime_error(shown.string() + ": cannot flush to disk: " + std::strerror(err));
  }
  ::close(fd);
}

void requireWritableFolder(const fs::path& folder, const fs::path& shown) {
  const std::string name = (shown.empty() ? folder : shown).string();
  std::error_code ec;
  fs::path at = fs::absolute(folder, ec).lexically_normal();
  if (at.filename().empty()) at = at.parent_path();
  while (!fs::exists(at, ec) && at != at.parent_path()) at = at.parent_path();
  if (!fs::is_directory(at, ec)) {
    throw std::runtime_error(name + ": '" + at.string() + "' is not a folder");
  }
  const fs::path probe =
      at / (".ofnav-probe-" + detail::stagingHost() + "-" + std::to_string(::getpid()));
  if (::mkdir(probe.c_str(), 0700) != 0 && errno != EEXIST) {
    const int err = errno;
    throw std::runtime_error(name + ": cannot write in '" + at.string() +
                             "': " + std::strerror(err));
  }
  ::rmdir(probe.c_str());
}

AtomicOutputGroup::~AtomicOutputGroup() {
  if (committed_) return;
  for (const auto& e : entries_) {
    std::error_code ec;
    fs::remove(e.temporary, ec);
  }
  for (auto it = created_folders_.rbegin(); it != created_folders_.rend(); ++it) {
    std::error_code ec;
    if (fs::is_empty(*it, ec) && !ec) fs::remove(*it, ec);
  }
}

void AtomicOutputGroup::createFolder(const fs::path& folder) {
  // Collect the missing ancestors first so that exactly those are removed on failure.
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = folder; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (fs::create_directory(*it, ec)) {
      created_folders_.push_back(*it);
    } else if (!fs::is_directory(*it, ec)) {  // not made by someone else meanwhile either
      throw std::runtime_error(it->string() + ": cannot create the output folder" +
                               (ec ? ": " + ec.message() : std::string()));
    }
  }
  if (!fs::is_directory(folder, ec)) {
    throw std::runtime_error(folder.string() + ": exists and is not a folder");
  }
}

fs::path AtomicOutputGroup::add(const fs::path& destination) {
  for (const auto& e : entries_) {
    if (e.destination == destination) return e.temporary;
  }
  const fs::path parent = destination.has_parent_path() ? destination.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw std::runtime_error(destination.string() + ": output folder '" + parent.string() +
                             "' does not exist");
  }
  // The temporary sits in the destination's folder so that rename() is atomic; hidden, and
  // named after this process so that the next writer removes it if this one is killed.
  detail::removeLeftovers(parent, detail::stagedPrefix(destination, "tmp"));
  const fs::path tmp =
      parent / (detail::stagedPrefix(destination, "tmp") + std::to_string(::getpid()) + "-" +
                std::to_string(entries_.size()));
  entries_.push_back({tmp, destination});
  return tmp;
}

void AtomicOutputGroup::write(const fs::path& destination, const std::string& content) {
  writeAndSync(add(destination), content, destination);
}

void AtomicOutputGroup::commit() {
  // Check every file before moving any, so that a predictable failure (a folder in the way)
  // leaves none of the group in place.
  for (const auto& e : entries_) {
    std::error_code ec;
    if (!fs::exists(e.temporary, ec)) {
      throw std::runtime_error(e.destination.string() + ": nothing was written");
    }
    if (fs::is_directory(e.destination, ec)) {
      throw std::runtime_error(e.destination.string() +
                               ": is a folder, cannot replace it with a file");
    }
    syncToDisk(e.temporary, e.destination);  // also the files written by others (cairo)
  }
  for (const auto& e : entries_) {
    std::error_code ec;
    fs::rename(e.temporary, e.destination, ec);
    if (ec) {
      throw std::runtime_error(e.destination.string() +
                               ": cannot move into place: " + ec.message());
    }
  }
  committed_ = true;
}

void writeFileAtomically(const fs::path& destination, const std::string& content) {
  AtomicOutputGroup group;
  group.write(destination, content);
  group.commit();
}

}  // namespace ofnav::io

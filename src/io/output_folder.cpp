#include "ofnav/io/output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "ofnav/io/atomic_file.hpp"
#include "staging.hpp"

namespace ofnav::io {

namespace fs = std::filesystem;

namespace {

void syncTree(const fs::path& root, const fs::path& shown_root) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_regular_file(ec) || it->is_directory(ec)) {
      syncToDisk(it->path(), shown_root / fs::relative(it->path(), root));
    }
  }
  if (ec) throw std::runtime_error(shown_root.string() + ": cannot read back: " + ec.message());
  syncToDisk(root, shown_root);
}

}  // namespace

OutputFolder::OutputFolder(const fs::path& destination, std::string provenance)
    : provenance_(std::move(provenance)) {
  if (destination.empty()) throw std::invalid_argument("output folder: empty path");
  std::error_code ec;
  fs::path d = fs::absolute(destination, ec).lexically_normal();
  if (ec) throw std::invalid_argument(destination.string() + ": " + ec.message());
  if (d.filename().empty()) d = d.parent_path();  // "out/" and "."
  // A symbolic link to a folder: replace what it points to, keep the link.
  if (fs::is_symlink(d, ec)) {
    const fs::path target = fs::canonical(d, ec);
    if (!ec) d = target;
  }
  if (d == d.root_path() || d.filename() == "..") {
    throw std::invalid_argument(destination.string() + ": cannot be replaced as an output folder");
  }
  destination_ = d;
  staging_ = d.parent_path() / (detail::stagedPrefix(d, "staging") + std::to_string(::getpid()));
  if (fs::exists(d, ec)) {
    if (!fs::is_directory(d, ec)) {
      throw std::invalid_argument(destination.string() + ": exists and is not a folder");
    }
    if (!fs::exists(d / kOutputMarker, ec)) {
      auto it = fs::directory_iterator(d, ec);
      if (ec) {
        throw std::invalid_argument(destination.string() +
                                    ": cannot read the folder: " + ec.message());
      }
      if (it != fs::end(it)) {
        throw std::invalid_argument(
            destination.string() + ": holds files ofnav did not write (e.g. '" +
            it->path().filename().string() +
            "'); an output folder is replaced as a whole, so give a new or empty folder, or "
            "one an earlier ofnav command wrote");
      }
    }
  }
  // The staging folder goes beside the destination: fail now, not after the work.
  try {
    requireWritableFolder(d.parent_path(), destination);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
  if (fs::is_directory(d.parent_path(), ec)) {
    detail::removeLeftovers(d.parent_path(), detail::stagedPrefix(d, "staging"));
  }
}

OutputFolder::OutputFolder(OutputFolder&& other) noexcept
    : destination_(std::move(other.destination_)),
      staging_(std::move(other.staging_)),
      provenance_(std::move(other.provenance_)),
      created_parents_(std::move(other.created_parents_)),
      staged_(other.staged_),
      committed_(other.committed_) {
  other.staged_ = false;
  other.committed_ = true;
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!committed_ && staged_) fs::remove_all(staging_, ec);
  if (committed_) return;
  for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) {
    if (fs::is_empty(*it, ec) && !ec) fs::remove(*it, ec);
  }
}

void OutputFolder::stage() {
  if (staged_) return;
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = destination_.parent_path(); !p.empty() && !fs::exists(p, ec);
       p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (fs::create_directory(*it, ec)) {
      created_parents_.push_back(*it);
    } else if (!fs::is_directory(*it, ec)) {
      throw std::runtime_error(it->string() + ": cannot create the folder" +
                               (ec ? ": " + ec.message() : std::string()));
    }
  }
  fs::remove_all(staging_, ec);  // a leftover of a run with our pid (reused after a reboot)
  if (!fs::create_directory(staging_, ec)) {
    throw std::runtime_error(destination_.string() + ": cannot create the output folder in '" +
                             destination_.parent_path().string() + "'" +
                             (ec ? ": " + ec.message() : std::string()));
  }
  staged_ = true;
}

fs::path OutputFolder::add(const fs::path& relative) {
  const fs::path r = relative.lexically_normal();
  if (r.empty() || r.is_absolute() || *r.begin() == "..") {
    throw std::invalid_argument(relative.string() + ": not a path inside the output folder");
  }
  stage();
  const fs::path file = staging_ / r;
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (ec) {
    throw std::runtime_error((destination_ / r.parent_path()).string() +
                             ": cannot create the folder: " + ec.message());
  }
  return file;
}

void OutputFolder::write(const fs::path& relative, const std::string& content) {
  writeAndSync(add(relative), content, destination_ / relative.lexically_normal());
}

void OutputFolder::commit() {
  if (committed_) return;
  write(kOutputMarker, "Written by " + provenance_ +
                           "\nofnav replaces this folder as a whole when it is given as the "
                           "output folder again.\n");
  syncTree(staging_, destination_);
  std::error_code ec;
  const bool exists = fs::exists(destination_, ec);
  if (exists && !fs::is_directory(destination_, ec)) {  // put there while this run worked
    throw std::runtime_error(destination_.string() + ": exists and is not a folder");
  }
  bool swapped = false;
  if (!exists) {
    if (::rename(staging_.c_str(), destination_.c_str()) == 0) {
      swapped = true;
      staged_ = false;  // nothing left to remove
    } else if (errno != EEXIST && errno != ENOTEMPTY) {
      throw std::runtime_error(destination_.string() +
                               ": cannot move into place: " + std::strerror(errno));
    }
  }
  if (!swapped) {
    // Atomic swap: the old folder takes the staging name and is removed below.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, destination_.c_str(), RENAME_EXCHANGE) !=
        0) {
      if (errno != EINVAL && errno != ENOSYS) {
        throw std::runtime_error(destination_.string() +
                                 ": cannot replace: " + std::strerror(errno));
      }
      // A filesystem without the exchange: move the old folder aside, then the new one in. A
      // kill between the two renames leaves no output at the destination, never a mix.
      const fs::path aside = staging_.string() + "-old";
      fs::remove_all(aside, ec);
      if (::rename(destination_.c_str(), aside.c_str()) != 0 ||
          ::rename(staging_.c_str(), destination_.c_str()) != 0) {
        const int err = errno;
        if (!fs::exists(destination_, ec)) ::rename(aside.c_str(), destination_.c_str());
        throw std::runtime_error(destination_.string() + ": cannot replace: " + std::strerror(err));
      }
      fs::remove_all(aside, ec);
      staged_ = false;
    }
  }
  committed_ = true;
  try {  // the rename's durability; the output is in place either way
    syncToDisk(destination_.parent_path(), destination_.parent_path());
  } catch (const std::runtime_error&) {
  }
  if (staged_) fs::remove_all(staging_, ec);  // the previous output, swapped out
}

}  // namespace ofnav::io

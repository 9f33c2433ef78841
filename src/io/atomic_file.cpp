#include "ofnav/io/atomic_file.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace ofnav::io {

namespace fs = std::filesystem;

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
  // The temporary sits in the destination's folder so that rename() is atomic.
  fs::path tmp = destination;
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(entries_.size());
  entries_.push_back({tmp, destination});
  return tmp;
}

void AtomicOutputGroup::write(const fs::path& destination, const std::string& content) {
  const fs::path tmp = add(destination);
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(destination.string() + ": cannot open for writing");
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (!out) throw std::runtime_error(destination.string() + ": write failed");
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

// A thread-safe table of named builders: the planner and controller factories' registries.
//
// Built-in entries come first, in their order, then the registered ones in registration order.
// Registration is explicit (an adapter's registerX() called by the program's composition
// root), never a static initialiser: a linker drops an object file of a static library that
// nothing references, and the registration with it.
#pragma once

#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ofnav {

template <class Builder>
class NamedRegistry {
 public:
  /// `kind` names the entries in messages ("planner"), `add_name` the registering function
  /// ("registerPlanner").
  NamedRegistry(std::string kind, std::string add_name,
                std::vector<std::pair<std::string, Builder>> builtins)
      : kind_(std::move(kind)),
        add_name_(std::move(add_name)),
        entries_(std::move(builtins)),
        builtin_count_(entries_.size()) {}

  /// Every name, built-in first. A copy: safe while another thread registers.
  std::vector<std::string> names() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    out.reserve(entries_.size());
    for (const auto& e : entries_) out.push_back(e.first);
    return out;
  }

  /// Throws std::invalid_argument when the name is empty, "all" (the CLI's word for every
  /// entry), contains '+' or ',' (the separators of "PLANNER+CONTROLLER,..." lists), is
  /// already known, or the builder is empty.
  void add(std::string name, Builder builder) {
    const std::string quoted = add_name_ + ": name '" + name + "'";
    if (name.empty() || name == "all" || name.find_first_of("+,") != std::string::npos) {
      throw std::invalid_argument(quoted +
                                  " is not allowed (empty, 'all', or containing '+' or ',')");
    }
    if (!builder) throw std::invalid_argument(quoted + ": the builder is empty");
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      if (entries_[i].first == name) {
        throw std::invalid_argument(
            quoted + (i < builtin_count_ ? " is a built-in " + kind_ : " is already registered"));
      }
    }
    entries_.emplace_back(std::move(name), std::move(builder));
  }

  /// The builder of that name; throws std::invalid_argument naming the known ones.
  Builder find(std::string_view name) const {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& e : entries_) {
        if (e.first == name) return e.second;
      }
    }
    std::string known;
    for (const auto& n : names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown " + kind_ + " '" + std::string(name) +
                                "' (known: " + known + ")");
  }

 private:
  std::string kind_;
  std::string add_name_;
  mutable std::mutex mutex_;
  std::vector<std::pair<std::string, Builder>> entries_;
  std::size_t builtin_count_;
};

}  // namespace ofnav

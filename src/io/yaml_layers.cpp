#include "yaml_layers.hpp"

#include <algorithm>
#include <charconv>
#include <string>

#include "file_text.hpp"
#include "ofnav/io/format_error.hpp"
#include "yaml_util.hpp"

namespace ofnav::io::detail {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxDepth = 8;

std::string lineOf(const YAML::Node& node) {
  return node.Mark().is_null() ? "" : "line " + std::to_string(node.Mark().line + 1);
}

/// yaml-cpp keeps the first of two equal keys and drops the second: refuse them in every map of
/// the file, before the merge hides them.
void refuseDuplicateKeys(const YAML::Node& node, const fs::path& file, const std::string& path) {
  if (node.IsMap()) {
    std::vector<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : describe(kv.first);
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
        const std::string where = path.empty() ? "at the top level" : "in '" + path + "'";
        throw FormatError(file, lineOf(kv.first), "key '" + key + "' appears twice " + where);
      }
      seen.push_back(key);
      refuseDuplicateKeys(kv.second, file, path.empty() ? key : path + "." + key);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      refuseDuplicateKeys(node[i], file, path + "[" + std::to_string(i) + "]");
    }
  }
}

/// "KEY[i]": the key and the index; false for any other key.
bool indexedKey(const std::string& key, std::string& name, std::size_t& index) {
  const auto open = key.find('[');
  if (open == std::string::npos || open == 0 || key.back() != ']') return false;
  name = key.substr(0, open);
  const char* first = key.data() + open + 1;
  const char* last = key.data() + key.size() - 1;
  const auto r = std::from_chars(first, last, index);
  return r.ec == std::errc() && r.ptr == last && first != last;
}

YAML::Node merge(const YAML::Node& base, const YAML::Node& over, const fs::path& file);

/// The base's map with `over`'s keys merged in (new nodes; the base's are shared, not changed).
YAML::Node mergeMaps(const YAML::Node& base, const YAML::Node& over, const fs::path& file) {
  YAML::Node out(YAML::NodeType::Map);
  std::vector<std::string> done;
  const auto overValue = [&](const std::string& key) -> YAML::Node {
    for (const auto& kv : over) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
    }
    return YAML::Node(YAML::NodeType::Undefined);
  };
  for (const auto& kv : base) {
    const std::string key = kv.first.Scalar();
    YAML::Node value = kv.second;
    const YAML::Node given = overValue(key);
    if (given.IsDefined()) value = merge(kv.second, given, file);
    // Element overrides of this sequence: KEY[i].
    for (const auto& o : over) {
      std::string name;
      std::size_t index = 0;
      if (!o.first.IsScalar() || !indexedKey(o.first.Scalar(), name, index) || name != key) {
        continue;
      }
      if (!value.IsSequence() || index >= value.size()) {
        throw FormatError(file, lineOf(o.first),
                          "'" + o.first.Scalar() + "': the base's '" + key + "' has no element " +
                              std::to_string(index) + " (it is " + describe(value) + ")");
      }
      YAML::Node seq(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < value.size(); ++i) {
        seq.push_back(i == index ? merge(value[i], o.second, file) : value[i]);
      }
      value = seq;
    }
    out[kv.first] = value;
    done.push_back(key);
  }
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    std::string name;
    std::size_t index = 0;
    if (indexedKey(key, name, index)) {
      if (std::find(done.begin(), done.end(), name) == done.end()) {
        throw FormatError(file, lineOf(kv.first),
                          "'" + key + "': the base has no sequence '" + name + "'");
      }
      continue;
    }
    if (std::find(done.begin(), done.end(), key) == done.end()) out[kv.first] = kv.second;
  }
  return out;
}

YAML::Node merge(const YAML::Node& base, const YAML::Node& over, const fs::path& file) {
  if (base.IsMap() && over.IsMap()) return mergeMaps(base, over, file);
  return over;
}

bool containsNode(const YAML::Node& tree, const YAML::Node& node) {
  if (tree.is(node)) return true;
  if (tree.IsMap()) {
    for (const auto& kv : tree) {
      if (kv.first.is(node) || containsNode(kv.second, node)) return true;
    }
  } else if (tree.IsSequence()) {
    for (const auto& item : tree) {
      if (containsNode(item, node)) return true;
    }
  }
  return false;
}

/// The path as the base chain compares it: weakly canonical, or, where the file system cannot
/// resolve it (a name too long, a loop of links), a FormatError naming `file` and `where`.
fs::path chainKey(const fs::path& path, const fs::path& file, const std::string& where) {
  std::error_code ec;
  fs::path key = fs::weakly_canonical(path, ec);
  if (ec) {
    throw FormatError(file, where,
                      "cannot resolve '" + printable(path.string(), 80) + "': " + ec.message());
  }
  return key;
}

void load(const fs::path& file, std::string_view what, std::vector<fs::path>& chain,
          LayeredYaml& out) {
  const std::string text = readWholeFile(file, what);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FormatError(file, "line " + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
  refuseDuplicateKeys(doc, file, "");
  chain.push_back(chainKey(file, file, ""));
  const YAML::Node base = doc.IsMap() ? doc["base"] : YAML::Node(YAML::NodeType::Undefined);
  if (!base.IsDefined()) {
    out.doc = doc;
    out.sources.emplace_back(doc, file);
    return;
  }
  const std::string where = "field 'base'" + markSuffix(base.Mark());
  if (!base.IsScalar() || base.Scalar().empty()) {
    throw FormatError(file, where, "expected a file name, got " + describe(base));
  }
  const fs::path base_file = fs::path(base.Scalar()).is_absolute()
                                 ? fs::path(base.Scalar())
                                 : file.parent_path() / base.Scalar();
  if (std::find(chain.begin(), chain.end(), chainKey(base_file, file, where)) != chain.end()) {
    throw FormatError(file, where, "'" + base.Scalar() + "' is this file's own base");
  }
  if (static_cast<int>(chain.size()) >= kMaxDepth) {
    throw FormatError(file, where,
                      "more than " + std::to_string(kMaxDepth) + " files deep in bases");
  }
  load(base_file, what, chain, out);
  if (!out.doc.IsMap()) {
    throw FormatError(base_file, "", "a base must be a map of keys, got " + describe(out.doc));
  }
  YAML::Node own(YAML::NodeType::Map);
  for (const auto& kv : doc) {
    if (!(kv.first.IsScalar() && kv.first.Scalar() == "base")) own[kv.first] = kv.second;
  }
  out.doc = mergeMaps(out.doc, own, file);
  out.sources.emplace_back(doc, file);
}

}  // namespace

fs::path LayeredYaml::fileOf(const YAML::Node& node) const {
  // Innermost first would find a shared node in its base; search from the outermost file.
  for (auto it = sources.rbegin(); it != sources.rend(); ++it) {
    if (containsNode(it->first, node)) return it->second;
  }
  return sources.back().second;
}

LayeredYaml loadLayeredYaml(const fs::path& file, std::string_view what) {
  LayeredYaml out;
  std::vector<fs::path> chain;
  load(file, what, chain, out);
  return out;
}

}  // namespace ofnav::io::detail

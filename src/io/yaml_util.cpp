#include "yaml_util.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

namespace ofnav::io::detail {

namespace {
// A node as the user wrote it, for error messages: scalars verbatim, sequences as [a, b]. The
// depth limit matters: a YAML alias can refer to the collection that contains it.
std::string describeInner(const YAML::Node& node, int depth = 0) {
  if (depth > 3) return "...";
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return node.Scalar();
    case YAML::NodeType::Sequence: {
      std::string s = "[";
      for (std::size_t i = 0; i < node.size(); ++i) {
        if (i > 0) s += ", ";
        s += describeInner(node[i], depth + 1);
      }
      return s + "]";
    }
    case YAML::NodeType::Map: {
      std::string s = "{";
      bool first = true;
      for (const auto& kv : node) {
        if (!first) s += ", ";
        first = false;
        s += describeInner(kv.first, depth + 1) + ": " + describeInner(kv.second, depth + 1);
      }
      return s + "}";
    }
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  return "null";
}

}  // namespace

std::string markSuffix(const YAML::Mark& mark) {
  if (mark.is_null()) return "";
  return fmt::format(" (line {})", mark.line + 1);
}

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsNull() || !node.IsDefined()) return "nothing (null)";
  return describeInner(node);
}

/// Parses a YAML float scalar as std::strtod would, plus the YAML spellings of NaN and infinity.
/// Returns nullopt if the text is not a number.
std::optional<double> parseYamlNumber(std::string text) {
  if (text == ".nan" || text == ".NaN" || text == ".NAN") {
    return std::numeric_limits<double>::quiet_NaN();
  }
  bool negative = false;
  std::string_view body = text;
  if (!body.empty() && (body.front() == '+' || body.front() == '-')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (body == ".inf" || body == ".Inf" || body == ".INF") {
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  // from_chars does not take a leading '+', which YAML allows.
  if (!text.empty() && text.front() == '+') text.erase(0, 1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::string yamlNumber(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, r.ptr);
}

YAML::Node numberSequence(const std::vector<double>& values) {
  YAML::Node seq(YAML::NodeType::Sequence);
  for (double v : values) seq.push_back(yamlNumber(v));
  seq.SetStyle(YAML::EmitterStyle::Flow);
  return seq;
}

void ResolvedConfig::set(const std::string& path, const YAML::Node& value) {
  // Walks "a.b[2].c" from the root, making maps and sequences on the way. Node::reset rebinds
  // the cursor; assignment would overwrite the node it points at.
  YAML::Node cur;
  cur.reset(root_);
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') ++i;
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      const std::size_t index = std::stoul(path.substr(i + 1, close - i - 1));
      if (!cur.IsSequence()) cur = YAML::Node(YAML::NodeType::Sequence);
      while (cur.size() <= index) cur.push_back(YAML::Node(YAML::NodeType::Map));
      YAML::Node next = cur[index];
      cur.reset(next);
      i = close + 1;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (!cur.IsMap()) cur = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[key];
    cur.reset(next);
    i = end == std::string::npos ? path.size() : end;
  }
  cur = value;
}

std::string ResolvedConfig::yaml() const {
  YAML::Emitter out;
  out << root_;
  return std::string(out.c_str()) + "\n";
}

}  // namespace ofnav::io::detail

#include "ofnav/io/model_file.hpp"

#include <array>
#include <bit>
#include <cstring>
#include <stdexcept>

#include "file_text.hpp"
#include "ofnav/common/hash.hpp"
#include "ofnav/io/atomic_file.hpp"
#include "ofnav/io/format_error.hpp"

namespace ofnav::io {

namespace {

static_assert(std::endian::native == std::endian::little,
              "the model format is little-endian; add byte swapping for this platform");

constexpr char kMagic[8] = {'O', 'F', 'N', 'A', 'V', 'M', 'L', 'P'};
constexpr std::uint32_t kLayers = 4;
constexpr std::array<std::array<std::uint32_t, 2>, kLayers> kShapes = {{
    {ResidualMlp::kHidden1, ResidualMlp::kInputs},
    {ResidualMlp::kHidden2, ResidualMlp::kHidden1},
    {ResidualMlp::kHidden3, ResidualMlp::kHidden2},
    {ResidualMlp::kOutputs, ResidualMlp::kHidden3},
}};
constexpr std::uint32_t kMaxCommitLength = 256;
/// The residual base field's one value: beta_v scales v_of (eq. 10). Files once recorded 1
/// (nominal) and 2 (stop_nominal) too; those bases were retired (docs/file_formats.md).
constexpr std::uint32_t kResidualBaseOfmpc = 0;

std::uint64_t fnv1a64(const char* data, std::size_t n) {
  return ofnav::fnv1a64(std::string_view(data, n));
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
  }
  template <class M>
  void matrix(const M& m) {  // row-major
    for (int r = 0; r < m.rows(); ++r) {
      for (int c = 0; c < m.cols(); ++c) put<float>(m(r, c));
    }
  }
  std::string out;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::filesystem::path& file) : b_(bytes), file_(file) {}

  template <class T>
  T get(const char* field) {
    if (pos_ + sizeof(T) > end_) {
      fail(field, "truncated: the file ends at byte " + std::to_string(b_.size()));
    }
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class M>
  void matrix(M& m, const char* field) {
    for (int r = 0; r < m.rows(); ++r) {
      for (int c = 0; c < m.cols(); ++c) m(r, c) = get<float>(field);
    }
  }
  void setEnd(std::size_t end) { end_ = end; }
  std::size_t pos() const { return pos_; }
  const std::string& bytes() const { return b_; }
  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    // The checksum field's own errors already say what is wrong with it.
    throw FormatError(file_, "field '" + field + "'",
                      field == "checksum" ? message : message + note_);
  }
  /// Appended to every later error: a field that fails its check in a file whose checksum
  /// does not match either is damage, not a model from another build.
  void noteBrokenSeal() {
    note_ = " (and the checksum does not match: the file is corrupted or cut short)";
  }

 private:
  const std::string& b_;
  const std::filesystem::path& file_;
  std::size_t pos_ = 0;
  std::size_t end_ = 0;
  std::string note_;
};

}  // namespace

std::string serializeResidualModel(const ResidualMlp& m) {
  m.validate();
  if (m.commit.size() > kMaxCommitLength) {
    throw std::invalid_argument("model commit string longer than 256 bytes");
  }
  if (m.training_kernels.size() > kMaxCommitLength) {
    throw std::invalid_argument("model training_kernels string longer than 256 bytes");
  }
  Writer w;
  w.out.append(kMagic, sizeof kMagic);
  w.put<std::uint32_t>(kModelFormatVersion);
  w.put<std::uint32_t>(kLayers);
  for (const auto& s : kShapes) {
    w.put<std::uint32_t>(s[0]);
    w.put<std::uint32_t>(s[1]);
  }
  w.put<std::uint32_t>(kFeatureCount);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(m.feature_set));
  w.put<std::uint32_t>(kResidualBaseOfmpc);
  w.matrix(m.feature_mean);
  w.matrix(m.feature_std);
  w.put<double>(m.delta_omega_max);
  w.put<std::uint64_t>(m.training_seed);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(m.commit.size()));
  w.out.append(m.commit);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(m.training_kernels.size()));
  w.out.append(m.training_kernels);
  w.matrix(m.w1);
  w.matrix(m.b1);
  w.matrix(m.w2);
  w.matrix(m.b2);
  w.matrix(m.w3);
  w.matrix(m.b3);
  w.matrix(m.w4);
  w.matrix(m.b4);
  w.put<std::uint64_t>(fnv1a64(w.out.data(), w.out.size()));
  return w.out;
}

ResidualMlp parseResidualModel(const std::string& bytes, const std::filesystem::path& file) {
  Reader r(bytes, file);
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw FormatError(file, "field 'magic'",
                      "not an ofnav model file (expected it to start with \"OFNAVMLP\")");
  }
  if (bytes.size() < sizeof kMagic + 8) r.fail("checksum", "truncated: the file is too short");
  // Everything but the trailing checksum is read under the checksum's protection.
  r.setEnd(bytes.size() - 8);
  for (std::size_t i = 0; i < sizeof kMagic; ++i) r.get<char>("magic");
  const auto version = r.get<std::uint32_t>("version");
  if (version < 2 || version > kModelFormatVersion) {
    r.fail("version", "format version " + std::to_string(version) +
                          ", this build reads versions 2 to " +
                          std::to_string(kModelFormatVersion));
  }
  // The fields are checked in order below, so a damaged file would otherwise report the first
  // field the damage made implausible (a wrong layer shape, say) as if the file were intact.
  // Checked only once the version is known: another version may seal its files differently.
  {
    std::uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
    if (stored != fnv1a64(bytes.data(), bytes.size() - 8)) r.noteBrokenSeal();
  }
  const auto layers = r.get<std::uint32_t>("layer_count");
  if (layers != kLayers) {
    r.fail("layer_count", "expected 4 layers (15-64-64-32-2), got " + std::to_string(layers));
  }
  for (std::uint32_t i = 0; i < kLayers; ++i) {
    const auto out = r.get<std::uint32_t>("layer_shape");
    const auto in = r.get<std::uint32_t>("layer_shape");
    if (out != kShapes[i][0] || in != kShapes[i][1]) {
      r.fail("layer_shape[" + std::to_string(i) + "]",
             "expected " + std::to_string(kShapes[i][0]) + " x " + std::to_string(kShapes[i][1]) +
                 ", got " + std::to_string(out) + " x " + std::to_string(in));
    }
  }
  const auto features = r.get<std::uint32_t>("feature_count");
  if (features != static_cast<std::uint32_t>(kFeatureCount)) {
    r.fail("feature_count", "expected 15, got " + std::to_string(features));
  }
  ResidualMlp m;
  const auto set = r.get<std::uint32_t>("feature_set");
  if (set != static_cast<std::uint32_t>(FeatureSet::Table) &&
      set != static_cast<std::uint32_t>(FeatureSet::Lookahead)) {
    r.fail("feature_set", "expected 1 (table) or 2 (lookahead), got " + std::to_string(set));
  }
  m.feature_set = static_cast<FeatureSet>(set);
  if (version >= 3) {
    const auto base = r.get<std::uint32_t>("residual_base");
    if (base != kResidualBaseOfmpc) {
      const char* const name = base == 1 ? " (nominal)" : base == 2 ? " (stop_nominal)" : "";
      r.fail("residual_base",
             "expected 0 (ofmpc, v = beta_v * v_of: the only residual base), got " +
                 std::to_string(base) + name + "; a model trained on another base cannot run here");
    }
  }
  r.matrix(m.feature_mean, "feature_mean");
  r.matrix(m.feature_std, "feature_std");
  m.delta_omega_max = r.get<double>("delta_omega_max");
  m.training_seed = r.get<std::uint64_t>("training_seed");
  const auto commit_length = r.get<std::uint32_t>("commit");
  if (commit_length > kMaxCommitLength) {
    r.fail("commit", "length " + std::to_string(commit_length) + " exceeds 256");
  }
  for (std::uint32_t i = 0; i < commit_length; ++i) m.commit.push_back(r.get<char>("commit"));
  if (version >= 4) {
    const auto kernels_length = r.get<std::uint32_t>("training_kernels");
    if (kernels_length > kMaxCommitLength) {
      r.fail("training_kernels", "length " + std::to_string(kernels_length) + " exceeds 256");
    }
    for (std::uint32_t i = 0; i < kernels_length; ++i) {
      m.training_kernels.push_back(r.get<char>("training_kernels"));
    }
  }
  r.matrix(m.w1, "layer[0].weights");
  r.matrix(m.b1, "layer[0].bias");
  r.matrix(m.w2, "layer[1].weights");
  r.matrix(m.b2, "layer[1].bias");
  r.matrix(m.w3, "layer[2].weights");
  r.matrix(m.b3, "layer[2].bias");
  r.matrix(m.w4, "layer[3].weights");
  r.matrix(m.b4, "layer[3].bias");
  const std::size_t body = r.pos();
  r.setEnd(bytes.size());
  const auto stored = r.get<std::uint64_t>("checksum");
  if (r.pos() != bytes.size()) {
    r.fail("checksum", std::to_string(bytes.size() - r.pos()) +
                           " unexpected bytes after the checksum (expected " +
                           std::to_string(r.pos()) + " bytes in all)");
  }
  if (stored != fnv1a64(bytes.data(), body)) {
    r.fail("checksum", "mismatch: the file is corrupted");
  }
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    throw FormatError(file, "", e.what());
  }
  return m;
}

ResidualMlp loadResidualModel(const std::filesystem::path& file) {
  return parseResidualModel(detail::readWholeFile(file, "model"), file);
}

void saveResidualModel(const ResidualMlp& model, const std::filesystem::path& file) {
  std::string bytes;
  try {
    bytes = serializeResidualModel(model);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file.string() + ": not written: " + e.what());
  }
  writeFileAtomically(file, bytes);
}

}  // namespace ofnav::io

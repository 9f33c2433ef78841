// The Neural-OFMPC model file: a byte-exact round trip, and every corruption is an error that
// names the file and the field, never a silently wrong network.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "io_test_util.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/model_file.hpp"
#include "ofnav/random/rng.hpp"

namespace ofnav::io {
namespace {

using test::formatErrorOf;
using test::TempDir;
using ::testing::HasSubstr;

ResidualMlp randomModel(std::uint64_t seed) {
  Rng rng(seed);
  ResidualMlp m;
  const auto fill = [&](auto& mat) {
    for (int r = 0; r < mat.rows(); ++r) {
      for (int c = 0; c < mat.cols(); ++c) mat(r, c) = static_cast<float>(rng.uniform(-0.5, 0.5));
    }
  };
  fill(m.w1), fill(m.b1), fill(m.w2), fill(m.b2), fill(m.w3), fill(m.b3), fill(m.w4), fill(m.b4);
  fill(m.feature_mean);
  for (int i = 0; i < kFeatureCount; ++i) m.feature_std(i) = 0.5f + static_cast<float>(i) / 10;
  m.delta_omega_max = 0.3;
  m.training_seed = 1234567890123ULL;
  m.commit = "0123abcd";
  m.training_kernels = "ATen AVX2, OpenBLAS Haswell";  // 27 bytes
  m.feature_set = FeatureSet::Table;  // not the default, so the round trip proves it is stored
  return m;
}

// Header layout: magic 8, version 4, layer count 4, shapes 32, feature count 4, feature set 4,
// residual base 4 -> 60 bytes, then 2 x 15 floats (120), delta_omega_max 8, seed 8, commit
// length 4 + 8 bytes, kernels length 4 + 27 bytes.
constexpr std::size_t kVersionOffset = 8;
constexpr std::size_t kShapeOffset = 16;
constexpr std::size_t kFeatureSetOffset = 52;
constexpr std::size_t kBaseOffset = 56;
constexpr std::size_t kMeanOffset = 60;
constexpr std::size_t kKernelsOffset = kMeanOffset + 120 + 8 + 8 + 4 + 8;
constexpr std::size_t kWeightsOffset = kKernelsOffset + 4 + 27;

/// A version-3 image of `bytes` (version 4): the training-kernels field removed.
void toVersionThree(std::string& bytes) {
  bytes[kVersionOffset] = 3;
  bytes.erase(kKernelsOffset, 4 + 27);
}

/// Rewrites the trailing checksum so a deliberate edit reaches the field checks behind it.
void reseal(std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i + 8 < bytes.size(); ++i) {
    h ^= static_cast<unsigned char>(bytes[i]);
    h *= 0x100000001b3ULL;
  }
  std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
}

TEST(ModelFile, RoundTripIsExact) {
  TempDir dir;
  const ResidualMlp m = randomModel(5);
  const auto file = dir / "m.ofnn";
  saveResidualModel(m, file);
  const ResidualMlp back = loadResidualModel(file);
  EXPECT_EQ(serializeResidualModel(back), serializeResidualModel(m));
  EXPECT_EQ(back.commit, "0123abcd");
  EXPECT_EQ(back.training_seed, 1234567890123ULL);
  EXPECT_EQ(back.delta_omega_max, 0.3);
  EXPECT_EQ(back.feature_set, FeatureSet::Table);
  EXPECT_EQ(serializeResidualModel(m).substr(kBaseOffset, 4), std::string(4, '\0'));  // ofmpc
  Rng rng(9);
  for (int t = 0; t < 20; ++t) {
    FeatureVector x;
    for (int i = 0; i < kFeatureCount; ++i) x(i) = static_cast<float>(rng.uniform(-1, 1));
    EXPECT_EQ(back.forward(x), m.forward(x));
  }
  // 60 + 120 + 8 + 8 + 4 + 8 header bytes, 15*64+64 + 64*64+64 + 64*32+32 + 32*2+2 = 7330
  // floats, 8 checksum bytes.
  EXPECT_EQ(serializeResidualModel(m).size(), kWeightsOffset + 7330 * 4 + 8);
}

struct Corruption {
  const char* name;
  std::function<void(std::string&)> edit;
  const char* expected;
};

class ModelFileCorruption : public ::testing::TestWithParam<Corruption> {};

TEST_P(ModelFileCorruption, IsAFormatErrorNamingTheField) {
  std::string bytes = serializeResidualModel(randomModel(1));
  GetParam().edit(bytes);
  const std::string msg = formatErrorOf([&] { parseResidualModel(bytes, "model.ofnn"); });
  EXPECT_THAT(msg, HasSubstr("model.ofnn: "));
  EXPECT_THAT(msg, HasSubstr(GetParam().expected));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ModelFileCorruption,
    ::testing::Values(
        Corruption{"Empty", [](std::string& b) { b.clear(); }, "not an ofnav model file"},
        Corruption{"BadMagic", [](std::string& b) { b[0] = 'X'; }, "not an ofnav model file"},
        Corruption{"FutureVersion",
                   [](std::string& b) {
                     b[kVersionOffset] = 5;
                     reseal(b);
                   },
                   "field 'version': format version 5, this build reads versions 2 to 4"},
        Corruption{"VersionOneHasNoFeatureSet",
                   [](std::string& b) {
                     b[kVersionOffset] = 1;
                     reseal(b);
                   },
                   "field 'version': format version 1, this build reads versions 2 to 4"},
        Corruption{"UnknownResidualBase",
                   [](std::string& b) {
                     b[kBaseOffset] = 5;
                     reseal(b);
                   },
                   "field 'residual_base': expected 0 (ofmpc, v = beta_v * v_of: the only "
                   "residual base), got 5; a model trained on another base cannot run here"},
        // Bases that version-3 files could record until they were retired.
        Corruption{"RetiredNominalBase",
                   [](std::string& b) {
                     b[kBaseOffset] = 1;
                     reseal(b);
                   },
                   "field 'residual_base': expected 0 (ofmpc, v = beta_v * v_of: the only "
                   "residual base), got 1 (nominal)"},
        Corruption{"RetiredStopNominalBase",
                   [](std::string& b) {
                     b[kBaseOffset] = 2;
                     reseal(b);
                   },
                   "got 2 (stop_nominal)"},
        Corruption{"UnknownFeatureSet",
                   [](std::string& b) {
                     b[kFeatureSetOffset] = 7;
                     reseal(b);
                   },
                   "field 'feature_set': expected 1 (table) or 2 (lookahead), got 7"},
        Corruption{"WrongShape",
                   [](std::string& b) {
                     b[kShapeOffset] = 32;  // first layer 32 x 15 instead of 64 x 15
                     reseal(b);
                   },
                   "field 'layer_shape[0]': expected 64 x 15, got 32 x 15"},
        // The layer shapes are fixed, so a header claiming a billion weights is refused before
        // anything is allocated for them.
        Corruption{"ABillionWeights",
                   [](std::string& b) {
                     const std::uint32_t billion = 1'000'000'000;
                     for (int k = 0; k < 4; ++k) {
                       b[kShapeOffset + k] = static_cast<char>((billion >> (8 * k)) & 0xff);
                     }
                     reseal(b);
                   },
                   "field 'layer_shape[0]': expected 64 x 15, got 1000000000 x 15"},
        Corruption{"TruncatedInTheWeights", [](std::string& b) { b.resize(b.size() - 100); },
                   "truncated"},
        Corruption{"TruncatedInTheHeader", [](std::string& b) { b.resize(30); }, "truncated"},
        Corruption{"TruncatedInTheResidualBase",
                   [](std::string& b) { b.resize(kBaseOffset + 2 + 8); }, "truncated"},
        Corruption{
            "TrailingBytes", [](std::string& b) { b += "junk"; },
            "4 unexpected bytes after the checksum (expected 29567 bytes in all)"},  // 29536 + 4 +
                                                                                     // 27
        // A damaged header field, not resealed: the field that fails names the damage too.
        Corruption{"FlippedShapeByte", [](std::string& b) { b[kShapeOffset] ^= 0x01; },
                   "field 'layer_shape[0]': expected 64 x 15, got 65 x 15 (and the checksum does "
                   "not match: the file is corrupted or cut short)"},
        Corruption{"TruncatedNamesTheBrokenSeal", [](std::string& b) { b.resize(b.size() - 100); },
                   "(and the checksum does not match: the file is corrupted or cut short)"},
        Corruption{"FlippedWeightByte", [](std::string& b) { b[kWeightsOffset + 1001] ^= 0x40; },
                   "field 'checksum': mismatch: the file is corrupted"},
        Corruption{"NaNWeightResealed",
                   [](std::string& b) {
                     const float nan = std::numeric_limits<float>::quiet_NaN();
                     std::memcpy(b.data() + kWeightsOffset + 40, &nan, 4);
                     reseal(b);
                   },
                   "non-finite weight"},
        Corruption{"ZeroFeatureStdResealed",
                   [](std::string& b) {
                     const float zero = 0.0f;
                     std::memcpy(b.data() + kMeanOffset + 60, &zero, 4);  // feature_std[0]
                     reseal(b);
                   },
                   "feature_std must be positive"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ModelFile, ThePaddedFileIsNotCalledCorrupted) {
  // 4 bytes appended: the fields all read back, and the error is about the padding alone, not
  // the broken-seal note (the last 8 bytes are no longer the checksum).
  std::string bytes = serializeResidualModel(randomModel(1));
  bytes += "junk";
  const std::string msg = formatErrorOf([&] { parseResidualModel(bytes, "model.ofnn"); });
  EXPECT_THAT(msg, HasSubstr("unexpected bytes after the checksum"));
  EXPECT_THAT(msg, ::testing::Not(HasSubstr("checksum does not match")));
}

TEST(ModelFile, MissingFileIsNamed) {
  TempDir dir;
  EXPECT_THAT(formatErrorOf([&] { loadResidualModel(dir / "none.ofnn"); }), HasSubstr("none.ofnn"));
}

TEST(ModelFile, RefusesToWriteAnInvalidModel) {
  ResidualMlp m = randomModel(2);
  m.commit = std::string(300, 'a');
  EXPECT_THROW(serializeResidualModel(m), std::invalid_argument);
  TempDir dir;
  try {
    saveResidualModel(m, dir / "m.ofnn");
    ADD_FAILURE() << "saved a model with a 300-byte commit";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("m.ofnn: not written: model commit string longer than 256"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "m.ofnn"));
}

TEST(ModelFile, TheShippedModelRecordsWhatItWasTrainedOn) {
  // models/neural_ofmpc.ofnn: `ofnav train --config configs/train.yaml --seed 1` at 6e70a81 on
  // the pinned kernels (train/kernels.hpp); its weights are bit for bit those trained at a2c8c55
  // (docs/experiments/training_reproducibility.md). Written back, it is the same bytes.
  const std::string file = std::string(OFNAV_SOURCE_DIR) + "/models/neural_ofmpc.ofnn";
  const ResidualMlp m = loadResidualModel(file);
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(serializeResidualModel(m), bytes);
  EXPECT_EQ(bytes.substr(kVersionOffset, 4), std::string("\x04\0\0\0", 4));
  EXPECT_EQ(bytes.substr(kBaseOffset, 4), std::string(4, '\0'));  // residual base 0: ofmpc
  EXPECT_EQ(m.feature_set, FeatureSet::Lookahead);
  EXPECT_EQ(m.training_seed, 1u);
  EXPECT_EQ(m.commit, "6e70a81");
  EXPECT_THAT(m.training_kernels, ::testing::StartsWith("ATen AVX2, OpenBLAS Haswell"));
}

TEST(ModelFile, VersionTwoStillLoadsWithoutTheBaseField) {
  // A version-2 image: the version-3 bytes without the residual base field, resealed.
  std::string bytes = serializeResidualModel(randomModel(3));
  toVersionThree(bytes);
  bytes[kVersionOffset] = 2;
  bytes.erase(kBaseOffset, 4);
  reseal(bytes);
  const ResidualMlp m = parseResidualModel(bytes, "old.ofnn");
  EXPECT_EQ(m.feature_set, FeatureSet::Table);
  EXPECT_EQ(m.w4, randomModel(3).w4);
}

TEST(ModelFile, VersionThreeStillLoadsWithoutTheTrainingKernels) {
  std::string bytes = serializeResidualModel(randomModel(4));
  toVersionThree(bytes);
  reseal(bytes);
  const ResidualMlp m = parseResidualModel(bytes, "v3.ofnn");
  EXPECT_EQ(m.training_kernels, "");
  EXPECT_EQ(m.commit, "0123abcd");
  EXPECT_EQ(m.w4, randomModel(4).w4);
}

TEST(ModelFile, TrainingKernelsRoundTripAndAreBounded) {
  const ResidualMlp m = randomModel(5);
  EXPECT_EQ(parseResidualModel(serializeResidualModel(m), "m.ofnn").training_kernels,
            "ATen AVX2, OpenBLAS Haswell");
  ResidualMlp long_kernels = m;
  long_kernels.training_kernels = std::string(257, 'k');
  EXPECT_THROW(serializeResidualModel(long_kernels), std::invalid_argument);
  // A length over 256 in a file is refused, naming the field.
  std::string bytes = serializeResidualModel(m);
  const std::uint32_t huge = 1000;
  std::memcpy(bytes.data() + kKernelsOffset, &huge, 4);
  reseal(bytes);
  EXPECT_THAT(formatErrorOf([&] { parseResidualModel(bytes, "m.ofnn"); }),
              HasSubstr("field 'training_kernels': length 1000 exceeds 256"));
}

}  // namespace
}  // namespace ofnav::io

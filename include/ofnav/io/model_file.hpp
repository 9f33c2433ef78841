// The Neural-OFMPC model file (`.ofnn`), version 4: a little-endian binary file that carries
// the residual MLP's weights, its input standardisation and output scaling, and its
// provenance, guarded by a checksum.
//
//   offset  size            field
//   0       8               magic "OFNAVMLP"
//   8       4   u32         format version (4; 3 had no training kernels, 2 no residual base)
//   12      4   u32         layer count (4)
//   16      4 x (4 + 4)     layer shapes (outputs, inputs): (64,15) (64,64) (32,64) (2,32)
//   48      4   u32         feature count (15)
//   52      4   u32         feature set (1 table, 2 lookahead; learning/features.hpp)
//   56      4   u32         residual base: 0 (ofmpc, v = beta_v * v_of), the only value read
//   60      15 x 4  f32     feature mean
//           15 x 4  f32     feature standard deviation (> 0)
//           8   f64         delta_omega_max [rad/s]
//           8   u64         training seed
//           4   u32         commit length n (<= 256), then n bytes: the project commit
//           4   u32         kernels length k (<= 256), then k bytes: the kernels and CPU it was
//                           trained on (version 4 on)
//           per layer: outputs x inputs f32 weights (row-major), outputs f32 biases
//           8   u64         FNV-1a 64 checksum of every byte before it
//
// Loading checks all of it: a wrong magic, version, shape or length, a truncated or padded
// file, a checksum mismatch or non-finite values are errors naming the file and the field.
// Fields are checked in order; when one fails in a file whose checksum does not match either,
// the error says so, since the field is then most likely damaged, not from another build.
// Versions 2 (no residual base field: their base is ofmpc too) and 3 (no training kernels) are
// still read.
#pragma once

#include <filesystem>
#include <string>

#include "ofnav/control/residual_mlp.hpp"

namespace ofnav::io {

constexpr std::uint32_t kModelFormatVersion = 4;

/// The file's bytes for `model`.
std::string serializeResidualModel(const ResidualMlp& model);
/// Parses bytes written by serializeResidualModel. Throws FormatError naming `file` (used in
/// messages only) and the field.
ResidualMlp parseResidualModel(const std::string& bytes, const std::filesystem::path& file);

/// Reads and validates a model file. Throws FormatError.
ResidualMlp loadResidualModel(const std::filesystem::path& file);
/// Writes atomically (temporary file, then rename). Throws std::runtime_error naming the file,
/// or std::invalid_argument naming it for a model serializeResidualModel refuses (nothing is
/// written then).
void saveResidualModel(const ResidualMlp& model, const std::filesystem::path& file);

}  // namespace ofnav::io

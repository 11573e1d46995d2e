// NumPy .npy files holding one 2-D array: a hand-written reader (format
// versions 1.0, 2.0 and 3.0) and writer (version 1.0, byte-for-byte what
// numpy.save writes). Only what a scan needs is supported: C order, uint8 or
// little-endian float32. Debian packages no C++ .npy library; the format is a
// short Python-literal header followed by the raw array.
//
// Errors: the readers throw bfar::IoError(path, reason) with a precise
// reason (empty file, bad magic, unsupported version, truncated header,
// malformed header dict, unsupported dtype, not 2-D, Fortran order, data
// shorter or longer than the shape says; for scans, NaN/Inf). The writers
// throw bfar::InputError for a null data pointer and IoError naming the file
// when it cannot be written; they are atomic (see atomic_file.hpp): the file
// appears complete or not at all.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "bfar/io/scan_file.hpp"

namespace bfar::io {

enum class NpyDType { u8, f32 };

/// A 2-D array read from a .npy file, row-major. Exactly one of `u8` / `f32`
/// (the one `dtype` names) holds rows * cols elements; the other is empty.
struct NpyArray {
  NpyDType dtype = NpyDType::u8;
  std::size_t rows = 0, cols = 0;
  std::vector<std::uint8_t> u8;
  std::vector<float> f32;
};

/// Reads a 2-D C-order array of dtype '|u1' (also '<u1') or '<f4'. Any
/// other file throws IoError naming `path`; the reason says what was found
/// (e.g. "dtype '<f8' is not supported: expected uint8 ('|u1') or float32
/// ('<f4')", "has shape (6,) (1-D): expected a 2-D array").
NpyArray read_npy(const std::filesystem::path& path);

/// Parses the bytes of a .npy file (what read_npy does after reading it; the
/// fuzz targets call it), with the same errors naming `name`.
NpyArray decode_npy(std::span<const std::uint8_t> bytes, const std::string& name);

/// Reads a .npy file as a scan: rows are azimuths at evenly_spaced_angle(i,
/// rows), timestamps 0, all azimuths valid, bins of `resolution_m`. Besides
/// read_npy's errors, throws IoError for an empty array (no rows or no
/// columns) and for a NaN or infinite float32 value (naming its row and
/// column), and ConfigError for a resolution that is not positive and finite.
AnyScan read_npy_scan(const std::filesystem::path& path, double resolution_m);

/// read_npy_scan on the bytes of a file; errors name `name`.
AnyScan decode_npy_scan(std::span<const std::uint8_t> bytes, const std::string& name,
                        double resolution_m);

/// Writes a rows x cols row-major array as .npy version 1.0 with numpy's own
/// header (keys sorted, room to grow the first axis, padded with spaces so
/// the data starts at a multiple of 64 bytes, ending in '\n'). Atomic.
/// Throws InputError if `data` is null for a non-empty array, IoError
/// naming `path` if it cannot be written.
void write_npy(const std::filesystem::path& path, const std::uint8_t* data, std::size_t rows,
               std::size_t cols);
void write_npy(const std::filesystem::path& path, const float* data, std::size_t rows,
               std::size_t cols);

}  // namespace bfar::io

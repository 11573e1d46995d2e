// File primitives shared by the io readers and writers: atomic replacement
// of an output file, and whole-file reads with clear errors.
//
// Atomicity: a writer builds its output in a temporary file beside the
// target (same directory, so the final rename(2) never crosses a file
// system) and renames it onto the target only once it is complete. A reader
// therefore sees either the old file or the new one, never a half-written
// one, and a failed write leaves the target exactly as it was and no
// temporary file behind. The temporary file is not fsync'ed: this protects
// against failures of the writer, not against a power loss (datasets are
// written thousands of files at a time, and a sync per file would dominate).
// Replacing an existing target gives it default permissions (0666 & ~umask).
//
// Errors: every function throws bfar::IoError naming the file it was asked
// to write or read; nothing here prints or exits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace bfar::io {

/// Calls `write(temp)` with a not-yet-existing path in the directory of
/// `target` (".<name>.tmp.<pid>.<counter>"), which `write` must create and
/// fill, then renames it onto `target` (replacing any existing file).
///
/// Throws IoError naming `target` if `write` throws or the rename fails; in
/// both cases the temporary file is removed and `target` is untouched. An
/// IoError thrown by `write` about `temp` keeps its problem text and is
/// re-thrown naming `target`; an IoError about another file is re-thrown
/// unchanged; any other std::exception becomes an IoError whose problem is its
/// what(). Safe to call from several threads (temporary names never collide).
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& temp)>& write);

/// Atomically replaces `target` with the concatenation of `parts`.
/// Throws IoError naming `target` (cannot create, short write, rename failed).
void write_bytes_atomically(const std::filesystem::path& target,
                            std::initializer_list<std::span<const std::byte>> parts);

/// Atomically replaces `target` with `content` (small text outputs: CSV, ...).
/// Throws IoError naming `target`.
void write_text_atomically(const std::filesystem::path& target, std::string_view content);

/// Reads the first `max_bytes` bytes of `path` (all of it by default); a
/// shorter file gives fewer bytes, an empty file an empty vector.
/// Throws IoError naming `path`: "file does not exist", "is a directory",
/// "cannot open for reading: <reason>" or "read error: <reason>".
std::vector<std::uint8_t> read_file_bytes(
    const std::filesystem::path& path,
    std::size_t max_bytes = std::numeric_limits<std::size_t>::max());

/// The whole of `path` as text (index files, CSVs): read_file_bytes' bytes
/// and errors.
std::string read_file_text(const std::filesystem::path& path);

}  // namespace bfar::io

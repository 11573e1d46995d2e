#include "bfar/io/atomic_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <memory>
#include <string>
#include <system_error>

#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;

struct FileCloser {
  void operator()(std::FILE* file) const noexcept { std::fclose(file); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

std::string errno_text(int error) { return std::generic_category().message(error); }

// The pid keeps two processes writing the same target apart, the counter two
// threads (or two calls) of one process.
fs::path temporary_path_for(const fs::path& target) {
  static std::atomic<unsigned long long> counter{0};
  const unsigned long long n = counter.fetch_add(1, std::memory_order_relaxed);
  const std::string name = "." + target.filename().string() + ".tmp." +
                           std::to_string(static_cast<long long>(::getpid())) + "." +
                           std::to_string(n);
  return target.parent_path() / name;
}

void remove_quietly(const fs::path& path) noexcept {
  std::error_code ignored;
  fs::remove(path, ignored);
}

// Writes `parts` to a new file at `path`; throws IoError naming `path`.
void write_parts(const fs::path& path, std::initializer_list<std::span<const std::byte>> parts) {
  FilePtr file(std::fopen(path.c_str(), "wb"));
  if (!file) throw IoError(path.string(), "cannot create: " + errno_text(errno));
  for (const auto part : parts) {
    if (part.empty()) continue;
    if (std::fwrite(part.data(), 1, part.size(), file.get()) != part.size())
      throw IoError(path.string(), "write error: " + errno_text(errno));
  }
  // fclose flushes the stdio buffer: a full disk is often reported only here.
  std::FILE* raw = file.release();
  if (std::fclose(raw) != 0) throw IoError(path.string(), "write error: " + errno_text(errno));
}

}  // namespace

void write_atomically(const fs::path& target,
                      const std::function<void(const fs::path& temp)>& write) {
  const std::string target_name = target.string();
  if (!target.has_filename()) throw IoError(target_name, "is not a file path (no file name)");
  const fs::path temp = temporary_path_for(target);
  try {
    write(temp);
  } catch (const IoError& error) {
    remove_quietly(temp);
    // The temporary name is an implementation detail: report the target.
    if (error.path() == temp.string()) throw IoError(target_name, error.problem());
    throw;
  } catch (const std::exception& error) {
    remove_quietly(temp);
    throw IoError(target_name, error.what());
  } catch (...) {
    remove_quietly(temp);
    throw;
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    remove_quietly(temp);
    throw IoError(target_name, "cannot replace with the written file: " + ec.message());
  }
}

void write_bytes_atomically(const fs::path& target,
                            std::initializer_list<std::span<const std::byte>> parts) {
  write_atomically(target, [&](const fs::path& temp) { write_parts(temp, parts); });
}

void write_text_atomically(const fs::path& target, std::string_view content) {
  write_bytes_atomically(target, {std::as_bytes(std::span(content.data(), content.size()))});
}

std::vector<std::uint8_t> read_file_bytes(const fs::path& path, std::size_t max_bytes) {
  const std::string name = path.string();
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) throw IoError(name, "file does not exist");
  if (status.type() == fs::file_type::directory) throw IoError(name, "is a directory, not a file");

  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw IoError(name, "cannot open for reading: " + errno_text(errno));

  std::vector<std::uint8_t> bytes;
  const std::uintmax_t size = fs::file_size(path, ec);
  // One spare byte lets the read that finds EOF happen without reallocating.
  if (!ec && size < max_bytes) bytes.reserve(static_cast<std::size_t>(size) + 1);
  // Read until EOF rather than trusting the size: the file may be a pipe, or
  // change while it is read.
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  while (bytes.size() < max_bytes) {
    const std::size_t old_size = bytes.size();
    const std::size_t room = bytes.capacity() - old_size;
    const std::size_t want = std::min(room > 0 ? room : kChunk, max_bytes - old_size);
    bytes.resize(old_size + want);
    const std::size_t got = std::fread(bytes.data() + old_size, 1, want, file.get());
    bytes.resize(old_size + got);
    if (got < want) {
      if (std::ferror(file.get())) throw IoError(name, "read error: " + errno_text(errno));
      break;
    }
  }
  return bytes;
}

std::string read_file_text(const fs::path& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace bfar::io

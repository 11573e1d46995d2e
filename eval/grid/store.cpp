#include "bfar/eval/grid/store.hpp"

#include <string>
#include <string_view>

#include "bfar/io/atomic_file.hpp"
#include "bfar/core/error.hpp"

namespace bfar::eval {
namespace {

std::string key_text(const GridRow& r) {
  return "a = " + number_text(r.a) + ", b = " + number_text(r.b) + " on " + r.sequence;
}

}  // namespace

GridStore::GridStore(std::filesystem::path path) : path_(std::move(path)) {
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec)) return;
  const std::vector<std::uint8_t> bytes = io::read_file_bytes(path_);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  std::size_t start = 0, line = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view content = text.substr(start, end - start);
    start = end + 1;
    ++line;
    if (!content.empty() && content.back() == '\r') content.remove_suffix(1);
    if (line == 1) {
      if (content != kGridCsvHeader)
        throw IoError(path_.string(), "line 1: not a grid result file (expected the header " +
                                          std::string(kGridCsvHeader) + ")");
      continue;
    }
    if (content.empty()) continue;
    GridRow row = parse_grid_row(content, path_, line);
    for (const GridRow& other : rows_)
      if (other.same_key(row))
        throw IoError(path_.string(), "line " + std::to_string(line) + ": a second row for " +
                                          key_text(row));
    rows_.push_back(std::move(row));
  }
  if (line == 0) throw IoError(path_.string(), "empty file (expected the grid CSV header)");
}

std::vector<GridRow> GridStore::rows() const {
  std::lock_guard lock(mutex_);
  return rows_;
}

std::size_t GridStore::size() const {
  std::lock_guard lock(mutex_);
  return rows_.size();
}

std::optional<GridRow> GridStore::find(const GridRow& key) const {
  std::lock_guard lock(mutex_);
  for (const GridRow& r : rows_)
    if (r.same_key(key)) return r;
  return std::nullopt;
}

void GridStore::put(const GridRow& row) {
  std::lock_guard lock(mutex_);
  const std::vector<GridRow> before = rows_;
  bool replaced = false;
  for (GridRow& r : rows_)
    if (r.same_key(row)) {
      r = row;
      replaced = true;
      break;
    }
  if (!replaced) rows_.push_back(row);
  try {
    write_locked();
  } catch (...) {
    rows_ = before;  // the file is unchanged, and so is the store
    throw;
  }
}

void GridStore::clear() {
  std::lock_guard lock(mutex_);
  std::vector<GridRow> before;
  before.swap(rows_);
  try {
    write_locked();
  } catch (...) {
    rows_.swap(before);
    throw;
  }
}

void GridStore::write_locked() const {
  std::string text(kGridCsvHeader);
  text += '\n';
  for (const GridRow& r : rows_) {
    text += format_grid_row(r);
    text += '\n';
  }
  io::write_text_atomically(path_, text);
}

}  // namespace bfar::eval

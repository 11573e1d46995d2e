// The grid's result file: one CSV row per finished job (row.hpp),
// rewritten atomically after every job, so a grid killed at any moment —
// kill -9 included — leaves a valid file holding every job finished so far,
// and the next run resumes from it (runner.hpp: plan_grid).
//
//   bfar::eval::GridStore store("out/grid.csv");   // reads it if it exists
//   if (auto row = store.find(key)) ...            // a finished job
//   store.put(row);                                // add or replace, then rewrite
//
// File: kGridCsvHeader, then the rows in the order they were first put (rows
// read from an existing file first, in file order). Rows of other jobs (other
// cells, sequences or configurations) are kept as they are: the file is a
// record of everything computed into that folder; which rows a grid may reuse
// is decided by plan_grid.
// Each put() writes the whole file to a temporary sibling and renames it
// onto the target (io/atomic_file.hpp); with a few hundred rows that costs
// far less than the seconds a job takes.
//
// Errors: the constructor throws IoError(path, ...) for a file that cannot
// be read, a wrong header, a malformed row ("line N: column X ...") or two
// rows of the same key; put() and clear() throw IoError naming the file when
// it cannot be written (the file on disk is then unchanged). Threads: every
// member may be called concurrently (one mutex; put() holds it while the
// file is written, so writes never interleave).
#pragma once

#include <cstddef>
#include <filesystem>
#include <mutex>
#include <optional>
#include <vector>

#include "bfar/eval/grid/row.hpp"

namespace bfar::eval {

class GridStore {
 public:
  /// Reads `path` if it exists (an empty store otherwise; nothing is written
  /// until put or clear).
  explicit GridStore(std::filesystem::path path);

  const std::filesystem::path& path() const noexcept { return path_; }
  std::vector<GridRow> rows() const;
  std::size_t size() const;
  /// The row with the key (a, b, sequence) of `key`, if any.
  std::optional<GridRow> find(const GridRow& key) const;
  /// Adds `row`, or replaces the row of its key, and rewrites the file.
  void put(const GridRow& row);
  /// Drops every row and rewrites the file (header only).
  void clear();

 private:
  void write_locked() const;

  std::filesystem::path path_;
  mutable std::mutex mutex_;
  std::vector<GridRow> rows_;
};

}  // namespace bfar::eval

#include "bfar/eval/grid/row.hpp"

#include <charconv>
#include <cmath>
#include <vector>

#include "bfar/core/error.hpp"

namespace bfar::eval {
namespace {

constexpr std::size_t kColumns = 14;

std::string optional_text(const std::optional<double>& v) {
  return v ? number_text(*v) : std::string();
}

std::vector<std::string_view> split(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    fields.push_back(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

// Reads the fields of one line, naming the column of the first bad one.
class FieldReader {
 public:
  FieldReader(std::vector<std::string_view> fields, const std::filesystem::path& path,
              std::size_t line)
      : fields_(std::move(fields)), path_(path), line_(line) {}

  [[noreturn]] void fail(std::string_view column, std::string_view problem) const {
    throw IoError(path_.string(), "line " + std::to_string(line_) + ": column " +
                                      std::string(column) + " " + std::string(problem));
  }

  std::string_view text(std::size_t i, std::string_view column) const {
    if (fields_[i].empty()) fail(column, "is empty");
    return fields_[i];
  }

  double number(std::size_t i, std::string_view column) const {
    const std::string_view t = text(i, column);
    double v = 0.0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v))
      fail(column, "is not a finite number: '" + std::string(t) + "'");
    return v;
  }

  std::optional<double> optional_number(std::size_t i, std::string_view column) const {
    if (fields_[i].empty()) return std::nullopt;
    return number(i, column);
  }

  std::size_t count(std::size_t i, std::string_view column) const {
    const std::string_view t = text(i, column);
    std::size_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
      fail(column, "is not a count: '" + std::string(t) + "'");
    return v;
  }

 private:
  std::vector<std::string_view> fields_;
  const std::filesystem::path& path_;
  std::size_t line_;
};

bool same(const std::optional<double>& x, const std::optional<double>& y) {
  return x.has_value() == y.has_value() && (!x || *x == *y);
}

}  // namespace

bool GridRow::same_result(const GridRow& o) const noexcept {
  return same_key(o) && same(pfa_ub, o.pfa_ub) && fingerprint == o.fingerprint &&
         same(trans_err_pct, o.trans_err_pct) && same(rot_err_deg_per_100m, o.rot_err_deg_per_100m) &&
         same(ate_m, o.ate_m) && same(ate_unaligned_m, o.ate_unaligned_m) && frames == o.frames &&
         degenerate == o.degenerate && detections_per_scan == o.detections_per_scan;
}

std::string format_grid_row(const GridRow& r) {
  std::string line;
  line.reserve(160);
  const auto add = [&](const std::string& field, bool last = false) {
    line += field;
    if (!last) line += ',';
  };
  add(number_text(r.a));
  add(number_text(r.b));
  add(optional_text(r.pfa_ub));
  add(r.sequence);
  add(r.fingerprint);
  add(optional_text(r.trans_err_pct));
  add(optional_text(r.rot_err_deg_per_100m));
  add(optional_text(r.ate_m));
  add(optional_text(r.ate_unaligned_m));
  add(std::to_string(r.frames));
  add(std::to_string(r.degenerate));
  add(number_text(r.detections_per_scan));
  add(number_text(r.hz));
  add(number_text(r.wall_s), true);
  return line;
}

GridRow parse_grid_row(std::string_view text, const std::filesystem::path& path,
                       std::size_t line) {
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);  // CRLF files
  auto fields = split(text);
  if (fields.size() != kColumns)
    throw IoError(path.string(), "line " + std::to_string(line) + ": " +
                                     std::to_string(fields.size()) + " columns, expected " +
                                     std::to_string(kColumns) + " (" +
                                     std::string(kGridCsvHeader) + ")");
  const FieldReader f(std::move(fields), path, line);
  GridRow r;
  r.a = f.number(0, "a");
  r.b = f.number(1, "b");
  r.pfa_ub = f.optional_number(2, "pfa_ub");
  r.sequence = std::string(f.text(3, "sequence"));
  r.fingerprint = std::string(f.text(4, "fingerprint"));
  r.trans_err_pct = f.optional_number(5, "trans_err_pct");
  r.rot_err_deg_per_100m = f.optional_number(6, "rot_err_deg_per_100m");
  r.ate_m = f.optional_number(7, "ate_m");
  r.ate_unaligned_m = f.optional_number(8, "ate_unaligned_m");
  r.frames = f.count(9, "frames");
  r.degenerate = f.count(10, "degenerate");
  r.detections_per_scan = f.number(11, "detections_per_scan");
  r.hz = f.number(12, "hz");
  r.wall_s = f.number(13, "wall_s");
  return r;
}

}  // namespace bfar::eval

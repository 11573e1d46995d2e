#include "bfar/io/npy.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "bfar/io/atomic_file.hpp"
#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;

// The array bytes are used as they are: '<f4' is the host's float only on a
// little-endian machine with IEEE-754 floats.
static_assert(std::endian::native == std::endian::little,
              "the .npy reader and writer assume a little-endian host");
static_assert(std::numeric_limits<float>::is_iec559 && sizeof(float) == 4,
              "the .npy reader and writer assume IEEE-754 binary32 floats");

constexpr std::string_view kMagic{"\x93NUMPY", 6};
constexpr std::size_t kVersionBytes = 2;
// numpy aligns the data to 64 bytes (so it can be memory-mapped for any
// dtype) and leaves room for the first axis to grow to 21 digits in place.
constexpr std::size_t kArrayAlign = 64;
constexpr std::size_t kGrowthAxisMaxDigits = 21;
constexpr const char* kExpectedDtypes = "expected uint8 ('|u1') or float32 ('<f4')";

[[noreturn]] void fail(const fs::path& path, std::string problem) {
  throw IoError(path.string(), std::move(problem));
}

// Python's repr of a tuple of ints: "()", "(6,)", "(2, 3)".
std::string shape_text(const std::vector<std::size_t>& shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(shape[i]);
  }
  if (shape.size() == 1) text += ",";
  return text + ")";
}

std::optional<std::size_t> checked_product(std::size_t a, std::size_t b) {
  if (a != 0 && b > std::numeric_limits<std::size_t>::max() / a) return std::nullopt;
  return a * b;
}

struct Header {
  std::string descr;  ///< the dtype string, or the raw text of a structured descr
  bool descr_is_string = false;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
};

// A parser for the one Python literal a .npy header holds: a dict with the
// keys 'descr', 'fortran_order' and 'shape'. It accepts what numpy itself
// accepts from real files: any key order, either quote, whitespace and
// trailing commas anywhere, and Python 2's 'L' suffix on integers.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, const fs::path& path) : text_(text), path_(path) {}

  Header parse() {
    Header header;
    bool seen_descr = false, seen_fortran = false, seen_shape = false;
    expect('{', "the header must start with '{'");
    while (true) {
      skip_space();
      if (consume('}')) break;
      const std::string key = parse_string("a quoted key");
      expect(':', "expected ':' after key '" + key + "'");
      if (key == "descr") {
        mark_seen(seen_descr, key);
        parse_descr(header);
      } else if (key == "fortran_order") {
        mark_seen(seen_fortran, key);
        header.fortran_order = parse_bool(key);
      } else if (key == "shape") {
        mark_seen(seen_shape, key);
        header.shape = parse_shape();
      } else {
        malformed("unexpected key '" + key + "'");
      }
      skip_space();
      if (consume(',')) continue;
      expect('}', "expected ',' or '}' after the value of '" + key + "'");
      break;
    }
    skip_space();
    if (pos_ != text_.size()) malformed("unexpected text after the closing '}'");
    if (!seen_descr) malformed("missing key 'descr'");
    if (!seen_fortran) malformed("missing key 'fortran_order'");
    if (!seen_shape) malformed("missing key 'shape'");
    return header;
  }

 private:
  [[noreturn]] void malformed(const std::string& what) const {
    fail(path_, "malformed header dict: " + what + " (at header offset " + std::to_string(pos_) +
                    ")");
  }

  void mark_seen(bool& seen, const std::string& key) const {
    if (seen) malformed("duplicate key '" + key + "'");
    seen = true;
  }

  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }

  void skip_space() {
    while (!at_end() && (peek() == ' ' || peek() == '\t' || peek() == '\n' || peek() == '\r'))
      ++pos_;
  }

  bool consume(char c) {
    if (at_end() || peek() != c) return false;
    ++pos_;
    return true;
  }

  void expect(char c, const std::string& message) {
    skip_space();
    if (!consume(c)) malformed(message);
  }

  bool consume_word(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  std::string parse_string(const char* what) {
    skip_space();
    const char quote = peek();
    if (quote != '\'' && quote != '"') malformed(std::string("expected ") + what);
    ++pos_;
    std::string value;
    while (!at_end() && peek() != quote) {
      if (peek() == '\\') ++pos_;  // an escaped character stands for itself
      if (!at_end()) value += text_[pos_++];
    }
    if (!consume(quote)) malformed("unterminated string");
    return value;
  }

  bool parse_bool(const std::string& key) {
    skip_space();
    if (consume_word("True")) return true;
    if (consume_word("False")) return false;
    malformed("'" + key + "' must be True or False");
  }

  // A structured or sub-array dtype is a list or tuple; keep its text so the
  // caller can say which dtype it refused.
  void parse_descr(Header& header) {
    skip_space();
    if (peek() == '\'' || peek() == '"') {
      header.descr = parse_string("a dtype string");
      header.descr_is_string = true;
      return;
    }
    if (peek() != '[' && peek() != '(') malformed("'descr' must be a string or a list");
    const std::size_t start = pos_;
    skip_bracketed();
    header.descr = std::string(text_.substr(start, pos_ - start));
  }

  void skip_bracketed() {
    int depth = 0;
    do {
      if (at_end()) malformed("unbalanced brackets in 'descr'");
      const char c = peek();
      if (c == '\'' || c == '"') {
        parse_string("a string");
        continue;
      }
      if (c == '[' || c == '(') ++depth;
      if (c == ']' || c == ')') --depth;
      ++pos_;
    } while (depth > 0);
  }

  std::vector<std::size_t> parse_shape() {
    expect('(', "'shape' must be a tuple");
    std::vector<std::size_t> shape;
    while (true) {
      skip_space();
      if (consume(')')) return shape;
      shape.push_back(parse_dimension());
      skip_space();
      if (consume(',')) continue;
      expect(')', "expected ',' or ')' in 'shape'");
      return shape;
    }
  }

  std::size_t parse_dimension() {
    const char* first = text_.data() + pos_;
    const char* last = text_.data() + text_.size();
    std::size_t value = 0;
    const auto [end, error] = std::from_chars(first, last, value);
    if (error == std::errc::result_out_of_range) malformed("a 'shape' dimension is too large");
    if (error != std::errc() || end == first)
      malformed("'shape' must hold non-negative integers");
    pos_ += static_cast<std::size_t>(end - first);
    if (peek() == 'L' || peek() == 'l') ++pos_;  // Python 2 long
    return value;
  }

  std::string_view text_;
  const fs::path& path_;
  std::size_t pos_ = 0;
};

std::optional<NpyDType> supported_dtype(std::string_view descr) {
  // One-byte types have no byte order: numpy writes '|', others may write '<'.
  if (descr == "|u1" || descr == "<u1" || descr == ">u1") return NpyDType::u8;
  if (descr == "<f4") return NpyDType::f32;
  return std::nullopt;
}

NpyDType check_dtype(const fs::path& path, const Header& header) {
  if (!header.descr_is_string)
    fail(path, "structured dtype " + header.descr + " is not supported: " + kExpectedDtypes);
  if (const auto dtype = supported_dtype(header.descr)) return *dtype;
  const std::string hint = header.descr == ">f4" ? " (big-endian)" : "";
  fail(path, "dtype '" + header.descr + "'" + hint + " is not supported: " + kExpectedDtypes);
}

void check_layout(const fs::path& path, const Header& header) {
  if (header.shape.size() != 2)
    fail(path, "has shape " + shape_text(header.shape) + " (" +
                   std::to_string(header.shape.size()) +
                   "-D): expected a 2-D array (azimuths, bins)");
  if (header.fortran_order)
    fail(path, "is in Fortran order (fortran_order: True): only C-order arrays are supported");
}

struct Prefix {
  std::size_t header_begin = 0;  ///< offset of the header dict
  std::size_t header_size = 0;
};

std::size_t read_le(std::span<const std::uint8_t> bytes) {
  std::size_t value = 0;
  for (std::size_t i = bytes.size(); i-- > 0;) value = (value << 8) | bytes[i];
  return value;
}

// Magic, version and header length, checked in the order they appear.
// Versions 2.0 and 3.0 only widen the length to 4 bytes (3.0 also allows UTF-8
// in the header, which matters only inside strings: the syntax is ASCII).
Prefix read_prefix(const fs::path& path, std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) fail(path, "file is empty");
  const std::size_t magic_seen = std::min(bytes.size(), kMagic.size());
  if (std::memcmp(bytes.data(), kMagic.data(), magic_seen) != 0)
    fail(path, "not a .npy file (bad magic: expected \"\\x93NUMPY\")");
  if (bytes.size() < kMagic.size() + kVersionBytes)
    fail(path, "truncated header: the file ends inside the magic string or version");
  const unsigned major = bytes[6], minor = bytes[7];
  if ((major < 1 || major > 3) || minor != 0)
    fail(path, "unsupported .npy format version " + std::to_string(major) + "." +
                   std::to_string(minor) + " (expected 1.0, 2.0 or 3.0)");
  Prefix prefix;
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  prefix.header_begin = kMagic.size() + kVersionBytes + length_bytes;
  if (bytes.size() < prefix.header_begin)
    fail(path, "truncated header: the file ends inside the header length");
  prefix.header_size = read_le(bytes.subspan(kMagic.size() + kVersionBytes, length_bytes));
  const std::size_t available = bytes.size() - prefix.header_begin;
  if (available < prefix.header_size)
    fail(path, "truncated header: the header length is " + std::to_string(prefix.header_size) +
                   " bytes but only " + std::to_string(available) + " follow");
  return prefix;
}

template <class T>
std::vector<T> copy_elements(std::span<const std::uint8_t> bytes) {
  std::vector<T> values(bytes.size() / sizeof(T));
  if (!bytes.empty()) std::memcpy(values.data(), bytes.data(), bytes.size());
  return values;
}

NpyArray parse_npy(const fs::path& path, std::span<const std::uint8_t> bytes) {
  const Prefix prefix = read_prefix(path, bytes);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()) + prefix.header_begin,
                              prefix.header_size);
  const Header header = HeaderParser(text, path).parse();
  NpyArray array;
  array.dtype = check_dtype(path, header);
  check_layout(path, header);
  array.rows = header.shape[0];
  array.cols = header.shape[1];

  const std::size_t item = array.dtype == NpyDType::u8 ? 1 : 4;
  const auto cells = checked_product(array.rows, array.cols);
  const auto needed = cells ? checked_product(*cells, item) : std::nullopt;
  if (!needed) fail(path, "shape " + shape_text(header.shape) + " is too large");
  const std::size_t data_begin = prefix.header_begin + prefix.header_size;
  const std::size_t present = bytes.size() - data_begin;
  const std::string needs = "shape " + shape_text(header.shape) + " of '" + header.descr +
                            "' needs " + std::to_string(*needed) + " data bytes";
  if (present < *needed)
    fail(path, "data is truncated: " + needs + ", the file has " + std::to_string(present));
  if (present > *needed)
    fail(path, "data is longer than the shape says: " + needs + ", the file has " +
                   std::to_string(present));

  const auto data = bytes.subspan(data_begin);
  if (array.dtype == NpyDType::u8)
    array.u8.assign(data.begin(), data.end());
  else
    array.f32 = copy_elements<float>(data);
  return array;
}

// numpy.lib.format's header: the dict with sorted keys, spaces so the first
// axis can grow to kGrowthAxisMaxDigits digits in place, then spaces and a
// '\n' up to the next multiple of kArrayAlign. Like numpy, an exactly aligned
// header still gets a full block of padding.
std::string npy_header(std::string_view descr, std::size_t rows, std::size_t cols) {
  std::string dict = "{'descr': '" + std::string(descr) + "', 'fortran_order': False, 'shape': (" +
                     std::to_string(rows) + ", " + std::to_string(cols) + "), }";
  const std::size_t row_digits = std::to_string(rows).size();
  dict.append(kGrowthAxisMaxDigits - std::min(row_digits, kGrowthAxisMaxDigits), ' ');
  constexpr std::size_t kPrefixV1 = kMagic.size() + kVersionBytes + 2;
  const std::size_t with_newline = dict.size() + 1;
  const std::size_t padding = kArrayAlign - (kPrefixV1 + with_newline) % kArrayAlign;
  const std::size_t header_size = with_newline + padding;  // < 65536 for any 2-D shape

  std::string header(kMagic);
  header += '\x01';
  header += '\x00';
  header += static_cast<char>(header_size & 0xFFu);
  header += static_cast<char>((header_size >> 8) & 0xFFu);
  header += dict;
  header.append(padding, ' ');
  header += '\n';
  return header;
}

template <class T>
void write_npy_array(const fs::path& path, const T* data, std::size_t rows, std::size_t cols,
                     std::string_view descr) {
  const auto cells = checked_product(rows, cols);
  if (!cells || !checked_product(*cells, sizeof(T)))
    throw InputError("write_npy: a " + std::to_string(rows) + " x " + std::to_string(cols) +
                     " array is too large");
  if (data == nullptr && *cells != 0)
    throw InputError("write_npy: data is null for a " + std::to_string(rows) + " x " +
                     std::to_string(cols) + " array");
  const std::string header = npy_header(descr, rows, cols);
  write_bytes_atomically(path, {std::as_bytes(std::span(header.data(), header.size())),
                                std::as_bytes(std::span(data, *cells))});
}

std::string float_text(float value) {
  if (std::isnan(value)) return "nan";
  return value > 0 ? "inf" : "-inf";
}

void check_finite_cells(const fs::path& path, const NpyArray& array) {
  for (std::size_t r = 0; r < array.rows; ++r)
    for (std::size_t c = 0; c < array.cols; ++c) {
      const float value = array.f32[r * array.cols + c];
      if (!std::isfinite(value))
        fail(path, "float32 value " + float_text(value) + " at row " + std::to_string(r) +
                       ", column " + std::to_string(c) + ": scan values must be finite");
    }
}

template <class T>
Scan<T> scan_from_rows(std::vector<T> data, std::size_t rows, std::size_t cols,
                       double resolution_m) {
  // zeros(rows, 0) builds the per-azimuth metadata without allocating a data
  // block that would be overwritten at once.
  Scan<T> scan = Scan<T>::zeros(rows, 0, resolution_m);
  scan.bins = cols;
  scan.data = std::move(data);
  return scan;
}

void check_resolution(double resolution_m) {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m))
    throw ConfigError("resolution_m", number_text(resolution_m), "must be positive and finite");
}

}  // namespace

NpyArray read_npy(const fs::path& path) { return parse_npy(path, read_file_bytes(path)); }

NpyArray decode_npy(std::span<const std::uint8_t> bytes, const std::string& name) {
  return parse_npy(name, bytes);
}

AnyScan read_npy_scan(const fs::path& path, double resolution_m) {
  check_resolution(resolution_m);
  return decode_npy_scan(read_file_bytes(path), path.string(), resolution_m);
}

AnyScan decode_npy_scan(std::span<const std::uint8_t> bytes, const std::string& name,
                        double resolution_m) {
  check_resolution(resolution_m);
  const fs::path path(name);
  NpyArray array = parse_npy(path, bytes);
  if (array.rows == 0 || array.cols == 0)
    fail(path, "has shape " + shape_text({array.rows, array.cols}) +
                   ": a scan needs at least one azimuth (row) and one bin (column)");
  if (array.dtype == NpyDType::u8)
    return scan_from_rows(std::move(array.u8), array.rows, array.cols, resolution_m);
  check_finite_cells(path, array);
  return scan_from_rows(std::move(array.f32), array.rows, array.cols, resolution_m);
}

void write_npy(const fs::path& path, const std::uint8_t* data, std::size_t rows,
               std::size_t cols) {
  write_npy_array(path, data, rows, cols, "|u1");
}

void write_npy(const fs::path& path, const float* data, std::size_t rows, std::size_t cols) {
  write_npy_array(path, data, rows, cols, "<f4");
}

}  // namespace bfar::io

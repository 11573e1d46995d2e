// ScanRenderer: the noise floor of a scan and the final speckle and log
// compression (scan_renderer.hpp, steps 3 and 6).
#include <algorithm>
#include <cmath>

#include "bfar/core/vector_loops.hpp"
#include "bfar/sim/random.hpp"
#include "bfar/sim/scan_renderer.hpp"

namespace bfar::sim {
namespace {


/// 20 log10(2): counts per octave of power (v = 20 log10 P).
constexpr float kCountsPerLog2 = 6.02059991f;

}  // namespace

void ScanRenderer::draw_floor(std::uint64_t seed) {
  const RadarConfig& c = radar_->config();
  const std::vector<float>& floor = radar_->floor_profile();
  const std::vector<float>& gain = radar_->azimuth_gain();
  Xoshiro256pp rng(stream_seed(seed, 0x0f100eULL));
  // An interference burst: a few consecutive azimuths with a raised floor
  // (another radar's chirps), as real Navtech scans show now and then.
  std::size_t burst_start = azimuths_, burst_rows = 0;
  double burst_gain = 1.0;
  stats_.interference = rng.bernoulli(c.interference_probability);
  if (stats_.interference) {
    burst_start = static_cast<std::size_t>(rng.integer(0, static_cast<int>(azimuths_) - 1));
    burst_rows = static_cast<std::size_t>(rng.integer(1, 4));
    burst_gain = db_to_linear(c.interference_db + rng.uniform(-3.0, 3.0));
  }
  for (std::size_t j = 0; j < azimuths_; ++j) {
    double g = gain[j] * db_to_linear(c.floor_row_jitter_db * rng.normal());
    if ((j + azimuths_ - burst_start) % azimuths_ < burst_rows) g *= burst_gain;
    const auto gf = static_cast<float>(g);
    float* row = &mu_[j * bins_];
    for (std::size_t i = 0; i < bins_; ++i) row[i] = floor[i] * gf;
    row_peak_[j] = 0.0f;
    row_peak_bin_[j] = 0.0f;
  }
}

// --- 6. texture, speckle and the sensor's quantization ---------------------------

namespace {

// Gamma(k, 1/k) by Marsaglia and Tsang (k >= 1), mean 1.
double gamma_unit_mean(Xoshiro256pp& rng, double k) {
  const double d = k - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    double x = rng.normal(), v = 1.0 + c * x;
    if (v <= 0.0) continue;
    v = v * v * v;
    const double u = rng.uniform();
    if (std::log(u) < 0.5 * x * x + d - d * v + d * std::log(v)) return d * v / k;
  }
}

}  // namespace

// Adds one row's texture in counts (radar_model.hpp): 20 log10 of the gamma
// knots, linear between them.
void ScanRenderer::add_texture(Xoshiro256pp& rng, float* counts) {
  const RadarConfig& c = radar_->config();
  if (c.texture_shape <= 0.0) return;
  const std::size_t step = c.texture_bins;
  double left = kCountsPerLog2 * std::log2(gamma_unit_mean(rng, c.texture_shape));
  for (std::size_t i0 = 0; i0 < bins_; i0 += step) {
    const double right = kCountsPerLog2 * std::log2(gamma_unit_mean(rng, c.texture_shape));
    const std::size_t i1 = std::min(bins_, i0 + step);
    for (std::size_t i = i0; i < i1; ++i)
      counts[i] += static_cast<float>(left + (right - left) * static_cast<double>(i - i0) /
                                                 static_cast<double>(step));
    left = right;
  }
}

// Range-correlated speckle of one row in counts, 20 log10 |z|^2 with z the
// white field (uniform draws, near-Gaussian once filtered) convolved with
// the radar's speckle kernel (radar_model.hpp), E|z|^2 = 1.
BFAR_VECTOR_LOOPS void ScanRenderer::correlated_speckle(Xoshiro256pp& rng, float* speckle) {
  const std::vector<float>& h = radar_->speckle_kernel();
  const std::size_t taps = h.size(), n = bins_ + taps;
  float* re = field_re_.data();
  float* im = field_im_.data();
  constexpr float kUnit = 1.0f / 2147483648.0f;  // 2^-31: int32 to [-1, 1)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t r = rng.next();
    re[i] = static_cast<float>(static_cast<std::int32_t>(r & 0xffffffffu)) * kUnit;
    im[i] = static_cast<float>(static_cast<std::int32_t>(r >> 32)) * kUnit;
  }
  // Each output sums its taps in order, one rounding per multiply and add,
  // as a loop per output would; tap by tap over the whole row, so that the
  // loops vectorise across outputs (a loop per output waits on one
  // accumulator's additions; the bytes are the same either way). The real
  // part accumulates in `speckle` itself, which the last loop overwrites.
  float* zr = speckle;
  float* zi = sum_im_.data();
  std::fill(zr, zr + bins_, 0.0f);
  std::fill(zi, zi + bins_, 0.0f);
  for (std::size_t t = 0; t < taps; ++t) {
    const float w = h[t];
    const float* r = re + t;
    const float* m = im + t;
    for (std::size_t i = 0; i < bins_; ++i) {
      zr[i] += w * r[i];
      zi[i] += w * m[i];
    }
  }
  for (std::size_t i = 0; i < bins_; ++i)
    speckle[i] = kCountsPerLog2 * fast_log2(std::max(zr[i] * zr[i] + zi[i] * zi[i], 1e-30f));
}

// Independent exponential speckle of one row (speckle_correlation_bins 0),
// added to `counts` and reported into `v`: table quantiles, the divergent
// top buckets redrawn exactly.
void ScanRenderer::independent_speckle(Xoshiro256pp& rng, const float* counts, std::uint8_t* v) {
  const float* quantile = radar_->speckle_counts().data();
  constexpr std::size_t kTail = RadarModel::kSpeckleTable - RadarModel::kSpeckleTail;
  const std::size_t n = bins_;
  std::uint16_t* idx = index_.data();
  // Four 12-bit bucket indices per draw (the top bits of each 16-bit lane).
  for (std::size_t i = 0; i < n; i += 4) {
    const std::uint64_t r = rng.next();
    idx[i] = static_cast<std::uint16_t>((r >> 4) & 0xfffu);
    idx[i + 1] = static_cast<std::uint16_t>((r >> 20) & 0xfffu);
    idx[i + 2] = static_cast<std::uint16_t>((r >> 36) & 0xfffu);
    idx[i + 3] = static_cast<std::uint16_t>((r >> 52) & 0xfffu);
  }
  std::uint32_t* tails = tails_.data();
  std::size_t n_tails = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t k = idx[i];
    v[i] = radar_->reported_count(counts[i] + quantile[k]);
    tails[n_tails] = static_cast<std::uint32_t>(i);  // branch-free list of tail cells
    n_tails += k >= kTail ? 1 : 0;
  }
  for (std::size_t t = 0; t < n_tails; ++t) {
    const std::size_t i = tails[t];
    v[i] = radar_->reported_count(counts[i] +
                                  RadarModel::exact_speckle_counts(idx[i], rng.next()));
  }
}

void ScanRenderer::sample(std::uint64_t seed, ScanU8& out) {
  const bool correlated = !radar_->speckle_kernel().empty();
  const auto clip_level = static_cast<float>(0.25 * saturation_);  // within 6 dB of clipping
  const std::size_t n = bins_;
  Xoshiro256pp rng(stream_seed(seed, 0x5bec1eULL));
  Xoshiro256pp texture_rng(stream_seed(seed, 0x7e4u));
  float* counts = counts_.data();
  float* speckle = speckle_.data();
  for (std::size_t j = 0; j < azimuths_; ++j) {
    const float* m = &mu_[j * n];
    std::uint8_t* v = out.row(j);
    // Mean power in counts (vectorized), textured, then speckled.
    for (std::size_t i = 0; i < n; ++i) counts[i] = kCountsPerLog2 * fast_log2(m[i]);
    add_texture(texture_rng, counts);
    if (correlated) {
      correlated_speckle(rng, speckle);
      for (std::size_t i = 0; i < n; ++i) v[i] = radar_->reported_count(counts[i] + speckle[i]);
    } else {
      independent_speckle(rng, counts, v);
    }
    if (clipped_[j] != 0)
      for (std::size_t i = 0; i < n; ++i)
        if (m[i] >= clip_level) v[i] = 255;
  }
}

}  // namespace bfar::sim

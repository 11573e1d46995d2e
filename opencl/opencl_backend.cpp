// The OpenCL kernel: packs a batch of scans into device buffers, one launch
// over all their rows, the mask back to the host, points from the mask.
#include "bfar/opencl/opencl_backend.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstring>

#include "bfar/core/domain.hpp"
#include "bfar/core/reference_rows.hpp"
#include "bfar/detector/registry.hpp"
#include "bfar/opencl/cl_buffer.hpp"
#include "bfar/opencl/cl_runtime.hpp"
#include "bfar/opencl/cl_tables.hpp"

namespace bfar::opencl {
namespace {

double event_ms(cl_event e) {
  cl_ulong start = 0, end = 0;
  if (clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_START, sizeof start, &start, nullptr) !=
          CL_SUCCESS ||
      clGetEventProfilingInfo(e, CL_PROFILING_COMMAND_END, sizeof end, &end, nullptr) != CL_SUCCESS)
    return 0.0;
  return static_cast<double>(end - start) * 1e-6;
}

// A batch goes in up to this many chunks of contiguous scans (see batch()):
// more chunks overlap more of the host's packing and point extraction with
// the device's work, at one launch and two maps each.
constexpr std::size_t kChunks = 16;

enum class Stage { upload, kernel, download };

// Events of one batch, tagged by stage; released however the call ends.
class Events {
 public:
  ~Events() {
    for (std::size_t i = 0; i < count_; ++i)
      if (events_[i] != nullptr) clReleaseEvent(events_[i]);
  }
  cl_event* add(Stage stage) {
    events_[count_] = nullptr;
    stages_[count_] = stage;
    return &events_[count_++];
  }
  /// Adds each completed event's device time to `p`.
  void account(Profile& p) const {
    for (std::size_t i = 0; i < count_; ++i) {
      if (events_[i] == nullptr) continue;
      const double ms = event_ms(events_[i]);
      (stages_[i] == Stage::upload ? p.upload_ms
       : stages_[i] == Stage::kernel ? p.kernel_ms : p.download_ms) += ms;
    }
  }
  // The two row tables, and per chunk up to two input unmaps, a launch and a mask map.
  static constexpr std::size_t kMax = 2 + 4 * kChunks;

 private:
  std::array<cl_event, kMax> events_{};
  std::array<Stage, kMax> stages_{};
  std::size_t count_ = 0;
};

template <class T>
void set_arg(cl_kernel k, cl_uint index, const T& value) {
  check(clSetKernelArg(k, index, sizeof(T), &value), "clSetKernelArg");
}

class ClKernel final : public OpenClKernel {
 public:
  ClKernel(const DetectorConfig& config, bool allow_fp64)
      : c_(config), rt_(runtime()), fp64_(rt_.fp64 && allow_fp64), tables_(build_u8_tables(config)) {
    try {
      create();
    } catch (...) {
      release();  // the destructor does not run for a half-built kernel
      throw;
    }
  }
  ~ClKernel() override { release(); }
  ClKernel(const ClKernel&) = delete;
  ClKernel& operator=(const ClKernel&) = delete;

  void run(const ScanViewU8& scan, const OutputRequest& request, Detections& out) override {
    run_batch(std::span<const ScanViewU8>(&scan, 1), request, std::span<Detections>(&out, 1));
  }
  void run(const ScanViewF32& scan, const OutputRequest& request, Detections& out) override {
    run_batch(std::span<const ScanViewF32>(&scan, 1), request, std::span<Detections>(&out, 1));
  }
  void run_batch(std::span<const ScanViewU8> scans, const OutputRequest& request,
                 std::span<Detections> outs) override {
    batch(scans, request, outs);
  }
  void run_batch(std::span<const ScanViewF32> scans, const OutputRequest& request,
                 std::span<Detections> outs) override {
    if (!fp64_) {
      // No double precision on this device: the host reference keeps results exact.
      for (std::size_t i = 0; i < scans.size(); ++i) scalar_->run(scans[i], request, outs[i]);
      return;
    }
    batch(scans, request, outs);
  }

  const Profile& last_profile() const noexcept override { return profile_; }
  std::string device_name() const override { return rt_.device.name; }
  bool float_on_device() const noexcept override { return fp64_; }

 private:
  void create() {
    cl_int status = CL_SUCCESS;
    queue_ = clCreateCommandQueue(rt_.context, rt_.device.id, CL_QUEUE_PROFILING_ENABLE, &status);
    check(status, "clCreateCommandQueue");
    const cl_program p = program(fp64_);
    k_u8_ = clCreateKernel(p, "detect_u8", &status);
    check(status, "clCreateKernel(detect_u8)");
    if (tables_.mode == U8Mode::os) {
      k_os_u8_ = clCreateKernel(p, "os_u8_tiles", &status);
      check(status, "clCreateKernel(os_u8_tiles)");
    }
    if (tables_.mode == U8Mode::tm) {
      k_tm_u8_ = clCreateKernel(p, "tm_u8_tiles", &status);
      check(status, "clCreateKernel(tm_u8_tiles)");
    }
    if (fp64_) {
      k_f64_ = clCreateKernel(p, "detect_f64", &status);
      check(status, "clCreateKernel(detect_f64)");
      if (f64_tiles()) {
        k_f64_tiles_ = clCreateKernel(p, "detect_f64_tiles", &status);
        check(status, "clCreateKernel(detect_f64_tiles)");
      }
    }
    // The tables never change for this config: uploaded once.
    const DomainTable& t = domain_table(c_.domain);
    upload_once(fixed_, t.fixed.data(), sizeof t.fixed);
    upload_once(limit_, tables_.limit.data(), tables_.limit.size() * sizeof(std::uint64_t));
    upload_once(q_, tables_.q.data(), tables_.q.size() * sizeof(std::int32_t));
    upload_once(per_n_, tables_.per_n.data(), tables_.per_n.size() * sizeof(std::int32_t));
    if (tables_.mode == U8Mode::os) os_levels();
    scalar_ = scalar_backend().make_kernel(c_);
    // The vector interior of detect_u8 needs: double on the device, v(x) = x
    // (raw domain), and CA's 2*train cells of 255 below 2^16, so that window
    // sums are exact as differences of a uint16 prefix.
    const bool window_estimator = c_.estimator == EstimatorKind::ca ||
                                  c_.estimator == EstimatorKind::go ||
                                  c_.estimator == EstimatorKind::so;
    vector_test_ = fp64_ && tables_.mode == U8Mode::limit && window_estimator &&
                   c_.domain == Domain::raw && 2 * 255 * static_cast<long>(c_.train) < 65536;
    const int cells = c_.estimator == EstimatorKind::ca ? 2 * c_.train : c_.train;
    inv_cells_ = reference::mean_factor(t, static_cast<std::size_t>(std::max(cells, 1)));
    cl_ulong local_bytes = 0;
    if (clGetDeviceInfo(rt_.device.id, CL_DEVICE_LOCAL_MEM_SIZE, sizeof local_bytes, &local_bytes,
                        nullptr) == CL_SUCCESS)
      local_mem_bytes_ = static_cast<std::size_t>(local_bytes) / 2;  // headroom for the runtime
  }

  // OS levels for os_vector: level8[x] = max(q[x], 0) and never_max, the
  // largest x with q[x] = -1 (-1 if none). The vector masks x <= never_max,
  // which is exact when q = -1 on a prefix of x only (q is nondecreasing in
  // x); otherwise the cells go through os_cell.
  void os_levels() {
    std::array<std::uint8_t, 256> level8{};
    never_max_ = -1;
    for (int x = 0; x < 256; ++x) {
      const std::int32_t q = tables_.q[static_cast<std::size_t>(x)];
      level8[static_cast<std::size_t>(x)] = static_cast<std::uint8_t>(std::max(q, 0));
      if (q < 0) never_max_ = x;
    }
    os_levels_ok_ = true;
    for (int x = 0; x <= never_max_; ++x)
      os_levels_ok_ = os_levels_ok_ && tables_.q[static_cast<std::size_t>(x)] < 0;
    upload_once(level8_, level8.data(), level8.size());
  }

  // detect_f64_tiles takes the estimators whose full windows it vectorizes.
  bool f64_tiles() const {
    return (c_.detector == DetectorKind::bfar || c_.detector == DetectorKind::cfar) &&
           c_.estimator != EstimatorKind::tm;
  }

  void release() noexcept {
    for (cl_kernel k : {k_u8_, k_os_u8_, k_tm_u8_, k_f64_, k_f64_tiles_})
      if (k != nullptr) clReleaseKernel(k);
    if (queue_ != nullptr) clReleaseCommandQueue(queue_);
    k_u8_ = k_os_u8_ = k_tm_u8_ = k_f64_ = k_f64_tiles_ = nullptr;
    queue_ = nullptr;
  }

  void upload_once(DeviceBuffer& buffer, const void* data, std::size_t bytes) {
    const cl_mem m = buffer.ensure(rt_.context, bytes, CL_MEM_READ_ONLY);
    if (bytes > 0)
      check(clEnqueueWriteBuffer(queue_, m, CL_TRUE, 0, bytes, data, 0, nullptr, nullptr),
            "clEnqueueWriteBuffer(tables)");
  }

  // Host staging of one batch: rows packed without stride; row r starts at
  // element row_off_[r] of the input and of the mask.
  template <class T>
  std::size_t stage(std::span<const ScanView<T>> scans) {
    row_off_.clear();
    row_info_.clear();
    max_bins_ = 0;
    scan_cell_.resize(scans.size() + 1);
    scan_row_.resize(scans.size() + 1);
    std::size_t cells = 0;
    for (std::size_t s = 0; s < scans.size(); ++s) {
      scan_cell_[s] = cells;
      scan_row_[s] = row_off_.size();
      const auto& v = scans[s];
      const auto [g0, g1] = reference::gate_bins(v, c_);
      for (std::size_t a = 0; a < v.azimuths; ++a) {
        row_off_.push_back(static_cast<cl_ulong>(cells + a * v.bins));
        cl_uint4 info;
        info.s[0] = static_cast<cl_uint>(v.bins);
        info.s[1] = static_cast<cl_uint>(g0);
        info.s[2] = static_cast<cl_uint>(g1);
        info.s[3] = v.is_valid(a) ? 1u : 0u;
        row_info_.push_back(info);
      }
      cells += v.azimuths * v.bins;
      if (v.azimuths > 0) max_bins_ = std::max(max_bins_, v.bins);
    }
    scan_cell_[scans.size()] = cells;
    scan_row_[scans.size()] = row_off_.size();
    return cells;
  }

  // Scan s into its chunk's mapped input, at `cell` cells from the chunk start.
  void pack(std::span<const ScanViewU8> scans, std::size_t s, void* in, void*, std::size_t cell) {
    const auto& v = scans[s];
    auto* dst = static_cast<std::uint8_t*>(in) + cell;
    for (std::size_t a = 0; a < v.azimuths; ++a)
      if (v.is_valid(a) && v.bins > 0) std::memcpy(dst + a * v.bins, v.row(a), v.bins);
  }
  void pack(std::span<const ScanViewF32> scans, std::size_t s, void* in, void* in_f32,
            std::size_t cell) {
    const auto& v = scans[s];
    for (std::size_t a = 0; a < v.azimuths; ++a) {
      if (!v.is_valid(a)) continue;
      const float* x = v.row(a);
      double* mapped = static_cast<double*>(in) + cell + a * v.bins;
      for (std::size_t i = 0; i < v.bins; ++i) mapped[i] = to_domain(x[i], c_.domain);
      if (in_f32 != nullptr && v.bins > 0)
        std::memcpy(static_cast<float*>(in_f32) + cell + a * v.bins, x, v.bins * sizeof(float));
    }
  }

  // Input buffers of this element type, and the kernel's arguments.
  std::size_t element_bytes(const ScanViewU8*) const { return 1; }
  std::size_t element_bytes(const ScanViewF32*) const { return sizeof(double); }
  // The buffers of one chunk: input (and the stored float32 of k-strongest) and mask.
  void set_chunk(const ScanViewU8*, cl_kernel k, cl_mem in, cl_mem, cl_mem mask) {
    set_arg(k, 0, in);
    set_arg(k, 1, mask);
  }
  void set_chunk(const ScanViewF32*, cl_kernel k, cl_mem in, cl_mem stored, cl_mem mask) {
    set_arg(k, 0, in);
    set_arg(k, 1, stored != nullptr ? stored : in);
    set_arg(k, 2, mask);
  }

  cl_kernel set_args(const ScanViewU8*, cl_mem off, cl_mem info) {
    if (k_os_u8_ != nullptr) {
      cl_kernel k = k_os_u8_;
      set_arg(k, 2, off);
      set_arg(k, 3, info);
      set_arg(k, 5, q_.get());
      set_arg(k, 6, per_n_.get());
      set_window(k, 7);
      // os_vector counts a window in uchar lanes, and masks q = -1 by never_max.
      set_arg(k, 10, static_cast<cl_int>(2 * c_.train <= 255 && os_levels_ok_ ? 1 : 0));
      set_arg(k, 11, level8_.get());
      set_arg(k, 12, static_cast<cl_int>(never_max_));
      return k;
    }
    if (k_tm_u8_ != nullptr) {
      cl_kernel k = k_tm_u8_;
      set_arg(k, 2, off);
      set_arg(k, 3, info);
      set_arg(k, 5, fixed_.get());
      set_arg(k, 6, limit_.get());
      set_arg(k, 7, per_n_.get());
      set_window(k, 8);
      // Raw domain (fixed[x] == x): uint lanes, which 2*train cells of 255 fit.
      static_assert(2LL * kMaxTrainPerSide * 255 < (1LL << 32));
      set_arg(k, 11, static_cast<cl_int>(c_.domain == Domain::raw ? 1 : 0));
      return k;
    }
    cl_kernel k = k_u8_;
    const cl_mem fixed = fixed_.get(), limit = limit_.get(), q = q_.get(), per_n = per_n_.get();
    set_arg(k, 2, off);
    set_arg(k, 3, info);
    set_arg(k, 5, fixed);
    set_arg(k, 6, limit);
    set_arg(k, 7, q);
    set_arg(k, 8, per_n);
    set_arg(k, 9, static_cast<cl_int>(tables_.mode));
    set_arg(k, 10, static_cast<cl_int>(c_.estimator));
    set_window(k, 11);
    set_arg(k, 14, static_cast<cl_int>(tables_.level));
    set_arg(k, 15, static_cast<cl_uint>(c_.k));
    // Raw domain: fixed[x] == x, and 2*train cells of 255 fit in 32 bits.
    set_arg(k, 16, static_cast<cl_int>(c_.domain == Domain::raw ? 1 : 0));
    // The vectorized interior (detect_u8.cl): a per-row prefix sum mod 2^16
    // in local memory, then the reference test in double.
    const std::size_t prefix_bytes = (max_bins_ + 1) * sizeof(cl_ushort);
    const bool vector_test = vector_test_ && prefix_bytes <= local_mem_bytes_;
    check(clSetKernelArg(k, 17, vector_test ? prefix_bytes : sizeof(cl_ushort), nullptr),
          "clSetKernelArg(prefix)");
    set_arg(k, 18, static_cast<cl_int>(vector_test ? 1 : 0));
    set_arg(k, 19, bits(inv_cells_));
    set_arg(k, 20, bits(c_.scale));
    set_arg(k, 21, bits(c_.detector == DetectorKind::cfar ? 0.0 : c_.offset));
    return k;
  }
  cl_kernel set_args(const ScanViewF32*, cl_mem off, cl_mem info) {
    const cl_mem per_n = per_n_.get();
    if (k_f64_tiles_ != nullptr) {
      cl_kernel k = k_f64_tiles_;
      set_arg(k, 3, off);
      set_arg(k, 4, info);
      set_arg(k, 6, per_n);
      set_arg(k, 7, static_cast<cl_int>(c_.detector));
      set_arg(k, 8, static_cast<cl_int>(c_.estimator));
      set_window(k, 9);
      set_arg(k, 12, static_cast<cl_double>(c_.scale));
      set_arg(k, 13, static_cast<cl_double>(c_.offset));
      return k;
    }
    cl_kernel k = k_f64_;
    const bool kstrongest = c_.detector == DetectorKind::kstrongest;
    // TM sorts each window in a per-row scratch of 2*train doubles.
    const std::size_t rows = std::max<std::size_t>(row_off_.size(), 1);
    const std::size_t scratch_bytes = c_.uses_estimator() && c_.estimator == EstimatorKind::tm
                                          ? rows * 2 * static_cast<std::size_t>(c_.train) * 8
                                          : 1;
    const cl_mem scratch = scratch_.ensure(rt_.context, scratch_bytes, CL_MEM_READ_WRITE);
    // F64_MODE_* of detect_f64.cl.
    enum F64Mode : cl_int { estimate = 0, fixed = 1, kstrongest_mode = 2 };
    const F64Mode mode = kstrongest                               ? kstrongest_mode
                         : c_.detector == DetectorKind::fixed ? fixed
                                                              : estimate;
    set_arg(k, 3, off);
    set_arg(k, 4, info);
    set_arg(k, 6, per_n);
    set_arg(k, 7, scratch);
    set_arg(k, 8, static_cast<cl_int>(mode));
    set_arg(k, 9, static_cast<cl_int>(c_.detector));
    set_arg(k, 10, static_cast<cl_int>(c_.estimator));
    set_window(k, 11);
    set_arg(k, 14, static_cast<cl_double>(c_.scale));
    set_arg(k, 15, static_cast<cl_double>(c_.offset));
    set_arg(k, 16, static_cast<cl_double>(c_.z_min));
    set_arg(k, 17, static_cast<cl_uint>(c_.k));
    return k;
  }
  // The window's train, guard and min_cells, at arguments index .. index + 2 of every kernel.
  void set_window(cl_kernel k, cl_uint index) const {
    set_arg(k, index, static_cast<cl_uint>(c_.train));
    set_arg(k, index + 1, static_cast<cl_uint>(c_.guard));
    set_arg(k, index + 2, static_cast<cl_uint>(c_.resolved_min_train_cells()));
  }
  static cl_ulong bits(double v) {
    cl_ulong out;
    std::memcpy(&out, &v, sizeof out);
    return out;
  }
  static constexpr cl_uint kRowsArg(const ScanViewU8*) { return 4; }
  static constexpr cl_uint kRowsArg(const ScanViewF32*) { return 5; }

  // One batch: the scans split into up to kChunks chunks of contiguous
  // scans, each with its own input and mask buffers, processed by one launch
  // each on the in-order queue. The buffers are allocated host-visible and
  // mapped rather than copied: on a CPU device (PoCL) mapping is free, where
  // clEnqueueWrite/ReadBuffer would copy every cell once more. The host packs
  // chunk c+1 into its mapped input while the device runs chunk c, and
  // extracts the points of chunk c from its mapped mask while the device runs
  // the chunks after it. Chunks use separate buffers because a buffer must
  // not be mapped while a kernel uses it.
  template <class T>
  void batch(std::span<const ScanView<T>> scans, const OutputRequest& request,
             std::span<Detections> outs) {
    const auto start = std::chrono::steady_clock::now();
    const ScanView<T>* tag = nullptr;
    stage(scans);
    const std::size_t rows = row_off_.size();
    const std::size_t eb = element_bytes(tag);
    const bool kstrongest_f32 = eb == sizeof(double) && c_.detector == DetectorKind::kstrongest;
    // Chunks: contiguous scans of about equal rows. Row offsets are relative
    // to their chunk's buffers.
    const std::size_t chunks = std::min<std::size_t>(scans.size(), kChunks);
    std::array<std::size_t, kChunks + 1> first{};
    for (std::size_t c = 0; c <= chunks; ++c) first[c] = chunks == 0 ? 0 : scans.size() * c / chunks;
    for (std::size_t c = 0; c < chunks; ++c)
      for (std::size_t r = scan_row_[first[c]]; r < scan_row_[first[c + 1]]; ++r)
        row_off_[r] -= scan_cell_[first[c]];
    const cl_mem off = off_.ensure(rt_.context, rows * sizeof(cl_ulong), CL_MEM_READ_ONLY);
    const cl_mem info = info_.ensure(rt_.context, rows * sizeof(cl_uint4), CL_MEM_READ_ONLY);
    const cl_kernel k = set_args(tag, off, info);

    Events events;
    profile_ = Profile{};
    if (rows > 0) {
      check(clEnqueueWriteBuffer(queue_, off, CL_FALSE, 0, rows * sizeof(cl_ulong),
                                 row_off_.data(), 0, nullptr, events.add(Stage::upload)),
            "clEnqueueWriteBuffer(rows)");
      check(clEnqueueWriteBuffer(queue_, info, CL_FALSE, 0, rows * sizeof(cl_uint4),
                                 row_info_.data(), 0, nullptr, events.add(Stage::upload)),
            "clEnqueueWriteBuffer(rows)");
    }
    // Every chunk's input is mapped now, while nothing uses it: a blocking
    // map later would wait for the kernels queued before it.
    constexpr cl_map_flags kWrite = CL_MAP_WRITE_INVALIDATE_REGION;
    std::array<void*, kChunks> in_map{}, f32_map{}, mask_map{};
    std::array<cl_event*, kChunks> reads{};
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t n = scan_cell_[first[c + 1]] - scan_cell_[first[c]];
      if (n == 0) continue;
      Chunk& ch = chunk_[c];
      ch.in.ensure(rt_.context, n * eb, CL_MEM_READ_ONLY | CL_MEM_ALLOC_HOST_PTR);
      ch.mask.ensure(rt_.context, n, CL_MEM_WRITE_ONLY | CL_MEM_ALLOC_HOST_PTR);
      in_map[c] = map(ch.in.get(), kWrite, n * eb, CL_TRUE, nullptr);
      if (kstrongest_f32) {
        ch.in_f32.ensure(rt_.context, n * sizeof(float), CL_MEM_READ_ONLY | CL_MEM_ALLOC_HOST_PTR);
        f32_map[c] = map(ch.in_f32.get(), kWrite, n * sizeof(float), CL_TRUE, nullptr);
      }
    }
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t cell0 = scan_cell_[first[c]], cell1 = scan_cell_[first[c + 1]];
      const std::size_t row0 = scan_row_[first[c]], row1 = scan_row_[first[c + 1]];
      if (cell1 == cell0) continue;
      Chunk& ch = chunk_[c];
      for (std::size_t s = first[c]; s < first[c + 1]; ++s)
        pack(scans, s, in_map[c], f32_map[c], scan_cell_[s] - cell0);
      check(clEnqueueUnmapMemObject(queue_, ch.in.get(), in_map[c], 0, nullptr,
                                    events.add(Stage::upload)),
            "clEnqueueUnmapMemObject(scans)");
      if (kstrongest_f32)
        check(clEnqueueUnmapMemObject(queue_, ch.in_f32.get(), f32_map[c], 0, nullptr,
                                      events.add(Stage::upload)),
              "clEnqueueUnmapMemObject(scans)");
      if (row1 == row0) continue;
      set_chunk(tag, k, ch.in.get(), kstrongest_f32 ? ch.in_f32.get() : nullptr, ch.mask.get());
      set_arg(k, kRowsArg(tag), static_cast<cl_uint>(row1));
      launch(k, row0, row1, events.add(Stage::kernel));
      reads[c] = events.add(Stage::download);
      mask_map[c] = map(ch.mask.get(), CL_MAP_READ, cell1 - cell0, CL_FALSE, reads[c]);
      check(clFlush(queue_), "clFlush");
    }
    // Maps on the host while the device works (see the file comment of the header).
    const bool maps = request.threshold || request.noise;
    for (std::size_t c = 0; c < chunks; ++c) {
      // A chunk without rows or cells has no mask; its scans have no cells.
      if (reads[c] != nullptr) check(clWaitForEvents(1, reads[c]), "clWaitForEvents");
      const auto* m = static_cast<const std::uint8_t*>(mask_map[c]);
      for (std::size_t s = first[c]; s < first[c + 1]; ++s) {
        unpack(scans[s], m == nullptr ? m : m + (scan_cell_[s] - scan_cell_[first[c]]), request,
               outs[s]);
        if (maps) host_maps(scans[s], request, outs[s]);
      }
      if (m != nullptr)
        check(clEnqueueUnmapMemObject(queue_, chunk_[c].mask.get(), mask_map[c], 0, nullptr,
                                      nullptr),
              "clEnqueueUnmapMemObject(mask)");
    }
    check(clFinish(queue_), "clFinish");
    profile_.wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    events.account(profile_);
  }

  // Row kernels: one work item per row, one row per work-group (rows are
  // independent, and small groups let a CPU device spread them over all its
  // cores). Tile kernels: dimension 0 the tiles of a row (common.cl: 32
  // cells for os_u8_tiles, 16 for tm_u8_tiles and detect_f64_tiles; padded to whole
  // work-groups, the extra ones return), dimension 1 the rows.
  void launch(cl_kernel k, std::size_t row0, std::size_t row1, cl_event* done) {
    if (k != k_os_u8_ && k != k_tm_u8_ && k != k_f64_tiles_) {
      const std::size_t offset = row0, global = row1 - row0, local = 1;
      check(clEnqueueNDRangeKernel(queue_, k, 1, &offset, &global, &local, 0, nullptr, done),
            "clEnqueueNDRangeKernel");
      return;
    }
    const std::size_t tile = k == k_os_u8_ ? 32 : 16;
    const std::size_t tiles = (max_bins_ + tile - 1) / tile;
    const std::size_t offset[2] = {0, row0};
    const std::size_t global[2] = {(tiles + kTilesPerGroup - 1) / kTilesPerGroup * kTilesPerGroup,
                                   row1 - row0};
    const std::size_t local[2] = {kTilesPerGroup, 1};
    check(clEnqueueNDRangeKernel(queue_, k, 2, offset, global, local, 0, nullptr, done),
          "clEnqueueNDRangeKernel(tiles)");
  }

  void* map(cl_mem buffer, cl_map_flags flags, std::size_t bytes, cl_bool blocking, cl_event* done) {
    cl_int status = CL_SUCCESS;
    void* p = clEnqueueMapBuffer(queue_, buffer, blocking, flags, 0, bytes, 0, nullptr, done,
                                 &status);
    check(status, "clEnqueueMapBuffer");
    return p;
  }

  template <class T>
  void unpack(const ScanView<T>& v, const std::uint8_t* m, const OutputRequest& request,
              Detections& out) {
    out.reset(v.azimuths, v.bins, request);
    if (request.mask && !out.mask.empty()) std::memcpy(out.mask.data(), m, v.azimuths * v.bins);
    for (std::size_t a = 0; a < v.azimuths; ++a) {
      const std::uint8_t* row = m + a * v.bins;
      const T* x = v.row(a);
      const auto point = [&](std::size_t i) {
        out.points.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(i),
                              static_cast<float>(x[i])});
      };
      std::size_t i = 0;
      // Eight cells at a time: the set bytes of a little-endian word, in
      // ascending cell order (lowest set bit first).
      for (; i + 8 <= v.bins; i += 8) {
        std::uint64_t word;
        std::memcpy(&word, row + i, 8);
        if constexpr (std::endian::native == std::endian::little) {
          while (word != 0) {
            const int byte = std::countr_zero(word) / 8;
            point(i + static_cast<std::size_t>(byte));
            word &= ~(std::uint64_t{0xFF} << (8 * byte));
          }
        } else if (word != 0) {
          for (std::size_t j = i; j < i + 8; ++j)
            if (row[j]) point(j);
        }
      }
      for (; i < v.bins; ++i)
        if (row[i]) point(i);
    }
  }

  // Threshold / noise maps from the scalar reference rows, copied (not
  // swapped) so that `out` keeps its own buffers.
  template <class T>
  void host_maps(const ScanView<T>& v, const OutputRequest& request, Detections& out) {
    scalar_->run(v, OutputRequest{false, request.threshold, request.noise}, maps_);
    if (request.threshold) std::copy(maps_.threshold.begin(), maps_.threshold.end(), out.threshold.begin());
    if (request.noise) std::copy(maps_.noise.begin(), maps_.noise.end(), out.noise.begin());
  }

  // 16 tiles (256 or 512 cells) per work-group: a row's work-groups fill a
  // GPU's warps, and are small enough that PoCL still splits a row across cores.
  static constexpr std::size_t kTilesPerGroup = 16;

  DetectorConfig c_;
  const Runtime& rt_;
  bool fp64_ = false;  ///< the program's fp64 code is used (the device has it, and it is allowed)
  bool vector_test_ = false;       ///< detect_u8 may take the vector interior
  double inv_cells_ = 0;           ///< 1/m of the full-window mean (mean_factor)
  std::size_t local_mem_bytes_ = 0;  ///< the prefix must fit in local memory
  U8Tables tables_;
  cl_command_queue queue_ = nullptr;
  cl_kernel k_u8_ = nullptr, k_os_u8_ = nullptr, k_tm_u8_ = nullptr, k_f64_ = nullptr,
            k_f64_tiles_ = nullptr;
  std::size_t max_bins_ = 0;  ///< longest row of the batch
  DeviceBuffer level8_;       ///< OS: max(q, 0) as bytes
  int never_max_ = -1;        ///< OS: the largest x with q[x] = -1
  bool os_levels_ok_ = false;  ///< OS: q = -1 exactly on x <= never_max_
  DeviceBuffer fixed_, limit_, q_, per_n_;               // tables
  struct Chunk {
    DeviceBuffer in, in_f32, mask;  ///< host-visible, mapped by the host
  };
  std::array<Chunk, kChunks> chunk_;      // per batch, kept
  DeviceBuffer off_, info_, scratch_;  // per batch, kept
  std::vector<cl_ulong> row_off_;
  std::vector<cl_uint4> row_info_;
  std::vector<std::size_t> scan_cell_, scan_row_;
  std::unique_ptr<Kernel> scalar_;  ///< maps, and float32 without fp64
  Detections maps_;
  Profile profile_;
};

class ClBackend final : public Backend {
 public:
  std::string_view name() const noexcept override { return "opencl"; }
  std::string describe() const override {
    std::string why;
    if (!runtime_available(&why)) return "OpenCL (unavailable: " + why + ")";
    const Runtime& rt = runtime();
    return "OpenCL on " + rt.device.name + " (" + rt.device.type + ", " + rt.device.platform +
           (rt.fp64 ? ")" : "; no fp64: float32 on the host)");
  }
  bool batches_on_device() const noexcept override { return true; }
  bool supported() const noexcept override {
    static const bool ok = runtime_available();
    return ok;
  }
  std::string unsupported_reason() const override {
    std::string why;
    runtime_available(&why);
    return why;
  }
  std::unique_ptr<Kernel> make_kernel(const DetectorConfig& config) const override {
    return make_opencl_kernel(config);
  }
};

}  // namespace

const Backend& opencl_backend() {
  static const ClBackend backend;
  return backend;
}

std::unique_ptr<OpenClKernel> make_opencl_kernel(const DetectorConfig& config, bool allow_fp64) {
  return std::make_unique<ClKernel>(config, allow_fp64);
}

std::vector<PlatformInfo> platforms() {
  std::vector<PlatformInfo> out;
  for (const DeviceEntry& d : list_devices()) {
    if (out.empty() || out.back().name != d.platform) out.push_back({d.platform, {}});
    out.back().devices.push_back({d.index, d.name, d.type});
  }
  return out;
}

long long buffer_allocations() noexcept { return buffer_counter().load(); }

}  // namespace bfar::opencl

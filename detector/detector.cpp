#include "bfar/detector/detector.hpp"

#include "bfar/detector/registry.hpp"

namespace bfar {

Detector::Detector(const DetectorConfig& config, const OutputRequest& request)
    : Detector(config, active_backend(), request) {}

Detector::Detector(const DetectorConfig& config, std::string_view backend,
                   const OutputRequest& request)
    : Detector(config, find_backend(backend), request) {}

Detector::Detector(const DetectorConfig& config, const Backend& backend,
                   const OutputRequest& request)
    : config_(config), request_(request), backend_(&backend) {
  validate(config_);
  kernel_ = backend_->make_kernel(config_);
}

void Detector::detect(const ScanViewU8& scan, Detections& out) {
  validate_view(scan);
  kernel_->run(scan, request_, out);
}

void Detector::detect(const ScanViewF32& scan, Detections& out) {
  validate_view(scan);
  check_finite(scan);
  kernel_->run(scan, request_, out);
}

}  // namespace bfar

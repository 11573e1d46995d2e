// Device discovery and choice (BFAR_OPENCL_DEVICE): the flattened list of
// every platform's devices, and the rule that picks one of them.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "bfar/opencl/cl_api.hpp"

namespace bfar::opencl {

struct DeviceEntry {
  int index = 0;  ///< position in the flattened platform/device list
  std::string platform;
  std::string name;
  std::string type;  ///< "cpu", "gpu", "accelerator", "other"
  cl_platform_id platform_id = nullptr;
  cl_device_id id = nullptr;
};

/// Every device of every platform, platform by platform. Empty (never an
/// error) when no ICD or platform is installed.
std::vector<DeviceEntry> list_devices();

/// "0: <name> (<type>, <platform>), 1: ..." or "none".
std::string describe_devices(const std::vector<DeviceEntry>& devices);

/// The device `spec` names: empty means the first one; all digits means an
/// index into `devices`; anything else a case-insensitive substring of the
/// device name (the first match). Throws BackendError naming `spec` and
/// listing `devices` when nothing matches.
const DeviceEntry& choose_device(const std::vector<DeviceEntry>& devices, std::string_view spec);

}  // namespace bfar::opencl

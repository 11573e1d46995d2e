#include "bfar/opencl/cl_devices.hpp"

#include <algorithm>
#include <cctype>

namespace bfar::opencl {
namespace {

template <class Get, class Id, class Param>
std::string info_string(Get get, Id id, Param param) {
  std::size_t size = 0;
  if (get(id, param, 0, nullptr, &size) != CL_SUCCESS || size == 0) return "";
  std::string text(size, '\0');
  if (get(id, param, size, text.data(), nullptr) != CL_SUCCESS) return "";
  while (!text.empty() && (text.back() == '\0' || text.back() == ' ')) text.pop_back();
  return text;
}

std::string type_name(cl_device_type type) {
  if (type & CL_DEVICE_TYPE_GPU) return "gpu";
  if (type & CL_DEVICE_TYPE_CPU) return "cpu";
  if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::vector<DeviceEntry> list_devices() {
  std::vector<DeviceEntry> devices;
  cl_uint platform_count = 0;
  // No ICD loader configuration at all reads as "no platforms", not an error.
  if (clGetPlatformIDs(0, nullptr, &platform_count) != CL_SUCCESS || platform_count == 0)
    return devices;
  std::vector<cl_platform_id> platforms(platform_count);
  if (clGetPlatformIDs(platform_count, platforms.data(), nullptr) != CL_SUCCESS) return devices;
  for (cl_platform_id p : platforms) {
    cl_uint count = 0;
    if (clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &count) != CL_SUCCESS || count == 0)
      continue;
    std::vector<cl_device_id> ids(count);
    if (clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, count, ids.data(), nullptr) != CL_SUCCESS) continue;
    const std::string platform = info_string(clGetPlatformInfo, p, CL_PLATFORM_NAME);
    for (cl_device_id d : ids) {
      cl_device_type type = 0;
      clGetDeviceInfo(d, CL_DEVICE_TYPE, sizeof type, &type, nullptr);
      devices.push_back({static_cast<int>(devices.size()), platform,
                         info_string(clGetDeviceInfo, d, CL_DEVICE_NAME), type_name(type), p, d});
    }
  }
  return devices;
}

std::string describe_devices(const std::vector<DeviceEntry>& devices) {
  if (devices.empty()) return "none";
  std::string out;
  for (const DeviceEntry& d : devices) {
    if (!out.empty()) out += ", ";
    out += std::to_string(d.index) + ": " + d.name + " (" + d.type + ", " + d.platform + ")";
  }
  return out;
}

const DeviceEntry& choose_device(const std::vector<DeviceEntry>& devices, std::string_view spec) {
  const auto fail = [&](const std::string& why) -> const DeviceEntry& {
    throw BackendError("BFAR_OPENCL_DEVICE='" + std::string(spec) + "': " + why +
                       "; OpenCL devices: " + describe_devices(devices));
  };
  if (devices.empty()) return fail("no OpenCL device found");
  if (spec.empty()) return devices.front();
  if (std::all_of(spec.begin(), spec.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    if (spec.size() > 6) return fail("no device with that index");
    const auto index = static_cast<std::size_t>(std::stoul(std::string(spec)));
    if (index >= devices.size()) return fail("no device with that index");
    return devices[index];
  }
  const std::string wanted = lower(spec);
  for (const DeviceEntry& d : devices)
    if (lower(d.name).find(wanted) != std::string::npos) return d;
  return fail("no device name contains it");
}

}  // namespace bfar::opencl

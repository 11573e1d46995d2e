// bfar backends [--json]: what is compiled in, what this machine supports,
// and which backend is active (BFAR_BACKEND or the best supported).
#include <iostream>
#include <memory>
#include <string>
#include <nlohmann/json.hpp>

#include "bfar/apps/commands.hpp"
#include "bfar/detector/registry.hpp"
#if BFAR_HAVE_OPENCL
#include "bfar/opencl/opencl_backend.hpp"
#endif

namespace bfar::cli {

void add_backends_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("backends", "List the compiled, supported and active backends");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON");
  cmd->callback([json] {
    const Backend& active = active_backend();
    if (*json) {
      nlohmann::json out{{"compiled", nlohmann::json::array()},
                         {"supported", nlohmann::json::array()},
                         {"active", std::string(active.name())}};
      for (const Backend* b : compiled_backends()) {
        out["compiled"].push_back({{"name", std::string(b->name())},
                                   {"description", b->describe()},
                                   {"supported", b->supported()}});
        if (b->supported()) out["supported"].push_back(std::string(b->name()));
      }
#if BFAR_HAVE_OPENCL
      // What BFAR_OPENCL_DEVICE can name: "index" counts over all platforms.
      nlohmann::json platforms = nlohmann::json::array();
      for (const auto& p : opencl::platforms()) {
        nlohmann::json devices = nlohmann::json::array();
        for (const auto& d : p.devices)
          devices.push_back({{"index", d.index}, {"name", d.name}, {"type", d.type}});
        platforms.push_back({{"name", p.name}, {"devices", devices}});
      }
      out["opencl"] = {{"platforms", platforms}};
#endif
      std::cout << out.dump(2) << "\n";
      return;
    }
    // The whole table first: a description that throws (a bad BFAR_AVX512_SCREEN)
    // leaves no half-printed line.
    std::string table;
    for (const Backend* b : compiled_backends())
      table += std::string(b == &active ? "* " : "  ") + std::string(b->name()) +
               (b->supported() ? "" : " (not supported here)") + "  " + b->describe() + "\n";
    std::cout << table;
  });
}

}  // namespace bfar::cli

// The dashboard's files (api/dashboard/), built into the program so that
// `deburr serve` needs nothing beside it but Debian's dygraphs.
#pragma once

#include <span>
#include <string_view>

namespace deburr {

struct DashboardAsset {
  std::string_view path;  // as requested: "/index.html", "/app.js", ...
  std::string_view content;
};

std::span<const DashboardAsset> dashboard_assets();

}  // namespace deburr

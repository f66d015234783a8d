#pragma once
// report.md of `shearjam analyze`: what was analysed, the fit tables with their errors, what each
// phi_J fit used and left out, the state points, and every figure embedded by relative path —
// readable on GitHub or in any Markdown viewer without running anything.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shearjam/analysis/runs.hpp"

namespace shearjam {

std::string report_markdown(const std::vector<std::string>& inputs, std::size_t runs,
                            const std::vector<StatePoint>& points, const nlohmann::json& fits,
                            const std::vector<std::string>& figures);

} // namespace shearjam

// The Markdown rendering of a results file (bench_driver.h): one table per section, machine
// and load in the header, failures listed below their table with the reason.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace bench {

std::string MarkdownReport(const nlohmann::json& results);

}  // namespace bench

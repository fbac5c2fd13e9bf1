#pragma once
// The commented starting cases of `vbi init`, embedded from cases/templates/*.toml at build time
// (cmake/EmbedTemplates.cmake).

#include <string_view>
#include <vector>

namespace vbi::cli {

struct CaseTemplate {
  std::string_view name;       ///< what `vbi init NAME` takes: "moving-load", ...
  std::string_view file_name;  ///< the default file written: "moving_load.toml"
  std::string_view text;
};

[[nodiscard]] const std::vector<CaseTemplate>& case_templates();

}  // namespace vbi::cli

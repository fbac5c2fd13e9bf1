// vbi init: write a commented starting case for a study type (cases/templates/*.toml).

#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "init_templates.hpp"
#include "vbi/output/atomic_file.hpp"

namespace vbi::cli {

namespace fs = std::filesystem;

int init(const InitOptions& o) {
  const auto& all = case_templates();
  auto list = [&](std::FILE* to) {
    for (const auto& t : all) fmt::print(to, "  {:<12} (writes {})\n", t.name, t.file_name);
  };
  if (o.kind.empty()) {
    fmt::print("case templates (vbi init NAME [-o FILE]):\n");
    list(stdout);
    return exit_ok;
  }
  const CaseTemplate* chosen = nullptr;
  for (const auto& t : all) {
    if (t.name == o.kind) chosen = &t;
  }
  if (chosen == nullptr) {
    fmt::print(stderr, "error: vbi init: unknown template \"{}\"; the templates are:\n", o.kind);
    list(stderr);
    return exit_usage;
  }
  const fs::path file = o.output.empty() ? fs::path(chosen->file_name) : fs::path(o.output);
  if (fs::exists(file) && !o.force) {
    fmt::print(stderr, "error: {} exists; use --force to overwrite, or -o for another file\n", file.string());
    return exit_bad_input;
  }
  try {
    if (file.has_parent_path()) fs::create_directories(file.parent_path());
    write_file_atomically(file, chosen->text);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return exit_output;
  }
  if (!o.quiet) {
    fmt::print("wrote {} ({} case); next: vbi check {} && vbi run {}\n", file.string(), chosen->name, file.string(),
               file.string());
  }
  return exit_ok;
}

}  // namespace vbi::cli

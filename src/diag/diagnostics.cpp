#include "diag/diagnostics.hpp"

#include <fmt/format.h>

namespace maggi {

void Diagnostics::error(SourceLoc loc, std::string message, std::string hint) {
  list_.push_back({Severity::error, std::move(loc), std::move(message), std::move(hint)});
}

void Diagnostics::warning(SourceLoc loc, std::string message, std::string hint) {
  list_.push_back({Severity::warning, std::move(loc), std::move(message), std::move(hint)});
}

bool Diagnostics::has_errors() const {
  for (const auto& d : list_)
    if (d.severity == Severity::error) return true;
  return false;
}

std::string format(const Diagnostic& d) {
  const char* sev = d.severity == Severity::error ? "error" : d.severity == Severity::warning ? "warning" : "note";
  std::string where = d.loc.file.empty() ? std::string("maggi-gen") : d.loc.file;
  if (d.loc.line > 0) where += fmt::format(":{}", d.loc.line);
  if (d.loc.line > 0 && d.loc.col > 0) where += fmt::format(":{}", d.loc.col);
  std::string s = fmt::format("{}: {}: {}", where, sev, d.message);
  if (!d.hint.empty()) s += fmt::format("\n  hint: {}", d.hint);
  return s;
}

std::string format(const Diagnostics& ds) {
  std::string s;
  for (const auto& d : ds.all()) s += format(d) + "\n";
  return s;
}

}  // namespace maggi

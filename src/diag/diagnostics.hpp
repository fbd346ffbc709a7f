// Diagnostics are values: every stage reports into a Diagnostics list instead of throwing, so the
// CLI can print `file:line:col: error: message` with a hint and map the outcome to an exit code.
#pragma once
#include <string>
#include <vector>

namespace maggi {

struct SourceLoc {
  std::string file;
  int line = 0;  // 1-based; 0 = unknown
  int col = 0;   // 1-based; 0 = unknown
};

enum class Severity { note, warning, error };

struct Diagnostic {
  Severity severity = Severity::error;
  SourceLoc loc;
  std::string message;
  std::string hint;  // what to do about it; may be empty
};

class Diagnostics {
 public:
  void error(SourceLoc loc, std::string message, std::string hint = {});
  void warning(SourceLoc loc, std::string message, std::string hint = {});
  bool has_errors() const;
  const std::vector<Diagnostic>& all() const { return list_; }
  bool empty() const { return list_.empty(); }

 private:
  std::vector<Diagnostic> list_;
};

// `file:line:col: error: message` followed by `  hint: ...` on its own line when there is a hint.
std::string format(const Diagnostic& d);
std::string format(const Diagnostics& ds);

}  // namespace maggi

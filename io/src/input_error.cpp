#include "agvsim/io/input_error.hpp"

#include <fmt/format.h>

#include <utility>

namespace agvsim {
namespace {

std::string join_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const auto& d : diagnostics) {
    if (!text.empty()) text += '\n';
    text += format_diagnostic(d);
  }
  return text;
}

}  // namespace

std::string format_diagnostic(const Diagnostic& d) {
  if (d.file.empty()) return d.message;
  if (d.line == 0) return fmt::format("{}: {}", d.file, d.message);
  return fmt::format("{}:{}: {}", d.file, d.line, d.message);
}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

InputError::InputError(std::string file, std::size_t line, std::string message)
    : InputError(std::vector<Diagnostic>{{std::move(file), line, std::move(message)}}) {}

void DiagnosticSink::add(std::string file, std::size_t line, std::string message) {
  if (full()) {
    ++dropped_;
    return;
  }
  diagnostics_.push_back({std::move(file), line, std::move(message)});
}

void DiagnosticSink::throw_if_any() {
  if (count() == 0) return;
  auto diagnostics = std::move(diagnostics_);
  if (dropped_ > 0) {
    diagnostics.push_back({"", 0,
                           fmt::format("... and {} more problem{} not shown (only the first {} are listed)",
                                       dropped_, dropped_ == 1 ? "" : "s", cap_)});
  }
  diagnostics_.clear();
  dropped_ = 0;
  throw InputError(std::move(diagnostics));
}

}  // namespace agvsim

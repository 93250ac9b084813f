// Errors in user input: every problem found in a file, each with its place.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim {

struct Diagnostic {
  std::string file;
  std::size_t line = 0;  // 1-based; 0 when the problem is with the file as a whole
  std::string message;
};

// "file:line: message"; "file: message" when line is 0; just the message when file is empty.
std::string format_diagnostic(const Diagnostic& d);

// Thrown at the io boundary; what() lists every diagnostic, one per line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  // One problem, for the common case of a file that cannot be read at all.
  InputError(std::string file, std::size_t line, std::string message);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// Collects diagnostics up to a cap, then throws them all together. Past the
// cap, problems are only counted; throw_if_any() then appends a last
// diagnostic (empty file, line 0) saying how many more were dropped.
class DiagnosticSink {
 public:
  static constexpr std::size_t kDefaultCap = 50;
  explicit DiagnosticSink(std::size_t cap = kDefaultCap) : cap_(cap) {}
  void add(std::string file, std::size_t line, std::string message);
  bool empty() const { return diagnostics_.empty(); }
  bool full() const { return diagnostics_.size() >= cap_; }
  // Every problem added so far, including the ones dropped past the cap.
  std::size_t count() const { return diagnostics_.size() + dropped_; }
  // Throws InputError when anything was added.
  void throw_if_any();

 private:
  std::size_t cap_;
  std::size_t dropped_ = 0;
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace agvsim

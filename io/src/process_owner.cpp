#include "agvsim/io/process_owner.hpp"

#include <fmt/format.h>

#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>

namespace agvsim {

ProcessOwner this_process() {
  std::array<char, 256> host{};
  // POSIX leaves a truncated name unterminated; the last byte stays 0.
  if (::gethostname(host.data(), host.size() - 1) != 0) return {static_cast<std::int64_t>(::getpid()), std::nullopt};
  return {static_cast<std::int64_t>(::getpid()), std::string(host.data())};
}

bool owner_is_gone(const ProcessOwner& owner) {
  if (!owner.pid || !owner.host || *owner.pid <= 0) return false;
  const ProcessOwner here = this_process();
  if (here.host != owner.host) return false;
  if (*owner.pid == *here.pid) return false;
  // Signal 0 checks existence only; EPERM means alive but another user's.
  return ::kill(static_cast<pid_t>(*owner.pid), 0) != 0 && errno == ESRCH;
}

std::string shown_status(std::string_view status, const ProcessOwner& owner) {
  if (status != "running" || !owner_is_gone(owner)) return std::string(status);
  return fmt::format("running (process {} on {} gone)", *owner.pid, *owner.host);
}

}  // namespace agvsim

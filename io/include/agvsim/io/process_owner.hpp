// The process that owns a store row that says `running` (batches,
// training_runs): its pid and host, recorded when the row is written, so a
// reader can tell a row whose process was killed (kill -9, a crash: nobody
// left to set its final status) from one still at work.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace agvsim {

struct ProcessOwner {
  std::optional<std::int64_t> pid;  // nullopt: not recorded (rows of older schema versions)
  std::optional<std::string> host;  // gethostname(); nullopt: not recorded
};

// This process: its pid and host name.
ProcessOwner this_process();

// True only when the owner is known to be gone: it ran on this host and no
// process has its pid any more. A process of another host, or an owner not
// recorded, cannot be checked from here: false. (A pid reused by a later
// process makes a dead owner look alive: a row stays `running`, it is never
// wrongly shown as interrupted.)
bool owner_is_gone(const ProcessOwner& owner);

// The status as a listing shows it: a `running` row whose owner is gone
// reads "running (process 123 on host gone)"; every other status as stored.
std::string shown_status(std::string_view status, const ProcessOwner& owner);

}  // namespace agvsim

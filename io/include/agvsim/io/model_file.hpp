// Trained-model files: a versioned header that says which policy, layout and
// fleet the parameters are for, then the policy's own payload. Loading checks
// the header, so a model for another layout or agent count is a clear error
// rather than garbage actions.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstdint>
#include <string>
#include <string_view>

namespace agvsim {

// Version 2 adds the payload's digest to the header (payload_xxh64) and is
// what agvsim writes; version 1 files (no digest) still read. The payload's
// own encoding (text or binary blocks) is the policy's, named by the
// payload's first line (docs/learning.md, "Model files").
inline constexpr std::int64_t kModelFormatVersion = 2;
inline constexpr std::int64_t kOldestModelFormatVersion = 1;

// Limits of a model file, checked before anything is allocated for a count
// read from one (docs/hardening.md). The size fits MADDPG actors and critics
// of a 30-AGV fleet written as text many times over; the agent limit is ten
// times the largest fleet simulated (bench/: 1,000 AGVs).
inline constexpr std::size_t kMaxModelFileBytes = std::size_t{1} << 30;
inline constexpr std::size_t kMaxModelAgents = 10000;
// The payload readers of policies/ check their own counts against the same
// agent limit, against kMaxLayers/kMaxLayerWidth for networks and against
// the bytes left (policies/src/model_payload_limits.hpp).

struct ModelHeader {
  std::string policy;                 // e.g. "maddpg"
  std::uint64_t layout_fingerprint = 0;  // 0: any layout (a portable model)
  std::size_t agents = 0;                // 0: any fleet size (a portable model)
  std::int64_t format_version = kModelFormatVersion;
};

// XXH64 (seed 0) of a payload, the digest a version 2 header carries.
std::uint64_t model_payload_digest(std::string_view payload);

// A hash of the layout's node ids, kinds, positions and aisles: equal layouts
// give equal fingerprints on every machine (no std::hash).
std::uint64_t layout_fingerprint(const Layout& layout);

// Writes header (always format version kModelFormatVersion, whatever
// header.format_version says) + payload by the rule every agvsim output follows
// (write_file_atomically, atomic_file.hpp): a regular file or a new name is
// replaced atomically keeping its permission bits, so a failure never leaves
// half a model behind; a device, FIFO or socket, or a path under /dev or
// /proc, is written through; a symlink is followed (the link is kept); a link
// to nothing is refused. Throws InputError (file name and reason) when it cannot.
void write_model_file(const std::string& path, const ModelHeader& header, const std::string& payload);

struct ModelFile {
  ModelHeader header;
  std::string payload;
};
// Throws InputError naming the file for a missing/unreadable file, a file that
// is not an agvsim model, or a newer format version, a file larger than
// kMaxModelFileBytes, a header claiming more than kMaxModelAgents agents, a
// payload of another length than the header announces or (version 2) whose
// digest is not the header's.
ModelFile read_model_file(const std::string& path);
// Throws InputError unless the model was trained for this policy, layout and
// fleet (a portable model fits every layout and fleet).
void check_model_fits(const ModelFile& model, const std::string& path, const std::string& policy,
                      const Layout& layout, std::size_t agents);

}  // namespace agvsim

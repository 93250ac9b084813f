// The digest that protects a model file's payload (model_file.hpp): XXH64
// with seed 0, Y. Collet, "xxHash fast digest algorithm", XXH64
// specification v0.1.1 (github.com/Cyan4973/xxHash/blob/dev/doc/xxhash_spec.md).
// Chosen over the FNV-1a of the layout fingerprint because a payload is tens
// of megabytes: XXH64 reads 8 bytes per step in four independent lanes (a few
// ms for a 30-AGV MADDPG model where FNV-1a, a byte per multiply, took tens),
// and every input bit reaches every output bit, so a flipped byte, a cut or a
// swapped block changes the digest. Input words are read little-endian, so the
// digest is the same on every machine.
#include "agvsim/io/model_file.hpp"

#include <cstdint>
#include <cstring>
#include <string_view>

namespace agvsim {
namespace {

constexpr std::uint64_t kPrime1 = 0x9E3779B185EBCA87ULL;
constexpr std::uint64_t kPrime2 = 0xC2B2AE3D27D4EB4FULL;
constexpr std::uint64_t kPrime3 = 0x165667B19E3779F9ULL;
constexpr std::uint64_t kPrime4 = 0x85EBCA77C2B2AE63ULL;
constexpr std::uint64_t kPrime5 = 0x27D4EB2F165667C5ULL;

constexpr std::uint64_t rotl(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }

std::uint64_t read64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::uint32_t read32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

std::uint64_t round(std::uint64_t acc, std::uint64_t input) {
  acc += input * kPrime2;
  return rotl(acc, 31) * kPrime1;
}

std::uint64_t merge_round(std::uint64_t acc, std::uint64_t value) {
  acc ^= round(0, value);
  return acc * kPrime1 + kPrime4;
}

}  // namespace

std::uint64_t model_payload_digest(std::string_view payload) {
  const auto* p = reinterpret_cast<const unsigned char*>(payload.data());
  const std::size_t length = payload.size();
  const unsigned char* const end = p + length;
  std::uint64_t h = 0;
  if (length >= 32) {
    std::uint64_t v1 = kPrime1 + kPrime2, v2 = kPrime2, v3 = 0, v4 = 0 - kPrime1;
    const unsigned char* const last_stripe = end - 32;
    for (; p <= last_stripe; p += 32) {
      v1 = round(v1, read64(p));
      v2 = round(v2, read64(p + 8));
      v3 = round(v3, read64(p + 16));
      v4 = round(v4, read64(p + 24));
    }
    h = rotl(v1, 1) + rotl(v2, 7) + rotl(v3, 12) + rotl(v4, 18);
    h = merge_round(h, v1);
    h = merge_round(h, v2);
    h = merge_round(h, v3);
    h = merge_round(h, v4);
  } else {
    h = kPrime5;
  }
  h += static_cast<std::uint64_t>(length);
  for (; end - p >= 8; p += 8) h = rotl(h ^ round(0, read64(p)), 27) * kPrime1 + kPrime4;
  if (end - p >= 4) {
    h = rotl(h ^ (static_cast<std::uint64_t>(read32(p)) * kPrime1), 23) * kPrime2 + kPrime3;
    p += 4;
  }
  for (; p < end; ++p) h = rotl(h ^ (*p * kPrime5), 11) * kPrime1;
  h ^= h >> 33;
  h *= kPrime2;
  h ^= h >> 29;
  h *= kPrime3;
  h ^= h >> 32;
  return h;
}

}  // namespace agvsim

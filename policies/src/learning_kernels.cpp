// Which of the learners' kernel variants this program has, which this CPU
// runs, and the one chosen for the process (kernels.hpp).
#include "agvsim/policies/learning/kernels.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace agvsim::learning::kernels {

namespace baseline {
const Table& table();
}
#if defined(AGVSIM_KERNELS_PER_ISA)
namespace v3 {
const Table& table();
}
namespace v4 {
const Table& table();
}
#endif

namespace {

bool cpu_runs(Isa isa) {
#if defined(AGVSIM_KERNELS_PER_ISA)
  // libgcc's (and compiler-rt's) CPUID check includes the OS's support of
  // the AVX and AVX-512 register state (XGETBV).
  __builtin_cpu_init();
  switch (isa) {
    case Isa::x86_64:
      return true;
    case Isa::x86_64_v3:
#if defined(__clang__) || __GNUC__ < 12
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
             __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
#else
      return __builtin_cpu_supports("x86-64-v3");
#endif
    case Isa::x86_64_v4:
#if defined(__clang__) || __GNUC__ < 12
      return cpu_runs(Isa::x86_64_v3) && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512cd");
#else
      return __builtin_cpu_supports("x86-64-v4");
#endif
  }
  return false;
#else
  return isa == Isa::x86_64;
#endif
}

}  // namespace

const Table& choose(const char* pinned) {
  if (pinned == nullptr || *pinned == '\0') return *available().back();
  const std::optional<Isa> isa = parse_isa(pinned);
  if (!isa) {
    throw std::runtime_error(std::string("AGVSIM_ISA=") + pinned +
                             ": not one of x86-64, x86-64-v3, x86-64-v4");
  }
  if (built(*isa) == nullptr) {
    throw std::runtime_error(std::string("AGVSIM_ISA=") + pinned +
                             ": this build has no such kernels (built for one ISA only)");
  }
  if (!supported(*isa)) {
    throw std::runtime_error(std::string("AGVSIM_ISA=") + pinned + ": this CPU does not run it");
  }
  return *built(*isa);
}

const Table* built(Isa isa) {
  switch (isa) {
    case Isa::x86_64:
      return &baseline::table();
#if defined(AGVSIM_KERNELS_PER_ISA)
    case Isa::x86_64_v3:
      return &v3::table();
    case Isa::x86_64_v4:
      return &v4::table();
#else
    case Isa::x86_64_v3:
    case Isa::x86_64_v4:
      return nullptr;
#endif
  }
  return nullptr;
}

bool supported(Isa isa) { return built(isa) != nullptr && cpu_runs(isa); }

std::vector<const Table*> available() {
  std::vector<const Table*> out;
  for (const Isa isa : {Isa::x86_64, Isa::x86_64_v3, Isa::x86_64_v4}) {
    if (supported(isa)) out.push_back(built(isa));
  }
  return out;
}

const Table& selected() {
  // Chosen once and never changed (a function-local constant, initialised
  // thread-safely on first use): every learner of the process computes
  // with the same variant, so a run's results do not depend on which
  // learner was built first.
  static const Table& chosen = choose(std::getenv("AGVSIM_ISA"));
  return chosen;
}

std::optional<Isa> parse_isa(std::string_view name) {
  if (name == "x86-64") return Isa::x86_64;
  if (name == "x86-64-v3") return Isa::x86_64_v3;
  if (name == "x86-64-v4") return Isa::x86_64_v4;
  return std::nullopt;
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::x86_64:
      return "x86-64";
    case Isa::x86_64_v3:
      return "x86-64-v3";
    case Isa::x86_64_v4:
      return "x86-64-v4";
  }
  return "";
}

}  // namespace agvsim::learning::kernels

// The learners' numeric kernels (matrix products, the one-hot action block,
// Adam), compiled once per x86-64 instruction-set level and chosen once per
// process from the CPU.
//
// Eigen fixes its vector width when it is compiled (SSE2 in a default
// x86-64 build), so a portable binary would run the MADDPG update at a
// third of the speed an -march=native build gets on the same machine. The
// kernels are therefore built three times (policies/src/learning_kernels_*.cpp):
// x86-64 (the build's own flags), x86-64-v3 (AVX2, FMA) and x86-64-v4
// (AVX-512), and `selected()` picks the best the CPU runs, or the one the
// environment variable AGVSIM_ISA names (x86-64, x86-64-v3, x86-64-v4), so
// a training run can be pinned: the variants differ in the last bits (FMA
// and the order of the sums), so results reproduce on one machine and one
// ISA. Elsewhere (another architecture or compiler, or AGVSIM_NATIVE=ON,
// where the whole build targets the machine) there is one variant.
//
// This header is free of Eigen on purpose: the per-ISA translation units
// must not see the Eigen the rest of the program is built with (see
// learning_kernels_isa.hpp). Matrices cross as column-major float views.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace agvsim::learning::kernels {

using Index = std::ptrdiff_t;

// A column-major block: element (r, c) at data[r + c * stride].
struct ConstView {
  const float* data = nullptr;
  Index rows = 0;
  Index cols = 0;
  Index stride = 0;
};
struct View {
  float* data = nullptr;
  Index rows = 0;
  Index cols = 0;
  Index stride = 0;
};

// Adam's per-step constants (BasicAdam::step).
struct AdamStep {
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float learning_rate = 0.01f;
  float epsilon = 1e-8f;
  float bias_correction1 = 1.0f;  // 1 - beta1^t
  float bias_correction2 = 1.0f;  // 1 - beta2^t
};

enum class Isa { x86_64, x86_64_v3, x86_64_v4 };

struct Table {
  Isa isa = Isa::x86_64;
  // "x86-64", "x86-64-v3", "x86-64-v4"; "native" for an AGVSIM_NATIVE=ON
  // build, "generic" off x86-64.
  const char* name = "";
  // c = op(a) op(b), or c += op(a) op(b) when accumulate; op transposes
  // where asked. c must not overlap a or b.
  void (*multiply)(ConstView a, bool transpose_a, ConstView b, bool transpose_b, View c,
                   bool accumulate) = nullptr;
  // A one-hot block of `blocks` groups of `width` rows, given per column as
  // the index of the 1 in each group (-1: the group is all zero), column c's
  // indices at one_hot[c * blocks .. c * blocks + blocks). out += w x that
  // block, w having blocks * width columns: a gather of columns of w.
  void (*add_one_hot_product)(ConstView w, const std::int32_t* one_hot, Index blocks, Index width,
                              View out) = nullptr;
  // dw (+)= delta x (the one-hot block)^T, dw having blocks * width columns:
  // a scatter-add of delta's columns.
  void (*one_hot_outer_product)(ConstView delta, const std::int32_t* one_hot, Index blocks,
                                Index width, View dw, bool accumulate) = nullptr;
  // One Adam step over n parameters theta with moments m, v and gradient g.
  void (*adam_step)(float* theta, float* m, float* v, const float* g, Index n,
                    const AdamStep& step) = nullptr;
};

// The variant of `isa` built into this program, or nullopt. One being built
// does not mean this CPU runs it: see supported().
const Table* built(Isa isa);
// Whether this CPU (and its operating system) runs the variant of `isa`.
bool supported(Isa isa);
// The variants this program has that this CPU runs, baseline first.
std::vector<const Table*> available();
// The variant the learners use unless told otherwise: AGVSIM_ISA's if set,
// else the widest available. Chosen at the first call and fixed for the
// process. Throws std::runtime_error if AGVSIM_ISA names an unknown level
// or one this program or CPU does not have.
const Table& selected();
// What selected() does with AGVSIM_ISA's value (nullptr or empty: unset).
const Table& choose(const char* pinned);

std::optional<Isa> parse_isa(std::string_view name);
const char* isa_name(Isa isa);

}  // namespace agvsim::learning::kernels

// Numbers on the command line are numbers: CLI11 reads "nan" and "inf" as
// doubles and clamps "99999999999999999999" to the largest integer, and its
// PositiveNumber and Range let NaN through (every comparison with NaN is
// false). These validators refuse them, naming the option (issue 18).
#pragma once

#include <CLI/CLI.hpp>

namespace agvsim::cli {

// A finite number (no nan, inf or a value that overflows a double).
CLI::Validator finite_number();
// A finite number > 0, >= 0, or within [lowest, highest]; messages name the
// value and the bound (CLI11's own print the largest double in full).
CLI::Validator positive_number();
CLI::Validator non_negative_number();
CLI::Validator number_in(double lowest, double highest);
// A whole number that fits in 64 bits, signed or not, without clamping.
CLI::Validator whole_number(bool allow_negative);

// Adds finite_number() to every option of `app` and its subcommands that
// takes a floating-point value, and whole_number() to every integer option,
// so no option can be added without them. Call after every command is added.
void check_every_number(CLI::App& app);

}  // namespace agvsim::cli

// The commands' name for the one output rule, which lives in io
// (agvsim/io/atomic_file.hpp) so that the trained-model writer follows it too.
#pragma once

#include "agvsim/io/atomic_file.hpp"

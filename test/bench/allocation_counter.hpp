#pragma once
// Counts heap allocations made through operator new in this binary (the hook is in
// allocation_counter.cpp), to show that a frame in steady state allocates nothing.
#include <cstdint>

namespace glassfuse::bench {

uint64_t allocations();
// Only those made by the calling thread (not the middleware's own threads meanwhile).
uint64_t allocations_on_this_thread();

}  // namespace glassfuse::bench

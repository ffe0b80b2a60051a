#pragma once
// Counting global operator new, linked into the benchmark binaries only (bench/alloc_counter.cc).
namespace drillbond::bench {
long allocation_count();  // number of operator new / new[] calls so far in this process
}

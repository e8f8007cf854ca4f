#pragma once
// Allocations sized by an option or a file header are checked against the machine before
// they are made: a refused size is one line that says what it needs, what there is, and
// what to change, instead of std::bad_alloc (or the OOM killer) later.
#include <cstdint>
#include <string>

namespace chiaro {

/// Memory a new allocation can have, bytes: Linux's MemAvailable (free memory plus what the
/// page cache would give back), or the physical memory where that cannot be read.
std::uint64_t availableMemoryBytes();

/// The peak resident memory of this process so far, bytes (getrusage's ru_maxrss).
std::uint64_t peakResidentBytes();

/// Throws UsageError("<what> needs X GiB, more than the Y GiB of memory available;
/// <remedy>") when `bytes` exceed availableMemoryBytes().
void checkMemory(double bytes, const std::string& what, const std::string& remedy);

} // namespace chiaro

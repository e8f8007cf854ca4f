#include "chiaro/core/memory.h"

#include "chiaro/core/error.h"

#include <cstdio>
#include <sys/resource.h>
#include <unistd.h>

namespace chiaro {

std::uint64_t peakResidentBytes() {
    rusage u{};
    if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
    return std::uint64_t(u.ru_maxrss) * 1024; // Linux reports KiB
}

std::uint64_t availableMemoryBytes() {
    if (std::FILE* f = std::fopen("/proc/meminfo", "r")) {
        char line[256];
        unsigned long long kb = 0;
        while (std::fgets(line, sizeof line, f))
            if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) break;
        std::fclose(f);
        if (kb > 0) return std::uint64_t(kb) * 1024;
    }
    return std::uint64_t(sysconf(_SC_PHYS_PAGES)) * std::uint64_t(sysconf(_SC_PAGE_SIZE));
}

void checkMemory(double bytes, const std::string& what, const std::string& remedy) {
    const double have = double(availableMemoryBytes());
    if (bytes > have)
        throw UsageError(fmt::format("{} needs {:.1f} GiB, more than the {:.1f} GiB of memory "
                                     "available; {}",
                                     what, bytes / double(1 << 30), have / double(1 << 30),
                                     remedy));
}

} // namespace chiaro

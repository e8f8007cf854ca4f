// The fuzz targets' main() where libFuzzer is not linked (the gcc builds `make test` runs):
// replays every file of the corpora given, then mutates them for a few seconds — byte
// flips, truncations, insertions and splices, seeded, so a run is repeatable — and stops
// at the first input that escapes the target's contract (fuzz_input.h), after writing it
// as crash-<hash> in the working folder. `make fuzz` links the same targets with libFuzzer
// for coverage-guided search instead.
//
//   fuzz_ply [--seconds S] [--seed N] FILE_OR_FOLDER...
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::uint8_t> slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

const std::vector<std::uint8_t>* g_current = nullptr; // for the terminate handler

void saveCurrent() {
    if (!g_current) return;
    std::uint64_t h = 1469598103934665603ull; // FNV-1a
    for (std::uint8_t b : *g_current) h = (h ^ b) * 1099511628211ull;
    char name[64];
    std::snprintf(name, sizeof name, "crash-%016llx", static_cast<unsigned long long>(h));
    std::ofstream(name, std::ios::binary)
        .write(reinterpret_cast<const char*>(g_current->data()),
               std::streamsize(g_current->size()));
    std::fprintf(stderr, "fuzz: the input that escaped is %s (%zu bytes)\n", name,
                 g_current->size());
}

void run(const std::vector<std::uint8_t>& input) {
    g_current = &input;
    LLVMFuzzerTestOneInput(input.data(), input.size());
    g_current = nullptr;
}

std::vector<std::uint8_t> mutate(const std::vector<std::vector<std::uint8_t>>& corpus,
                                 std::mt19937_64& rng) {
    std::vector<std::uint8_t> m = corpus[rng() % corpus.size()];
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits; ++e) {
        switch (rng() % 5) {
        case 0: // flip bytes
            if (!m.empty()) m[rng() % m.size()] = std::uint8_t(rng());
            break;
        case 1: // truncate
            if (!m.empty()) m.resize(rng() % m.size());
            break;
        case 2: { // insert bytes (digits and JSON/PLY punctuation are the interesting ones)
            static const char kInteresting[] = "0123456789-+.eE[]{}\",: \n\x00\xff";
            const std::size_t at = m.empty() ? 0 : rng() % (m.size() + 1);
            const std::size_t n = 1 + rng() % 8;
            for (std::size_t i = 0; i < n; ++i)
                m.insert(m.begin() + std::ptrdiff_t(at),
                         std::uint8_t(kInteresting[rng() % (sizeof kInteresting - 1)]));
            break;
        }
        case 3: { // splice: the tail of another corpus entry
            const auto& other = corpus[rng() % corpus.size()];
            if (!other.empty() && !m.empty()) {
                m.resize(rng() % m.size());
                m.insert(m.end(), other.begin() + std::ptrdiff_t(rng() % other.size()),
                         other.end());
            }
            break;
        }
        default: { // a big number where a number was
            const char* big[] = {"4294967295", "18446744073709551615", "1e308", "-1", "nan"};
            const std::string s = big[rng() % 5];
            const std::size_t at = m.empty() ? 0 : rng() % m.size();
            m.insert(m.begin() + std::ptrdiff_t(at), s.begin(), s.end());
        }
        }
    }
    return m;
}

} // namespace

int main(int argc, char** argv) {
    double seconds = 0;
    std::uint64_t seed = 1;
    std::vector<std::vector<std::uint8_t>> corpus;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--seconds" && i + 1 < argc) {
            seconds = std::atof(argv[++i]);
        } else if (a == "--seed" && i + 1 < argc) {
            seed = std::strtoull(argv[++i], nullptr, 10);
        } else if (std::filesystem::is_directory(a)) {
            for (const auto& e : std::filesystem::directory_iterator(a))
                if (e.is_regular_file()) corpus.push_back(slurp(e.path()));
        } else {
            corpus.push_back(slurp(a));
        }
    }
    if (corpus.empty()) {
        std::fprintf(stderr, "usage: %s [--seconds S] [--seed N] FILE_OR_FOLDER...\n", argv[0]);
        return 2;
    }
    std::set_terminate([] {
        saveCurrent();
        std::abort();
    });
    for (const auto& input : corpus) run(input);
    std::mt19937_64 rng(seed);
    std::size_t runs = corpus.size();
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        run(mutate(corpus, rng));
        ++runs;
    }
    std::printf("fuzz: %zu inputs (%zu from the corpus), none escaped\n", runs, corpus.size());
    return 0;
}

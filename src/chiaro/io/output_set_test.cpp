// All-or-nothing outputs: what OutputSet and AtomicFile promise, each checked on real files —
// a later failure removes the outputs already put in place, inputs are refused however they
// are spelled, devices and FIFOs are never replaced, links are written through, and a
// SIGTERM mid-write leaves no temporary behind.
#include "chiaro/core/error.h"
#include "chiaro/io/atomic_file.h"
#include "chiaro/io/output_set.h"
#include "chiaro/testing/test_util.h"

#include <csignal>
#include <fstream>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace chiaro;
namespace fs = std::filesystem;

namespace {

void write(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::size_t entries(const fs::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

} // namespace

TEST(OutputSet, CommitsEveryOutputOrNone) {
    const fs::path dir = chiaro::testing::tempDir("output_set");
    {
        OutputSet outputs({}, false);
        writeWholeFile(outputs.add(dir / "a.txt"), "a");
        writeWholeFile(outputs.add(dir / "b.txt"), "b");
        EXPECT_FALSE(fs::exists(dir / "a.txt")); // nothing in place before commit
        outputs.commit();
    }
    EXPECT_EQ(slurp(dir / "a.txt"), "a");
    EXPECT_EQ(slurp(dir / "b.txt"), "b");
    EXPECT_EQ(entries(dir), 2u);

    { // destroyed without commit (an exception, a failed frame): nothing left
        OutputSet outputs({}, false);
        writeWholeFile(outputs.add(dir / "c.txt"), "c");
    }
    EXPECT_FALSE(fs::exists(dir / "c.txt"));
    EXPECT_EQ(entries(dir), 2u);

    { // the second writer failed without saying so: the first output goes too
        OutputSet outputs({}, false);
        writeWholeFile(outputs.add(dir / "d.txt"), "d");
        outputs.add(dir / "e.txt");
        EXPECT_THROW(outputs.commit(), IoError);
    }
    EXPECT_FALSE(fs::exists(dir / "d.txt"));
    EXPECT_FALSE(fs::exists(dir / "e.txt"));
    EXPECT_EQ(entries(dir), 2u);
}

TEST(OutputSet, InputsAreRefusedHoweverSpelled) {
    const fs::path dir = chiaro::testing::tempDir("output_set_inputs");
    write(dir / "scene.bin", "data");
    fs::create_symlink(dir / "scene.bin", dir / "alias.bin");
    OutputSet outputs({dir / "scene.gltf"}, false);
    outputs.addInputs({dir / "scene.bin"}); // a file the scene referenced
    EXPECT_THROW(outputs.add(dir / "scene.gltf"), UsageError);
    EXPECT_THROW(outputs.add(dir / "." / "scene.bin"), UsageError);
    EXPECT_THROW(outputs.add(dir / "alias.bin"), UsageError); // through a link
    outputs.add(dir / "out.txt");
    EXPECT_THROW(outputs.add(dir / "out.txt"), UsageError); // named twice
    OutputSet later({}, false); // an input learnt after the outputs were declared
    later.add(dir / "scene.bin");
    EXPECT_THROW(later.addInputs({dir / "scene.bin"}), UsageError);
    EXPECT_EQ(slurp(dir / "scene.bin"), "data");
    OutputSet forced({dir / "scene.bin"}, true);
    EXPECT_NO_THROW(forced.add(dir / "scene.bin"));
}

TEST(OutputSet, DevicesAndFifosAreNeverReplacedLinksAreWrittenThrough) {
    const fs::path dir = chiaro::testing::tempDir("output_set_special");
    ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0644), 0);
    EXPECT_THROW(AtomicFile(dir / "pipe"), IoError);
    EXPECT_THROW(AtomicFile("/dev/null"), IoError);
    EXPECT_TRUE(fs::is_fifo(dir / "pipe"));
    EXPECT_THROW(AtomicFile(dir / "no" / "such" / "folder.txt"), IoError);
    fs::create_directories(dir / "folder.txt");
    EXPECT_THROW(AtomicFile(dir / "folder.txt"), IoError);

    fs::create_directories(dir / "real");
    write(dir / "real" / "target.txt", "old");
    fs::create_symlink(dir / "real" / "target.txt", dir / "link.txt");
    writeWholeFile(dir / "link.txt", "new");
    EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
    EXPECT_EQ(slurp(dir / "real" / "target.txt"), "new");
}

// A child process holds a temporary and is sent SIGTERM: the handler removes it and the
// child still dies of the signal (its parent sees that, not a normal exit).
TEST(AtomicFile, SigtermRemovesLiveTemporaries) {
    const fs::path dir = chiaro::testing::tempDir("atomic_signal");
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        installTemporaryFileCleanup();
        AtomicFile a(dir / "a.png"), b(dir / "b.exr");
        write(a.tempPath(), std::string(100000, 'x'));
        write(b.tempPath(), "partial");
        ::raise(SIGTERM);
        ::_exit(0); // not reached
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
    EXPECT_EQ(entries(dir), 0u);
}

// Past `ulimit -f` a write fails with EFBIG (SIGXFSZ ignored), as on a full disk: an error
// naming the file, and no file.
TEST(AtomicFile, AWriteThatDoesNotFitIsAnErrorNotATruncatedFile) {
    const fs::path dir = chiaro::testing::tempDir("atomic_full");
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        installTemporaryFileCleanup();
        struct rlimit limit {
            4096, 4096
        };
        ::setrlimit(RLIMIT_FSIZE, &limit);
        try {
            writeWholeFile(dir / "big.bin", std::string(100000, 'x'));
        } catch (const IoError& e) {
            ::_exit(std::string(e.what()).find("File too large") != std::string::npos ? 3 : 4);
        }
        ::_exit(0);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 3);
    EXPECT_EQ(entries(dir), 0u);
}

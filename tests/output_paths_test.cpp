// The one rule all three programs use to keep from destroying a file (core/output_paths.h): an
// output is never an input or another output, however the path is spelt, and never a device,
// a directory or a file in a directory that takes none.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>

#include "core/error.h"
#include "core/output_paths.h"
#include "test_meshes.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;

// The message of the UsageError `f` throws; a failure if it throws none.
std::string refusal(const std::function<void()>& f) {
    try {
        f();
    } catch (const UsageError& e) {
        return e.what();
    }
    ADD_FAILURE() << "not refused";
    return {};
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

TEST(SameFile, HardLinksSymlinksAndSpellingsOfOneFileAreTheSame) {
    const auto dir = test::freshDirectory("same_file");
    std::ofstream(dir / "a.stl") << "solid";
    fs::create_hard_link(dir / "a.stl", dir / "hard.stl");
    fs::create_symlink(dir / "a.stl", dir / "soft.stl");
    fs::create_directories(dir / "sub");
    EXPECT_TRUE(sameFile(dir / "a.stl", dir / "hard.stl"));
    EXPECT_TRUE(sameFile(dir / "a.stl", dir / "soft.stl"));
    EXPECT_TRUE(sameFile(dir / "a.stl", dir / "." / "sub" / ".." / "a.stl"));
    // Files that do not exist yet: the same once their paths are made canonical.
    EXPECT_TRUE(sameFile(dir / "new.vdb", dir / "sub" / ".." / "new.vdb"));
    EXPECT_FALSE(sameFile(dir / "new.vdb", dir / "new.json"));
    std::ofstream(dir / "b.stl") << "solid";  // the same bytes, another file
    EXPECT_FALSE(sameFile(dir / "a.stl", dir / "b.stl"));
}

TEST(OutputPaths, AnOutputThatIsAnInputOrAnotherOutputIsRefusedWithItsFlag) {
    const auto dir = test::freshDirectory("output_paths_clash");
    std::ofstream(dir / "a.stl") << "solid";
    fs::create_hard_link(dir / "a.stl", dir / "link.stl");
    const auto refusalOf = [&](const fs::path& output, const fs::path& report) {
        OutputPaths paths;
        paths.addInput(dir / "a.stl", "the input mesh");
        paths.addOutput(output, "-o");
        paths.addOutput(report, "--report");
        return refusal([&] { paths.check(); });
    };
    std::string m = refusalOf(dir / "a.stl", {});
    EXPECT_TRUE(contains(m, "-o ") && contains(m, "is the input mesh")) << m;
    m = refusalOf(dir / "link.stl", {});
    EXPECT_TRUE(contains(m, "is the input mesh")) << m;
    m = refusalOf(dir / "g.vdb", dir / "." / "a.stl");
    EXPECT_TRUE(contains(m, "--report ") && contains(m, "is the input mesh")) << m;
    m = refusalOf(dir / "g.vdb", dir / "g.vdb");
    EXPECT_TRUE(contains(m, "--report ") && contains(m, "same file as -o")) << m;
    EXPECT_EQ(std::ifstream(dir / "a.stl").get(), 's');
    OutputPaths fine;
    fine.addInput(dir / "a.stl", "the input mesh");
    fine.addOutput(dir / "a.vdb", "-o");
    fine.addOutput(dir / "a.json", "--report");
    EXPECT_NO_THROW(fine.check());
    EXPECT_FALSE(fs::exists(dir / "a.vdb")) << "checking creates nothing";
}

TEST(OutputPaths, DevicesDirectoriesAndUnwritablePlacesAreRefused) {
    const auto dir = test::freshDirectory("output_paths_kind");
    fs::create_directories(dir / "sub");
    EXPECT_TRUE(contains(refusal([&] { checkWritableDestination("/dev/null", "-o"); }),
                         "is a character device"));
    EXPECT_TRUE(contains(refusal([&] { checkWritableDestination("/dev/full", "--report"); }),
                         "--report /dev/full"));
    EXPECT_TRUE(
        contains(refusal([&] { checkWritableDestination(dir / "sub", "-o"); }), "is a directory"));
    EXPECT_TRUE(contains(refusal([&] { checkWritableDestination(dir / "no" / "x.vdb", "-o"); }),
                         "does not exist"));
    // Permission bits say nothing here (root may write anywhere they allow): creating a file is
    // the test.
    EXPECT_TRUE(contains(refusal([&] { checkWritableDestination("/proc/r.json", "--report"); }),
                         "cannot create a file in '/proc'"));
    const std::string longName(300, 'a');
    EXPECT_TRUE(contains(
        refusal([&] { checkWritableDestination(dir / (longName + ".vdb"), "-o"); }), "255"));
    EXPECT_NO_THROW(checkWritableDestination(dir / "ok.vdb", "-o"));
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1u) << "the probe file was left";
}

TEST(OutputPaths, OutputDirectoriesAreCheckedBeforeAndNamedWhenCreationFails) {
    const auto dir = test::freshDirectory("output_paths_dir");
    std::ofstream(dir / "file") << "mine";
    std::string m = refusal([&] { checkOutputDirectory(dir / "file", "-o"); });
    EXPECT_TRUE(contains(m, "-o ") && contains(m, "not a directory")) << m;
    m = refusal([&] { checkOutputDirectory(dir / "file" / "run", "-o"); });
    EXPECT_TRUE(contains(m, "not a directory")) << m;
    m = refusal([&] { checkOutputDirectory("/proc/x", "-o"); });
    EXPECT_TRUE(contains(m, "-o /proc/x")) << m;
    m = refusal([&] { createOutputDirectory(dir / std::string(300, 'd'), "-o"); });
    EXPECT_TRUE(contains(m, "255")) << m;
    EXPECT_NO_THROW(checkOutputDirectory(dir / "new" / "run", "-o"));
    EXPECT_FALSE(fs::exists(dir / "new")) << "checking creates nothing";
    EXPECT_NO_THROW(createOutputDirectory(dir / "new" / "run", "-o"));
    EXPECT_TRUE(fs::is_directory(dir / "new" / "run"));
    EXPECT_EQ(std::ifstream(dir / "file").get(), 'm');
}

}  // namespace
}  // namespace sdfdem

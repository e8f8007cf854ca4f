#include "chiaro/core/error.h"
#include "viewer_script.h"

#include <fstream>
#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::viewer;

namespace {
std::filesystem::path writeScript(const std::string& name, const std::string& text) {
    const auto p = std::filesystem::temp_directory_path() / name;
    std::ofstream(p) << text;
    return p;
}
std::string errorOf(const std::string& text) {
    try {
        loadScript(writeScript("chiaro_script_bad.json", text));
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}
} // namespace

TEST(ViewerScript, ReadsEveryKindOfEvent) {
    const auto p = writeScript("chiaro_script.json", R"([
        {"wait": 3}, {"key": "H"},
        {"drag": {"from": [10, 10], "to": [110, 10], "frames": 4}},
        {"set": {"name": "ao", "value": "none"}}, {"resize": [320, 200]},
        {"screenshot": "a.png", "ui": true}, {"screenshot": "b.png"}, {"quit": true}])");
    const auto events = loadScript(p);
    ASSERT_EQ(events.size(), 8u);
    EXPECT_EQ(events[0].type, "wait");
    EXPECT_EQ(events[2].args["frames"], 4);
    EXPECT_EQ(events[5].args["file"], "a.png");
    EXPECT_TRUE(events[5].args["ui"].get<bool>());
    EXPECT_FALSE(events[6].args["ui"].get<bool>());
}

TEST(ViewerScript, RefusesBadEventsNamingTheirIndex) {
    EXPECT_NE(errorOf("{}").find("a JSON list"), std::string::npos);
    EXPECT_NE(errorOf("[{\"wait\": 1}, {\"jump\": 2}]").find("event 1 (jump)"), std::string::npos);
    EXPECT_NE(errorOf("[{\"drag\": {\"from\": [1]}}]").find("event 0"), std::string::npos);
    EXPECT_NE(errorOf("[{\"resize\": [0, 10]}]").find("1..16384"), std::string::npos);
    EXPECT_NE(errorOf("[{\"wait\": 1, \"key\": \"H\"}]").find("unexpected key"), std::string::npos);
    EXPECT_NE(errorOf("[1,").find("not JSON"), std::string::npos);
}

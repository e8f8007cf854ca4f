#include "chiaro/core/error.h"
#include "chiaro/core/image.h"

#include <gtest/gtest.h>

using namespace chiaro;

TEST(Image, ShapeStrideAndZeroInit) {
    Image img(7, 5, 3);
    EXPECT_EQ(img.width(), 7);
    EXPECT_EQ(img.height(), 5);
    EXPECT_EQ(img.stride(), 21u);
    EXPECT_EQ(img.row(1) - img.row(0), 21);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) EXPECT_EQ(img.at(x, y, 2), 0.0f);
}

TEST(Image, CloneIsDeep) {
    Image a(2, 2, 1);
    a.at(1, 1) = 3.0f;
    Image b = a.clone();
    a.at(1, 1) = 4.0f;
    EXPECT_EQ(b.at(1, 1), 3.0f);
}

TEST(Image, RejectsBadShapes) {
    EXPECT_THROW(Image(-1, 2, 3), UsageError);
    EXPECT_THROW(Image(2, 2, 5), UsageError);
    EXPECT_TRUE(Image(0, 0, 3).empty());
}

TEST(Image, ViewReadsAndWritesMemoryItDoesNotOwn) {
    std::vector<float> memory(4 * 3 * 2, 0.5f);
    Image v = Image::view(memory.data(), 4, 3, 2);
    EXPECT_FALSE(v.ownsData());
    EXPECT_EQ(v.data(), memory.data());
    EXPECT_EQ(v.row(2), memory.data() + 2 * 8);
    v.at(1, 2, 1) = 7.0f;
    EXPECT_EQ(memory[2 * 8 + 1 * 2 + 1], 7.0f);
    Image owned = v.clone(); // an owning copy
    EXPECT_TRUE(owned.ownsData());
    EXPECT_NE(owned.data(), memory.data());
    EXPECT_EQ(owned.at(1, 2, 1), 7.0f);
    Image moved = std::move(v);
    EXPECT_EQ(moved.data(), memory.data());
    EXPECT_THROW(Image::view(memory.data(), 4, 3, 5), UsageError);
}

// readTextFile: directories and missing files are errors naming the path; a UTF-8 byte order
// mark is dropped; a size limit.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include "yamabico_leg/tools/text_file.h"

namespace yamabico_leg {
namespace tools {
namespace {

class TextFile : public testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/test_text_file_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string write(const std::string& name, const std::string& content) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  std::string dir_;
};

TEST_F(TextFile, ReadsAFile) {
  std::string text, error;
  ASSERT_TRUE(readTextFile(write("a.leg", "get (SS)\n"), &text, &error)) << error;
  EXPECT_EQ(text, "get (SS)\n");
}

TEST_F(TextFile, DropsAByteOrderMark) {
  std::string text, error;
  ASSERT_TRUE(readTextFile(write("bom.leg", "\xEF\xBB\xBFget (SS)\n"), &text, &error)) << error;
  EXPECT_EQ(text, "get (SS)\n");
  EXPECT_EQ(withoutByteOrderMark("\xEF\xBB\xBF"), "");
  EXPECT_EQ(withoutByteOrderMark("\xEF\xBB"), "\xEF\xBB");  // not a whole mark: kept
}

TEST_F(TextFile, ADirectoryIsAnError) {
  std::string text = "unchanged", error;
  EXPECT_FALSE(readTextFile(dir_, &text, &error));
  EXPECT_EQ(error, dir_ + ": cannot read: Is a directory");
  EXPECT_EQ(text, "unchanged");
}

TEST_F(TextFile, AMissingFileIsAnError) {
  std::string text, error;
  EXPECT_FALSE(readTextFile(dir_ + "/none.leg", &text, &error));
  EXPECT_EQ(error, dir_ + "/none.leg: cannot open: No such file or directory");
}

TEST_F(TextFile, SizeLimit) {
  std::string text, error;
  const std::string path = write("big.leg", std::string(100, 'x'));
  EXPECT_FALSE(readTextFile(path, &text, &error, 99));
  EXPECT_EQ(error, path + ": larger than 99 bytes");
  EXPECT_TRUE(readTextFile(path, &text, &error, 100)) << error;
}

}  // namespace
}  // namespace tools
}  // namespace yamabico_leg

// ZipArchive on archives written in the test: listing, stored and deflated entries, the size
// limit, CRC damage, and inputs that are no zip at all.
#include <gtest/gtest.h>

#include <string>

#include "codegen/codegen_error.h"
#include "codegen/io/zip_archive.h"
#include "tests/fuzz/seeds/zip_writer.h"

namespace xfeat::codegen {
namespace {

using fuzz::write_zip;

std::vector<uint8_t> text(const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); }

std::vector<uint8_t> sample_zip() {
  std::string long_text;
  for (int i = 0; i < 1000; ++i) long_text += "xfeat ";
  return write_zip({{"top/a.txt", text("alpha")},
                    {"top/data/0", text(long_text), /*deflate=*/true},
                    {"top/empty", {}}});
}

std::string error_opening(const std::vector<uint8_t>& bytes) {
  try {
    ZipArchive zip(bytes.data(), bytes.size(), "broken.pt");
  } catch (const CodegenError& e) {
    return e.what();
  }
  return "";
}

TEST(ZipArchive, ListsAndReadsEntries) {
  const std::vector<uint8_t> bytes = sample_zip();
  ZipArchive zip(bytes.data(), bytes.size(), "sample.zip");
  EXPECT_EQ(zip.entry_names(), (std::vector<std::string>{"top/a.txt", "top/data/0", "top/empty"}));
  EXPECT_TRUE(zip.contains("top/a.txt"));
  EXPECT_FALSE(zip.contains("top/b.txt"));
  EXPECT_EQ(zip.read_entry("top/a.txt", 100), text("alpha"));
  EXPECT_EQ(zip.entry_size("top/data/0"), 6000u);
  const std::vector<uint8_t> inflated = zip.read_entry("top/data/0", 6000);
  ASSERT_EQ(inflated.size(), 6000u);
  EXPECT_EQ(std::string(inflated.begin(), inflated.begin() + 6), "xfeat ");
  EXPECT_TRUE(zip.read_entry("top/empty", 0).empty());
}

TEST(ZipArchive, SizeLimitIsCheckedBeforeReading) {
  const std::vector<uint8_t> bytes = sample_zip();
  ZipArchive zip(bytes.data(), bytes.size(), "sample.zip");
  try {
    zip.read_entry("top/data/0", 5999);
    FAIL() << "expected CodegenError";
  } catch (const CodegenError& e) {
    EXPECT_NE(std::string(e.what()).find("'top/data/0' is 6000 bytes"), std::string::npos)
        << e.what();
  }
}

TEST(ZipArchive, MissingEntryIsNamed) {
  const std::vector<uint8_t> bytes = sample_zip();
  ZipArchive zip(bytes.data(), bytes.size(), "sample.zip");
  try {
    zip.read_entry("top/nope", 10);
    FAIL() << "expected CodegenError";
  } catch (const CodegenError& e) {
    EXPECT_NE(std::string(e.what()).find("sample.zip has no zip entry 'top/nope'"),
              std::string::npos);
  }
}

TEST(ZipArchive, DamagedDataFailsTheCrcCheck) {
  std::vector<uint8_t> bytes = write_zip({{"top/a.txt", text("alpha beta gamma")}});
  // Stored entries sit right after their local header (30 bytes + name): flip a data byte.
  const size_t data_offset = 30 + std::string("top/a.txt").size();
  ASSERT_EQ(bytes[data_offset], 'a');
  bytes[data_offset] = 'A';
  ZipArchive zip(bytes.data(), bytes.size(), "damaged.zip");
  EXPECT_THROW(zip.read_entry("top/a.txt", 100), CodegenError);
}

TEST(ZipArchive, RefusesInputsThatAreNoZip) {
  EXPECT_NE(error_opening({}).find("broken.pt is not a zip archive (truncated or foreign file)"),
            std::string::npos);
  EXPECT_NE(error_opening(text("PK")).find("not a zip archive"), std::string::npos);
  EXPECT_NE(error_opening(text(std::string(4096, 'z'))).find("not a zip archive"),
            std::string::npos);
  const std::vector<uint8_t> whole = sample_zip();
  for (size_t cut : {size_t{10}, whole.size() / 2, whole.size() - 1, whole.size() - 30}) {
    const std::vector<uint8_t> truncated(whole.begin(),
                                         whole.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_NE(error_opening(truncated).find("not a zip archive"), std::string::npos) << cut;
  }
}

}  // namespace
}  // namespace xfeat::codegen
